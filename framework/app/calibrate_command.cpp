#include "calibrate_command.hpp"

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <optional>
#include <vector>

#include <aom/camera.hpp>

#include "aom/calibration/charuco.hpp"
#include "aom/calibration/sheets.hpp"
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

/// What a fit gives, whichever target it came from: the pose, the camera
/// file's provenance, and lines for the log.
struct CalibrationResult {
  Pose3 T_W_C = Pose3::Identity();
  std::string provenance;
  std::vector<std::string> notes, warnings;
};

std::string printed(const char* format, double a, double b = 0, double c = 0, double d = 0) {
  char text[256];
  std::snprintf(text, sizeof text, format, a, b, c, d);
  return text;
}

CalibrationResult fitBoard(const std::vector<RgbdFrame>& frames, const calibration::Board& board) {
  const calibration::Fit fit = calibration::fitCameraPose(frames, board);
  CalibrationResult result;
  result.T_W_C = fit.T_W_C;
  result.provenance = board.source + ", " + std::to_string(fit.corners) + " corners of " + std::to_string(frames.size()) +
                      " frames, reprojection RMS " + std::to_string(fit.rms_px) + " px";
  result.notes.push_back(printed("from %.0f board corners in %.0f frames, reprojection RMS %.3f px", fit.corners,
                                 double(frames.size()), fit.rms_px));
  if (fit.depth_points > 0) {
    const Pose3 colour_change = fit.T_W_C_colour.inverse() * fit.T_W_C;
    result.notes.push_back(printed("tilt and height from the board's plane in depth (%.0f pixels, %.2f mm RMS off the "
                                   "plane): %.2f mm and %.3f deg from the colour-only fit",
                                   fit.depth_points, fit.plane_rms_mm, colour_change.translation().norm() * 1e3,
                                   Eigen::AngleAxisd(colour_change.linear()).angle() * 180 / M_PI));
  } else {
    result.warnings.push_back(
        "no depth on the board: the pose comes from the colour image alone (its tilt is the least certain part)");
  }
  if (fit.rms_px > 1.0)
    result.warnings.push_back("the reprojection error is above 1 px: the intrinsics may be off, the board bent, or "
                              "printed at another scale than the board file says");
  return result;
}

CalibrationResult fitSheets(const std::vector<RgbdFrame>& frames, const calibration::SheetLayout& layout) {
  const calibration::SheetFit fit = calibration::fitCameraPoseToSheets(frames, layout);
  CalibrationResult result;
  result.T_W_C = fit.T_W_C;
  result.provenance = layout.source + ", " + std::to_string(fit.sheets_matched) + " sheets in " +
                      std::to_string(frames.size()) + " frames, corner RMS " + std::to_string(fit.corner_rms_mm) + " mm";
  result.notes.push_back(printed("from %.0f of %.0f landmark sheets (%.0f quadrilaterals found), corners %.2f mm RMS "
                                 "off the layout",
                                 fit.sheets_matched, double(layout.sheets.size()), fit.quadrilaterals, fit.corner_rms_mm));
  result.notes.push_back(printed("tilt and height from the plane of %.0f depth pixels (%.2f mm RMS off it); layout "
                                 "corners reproject %.3f px RMS",
                                 fit.plane_points, fit.plane_rms_mm, fit.rms_px));
  if (fit.corner_rms_mm > 3.0)
    result.warnings.push_back("the sheets' corners are more than 3 mm RMS off the layout: check the layout file's "
                              "centres, angles and sizes against the sheets on the table");
  return result;
}

}  // namespace

int calibrateCommand(const CalibrateOptions& options) {
  calibration::Board board;
  std::optional<calibration::SheetLayout> sheets;
  try {
    if (!options.board.empty()) board = calibration::readBoard(options.board);
    if (!options.sheets.empty()) sheets = calibration::readSheetLayout(options.sheets);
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
    const CalibrationResult result = sheets ? fitSheets(frames, *sheets) : fitBoard(frames, board);
    recording::CameraFile file;
    file.intrinsics = frames.front().intrinsics;
    file.T_W_C = result.T_W_C;
    file.source = "aom calibrate " + config.source + " (" + result.provenance + ")";
    recording::writeCameraFile(target, file);
    // The pose the camera reported before: its previous calibration or its configured pose, for comparison only.
    const Pose3 before = frames.front().T_W_C;
    const Pose3 change = before.inverse() * result.T_W_C;
    log.info("camera pose in the table frame: " + describePose(result.T_W_C));
    for (const auto& note : result.notes) log.info(note);
    log.info(printed("%.2f mm and %.3f deg from the pose the camera reported before", change.translation().norm() * 1e3,
                     Eigen::AngleAxisd(change.linear()).angle() * 180 / M_PI) +
             " (" + describePose(before) + ")");
    for (const auto& warning : result.warnings) log.warn(warning);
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
