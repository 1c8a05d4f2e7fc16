#include "calibrate_command.hpp"

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>

#include <aom/camera.hpp>

#include "aom/calibration/charuco.hpp"
#include "aom/core/config.hpp"
#include "aom/core/instances.hpp"
#include "aom/core/run_log.hpp"
#include "aom/recording/recording.hpp"

namespace aom::app {
namespace {
namespace fs = std::filesystem;

std::string describePose(const Pose3& T_W_C) {
  const Eigen::Vector3d t = T_W_C.translation(), forward = T_W_C.linear().col(2);
  const double elevation = std::asin(std::clamp(-forward.z(), -1.0, 1.0)) * 180 / M_PI;
  const double azimuth = std::atan2(-forward.y(), -forward.x()) * 180 / M_PI;
  char text[256];
  std::snprintf(text, sizeof text,
                "position (%.1f, %.1f, %.1f) mm, looking %.2f deg down, from azimuth %.2f deg (0 = from +x)",
                t.x() * 1e3, t.y() * 1e3, t.z() * 1e3, elevation, azimuth);
  return text;
}

}  // namespace

int calibrateCommand(const CalibrateOptions& options) {
  calibration::Board board;
  try {
    if (!options.board.empty()) board = calibration::readBoard(options.board);
  } catch (const Error& e) {
    std::cerr << "aom calibrate: " << e.what() << "\n";
    return kExitInvalid;
  }
  if (!options.board_image.empty()) {
    calibration::writeBoardImage(board, options.board_image, 12.0);  // ~300 dpi
    std::cout << "wrote " << options.board_image << ": " << board.squares_x << " x " << board.squares_y << " squares of "
              << board.square * 1e3 << " mm, markers " << board.marker * 1e3 << " mm, " << board.dictionary
              << ", at 12 px/mm (print at 100 %, ~300 dpi, and check one square with a ruler)\n";
    return kExitOk;
  }
  core::PluginRegistry first_registry;
  core::ResolvedConfig first;
  if (!resolveOrReport(options.config, first_registry, first)) return kExitInvalid;
  const core::InstanceConfig* camera_config = first.find("camera");
  if (camera_config == nullptr || camera_config->plugin->kind != "camera") {
    std::cerr << first.source << ": aom calibrate needs a 'camera' instance (the camera slot)\n";
    return kExitInvalid;
  }
  std::string target = options.out;
  if (target.empty() && camera_config->params.has("pose_file")) target = camera_config->params.text("pose_file");
  if (target.empty()) {
    std::cerr << "aom calibrate: where should the pose go? The camera '" << camera_config->id << "' (plugin "
              << camera_config->plugin->name << ") "
              << (camera_config->params.has("pose_file") ? "has an empty pose_file" : "has no pose_file parameter")
              << "; give --out FILE (or set camera.pose_file)\n";
    return kExitInvalid;
  }
  // The camera is calibrated as it is, whatever its pose file says (it may not exist yet):
  // a camera plugin reads an empty pose_file as "not calibrated".
  ConfigOptions effective = options.config;
  if (camera_config->params.has("pose_file") && !camera_config->params.text("pose_file").empty())
    effective.overrides.push_back(camera_config->id + ".pose_file=''");
  core::PluginRegistry registry;
  core::ResolvedConfig config;
  if (!resolveOrReport(effective, registry, config)) return kExitInvalid;
  core::RunLog log;
  const fs::path scratch = fs::temp_directory_path() / ("aom_calibrate_" + std::to_string(::getpid()));
  fs::create_directories(scratch);
  int code = kExitOk;
  try {
    core::InstanceSet instances(config, registry, log, scratch.string());
    Camera& camera = *instances.get<Camera>("camera");
    std::vector<RgbdFrame> frames;
    for (int i = 0; i < options.frames; ++i) frames.push_back(camera.capture());
    const calibration::Fit fit = calibration::fitCameraPose(frames, board);
    recording::CameraFile file;
    file.intrinsics = frames.front().intrinsics;
    file.T_W_C = fit.T_W_C;
    file.source = "aom calibrate " + config.source + " (" + board.source + ", " + std::to_string(fit.corners) +
                  " corners of " + std::to_string(frames.size()) + " frames, reprojection RMS " +
                  std::to_string(fit.rms_px) + " px)";
    recording::writeCameraFile(target, file);
    const Pose3 before = frames.front().T_W_C;
    const Pose3 change = before.inverse() * fit.T_W_C;
    log.info("camera pose in the table frame: " + describePose(fit.T_W_C));
    char summary[256];
    std::snprintf(summary, sizeof summary,
                  "from %d board corners in %zu frames, reprojection RMS %.3f px; %.2f mm and %.3f deg from the pose "
                  "the camera reported before (%s)",
                  fit.corners, frames.size(), fit.rms_px, change.translation().norm() * 1e3,
                  Eigen::AngleAxisd(change.linear()).angle() * 180 / M_PI, describePose(before).c_str());
    log.info(summary);
    if (fit.depth_points > 0) {
      const Pose3 colour_change = fit.T_W_C_colour.inverse() * fit.T_W_C;
      std::snprintf(summary, sizeof summary,
                    "tilt and height from the board's plane in depth (%d pixels, %.2f mm RMS off the plane): %.2f mm "
                    "and %.3f deg from the colour-only fit",
                    fit.depth_points, fit.plane_rms_mm, colour_change.translation().norm() * 1e3,
                    Eigen::AngleAxisd(colour_change.linear()).angle() * 180 / M_PI);
      log.info(summary);
    } else {
      log.warn("no depth on the board: the pose comes from the colour image alone (its tilt is the least certain part)");
    }
    if (fit.rms_px > 1.0)
      log.warn("the reprojection error is above 1 px: the intrinsics may be off, the board bent, or printed at "
               "another scale than the board file says");
    log.info("written to " + target);
  } catch (const core::InstanceError& e) {
    log.error(core::Problem{e.location(), e.id(), e.what()}.format());
    code = kExitFailure;
  } catch (const Error& e) {
    log.error(std::string("aom calibrate: ") + e.what());
    code = kExitFailure;
  }
  std::error_code ignored;
  fs::remove_all(scratch, ignored);
  return code;
}

}  // namespace aom::app
