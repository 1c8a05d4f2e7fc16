#include "segment_command.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <set>

#include <aom/segmenter.hpp>

#include "aom/core/config.hpp"
#include "aom/core/instances.hpp"
#include "aom/core/plugin_registry.hpp"
#include "aom/core/run_log.hpp"
#include "aom/recording/recording.hpp"
#include "aom/scene/frame_sources.hpp"
#include "aom/scene/overlay.hpp"
#include "aom/scene/segmentation_view.hpp"
#include "first_frame_view.hpp"

namespace aom::app {
namespace {
namespace fs = std::filesystem;

struct LoadedFrame {
  RgbdFrame frame;
  bool calibrated = true;
  std::string pose_source;
};

/// A .pcd: intrinsics from its grid, T_W_C from its table plane. A folder: a recording's frame.
LoadedFrame loadFrame(const std::string& input, std::size_t index) {
  LoadedFrame loaded;
  if (fs::path(input).extension() == ".pcd") {
    const scene::OrganisedCloud cloud = scene::readOrganisedPcd(input);
    loaded.frame = scene::frameFromCloud(cloud, scene::fitIntrinsics(cloud).K);
    const scene::TablePlane plane = scene::estimateTablePlane(loaded.frame);
    const scene::TableFromData table =
        scene::tableFrameFromData(loaded.frame, plane, scene::objectsAbovePlane(loaded.frame, plane, {}));
    loaded.frame.T_W_C = table.T_W_C;
    loaded.calibrated = false;
    loaded.pose_source = "the table plane of this frame (no calibration; " + table.reason + ")";
    return loaded;
  }
  const recording::Reader reader(input);
  if (index >= reader.frameCount())
    throw Error("--frame " + std::to_string(index) + ": the recording " + input + " holds " +
                std::to_string(reader.frameCount()) + " frames (0-based)");
  loaded.frame = reader.frame(index);
  loaded.pose_source = "camera.yaml of " + input + " (" + reader.camera().source + ")";
  return loaded;
}

/// Only the segmenter and what it refers to: the other slots need no constructing.
core::ResolvedConfig segmenterOnly(const core::ResolvedConfig& config) {
  std::set<std::string> keep{"segmenter"};
  for (auto it = config.instances.rbegin(); it != config.instances.rend(); ++it)
    if (keep.count(it->id)) keep.insert(it->references.begin(), it->references.end());
  core::ResolvedConfig trimmed = config;
  trimmed.instances.clear();
  for (const auto& instance : config.instances)
    if (keep.count(instance.id)) trimmed.instances.push_back(instance);
  return trimmed;
}

/// `--set segmenter.start_position=[x, y]`: the table point seen at pixel (u, v).
std::string startPositionAt(const RgbdFrame& frame, int u, int v) {
  const Intrinsics& K = frame.intrinsics;
  if (u < 0 || v < 0 || u >= K.width || v >= K.height)
    throw Error("--at " + std::to_string(u) + "," + std::to_string(v) + ": outside the " + std::to_string(K.width) +
                " x " + std::to_string(K.height) + " image");
  const float z = frame.depthAt(u, v);
  if (!std::isfinite(z))
    throw Error("--at " + std::to_string(u) + "," + std::to_string(v) + ": that pixel has no depth; pick a pixel on "
                "the object with a depth return");
  const Eigen::Vector3d p = frame.T_W_C * K.backProject(u, v, z);
  return "segmenter.start_position=[" + std::to_string(p.x()) + ", " + std::to_string(p.y()) + "]";
}

}  // namespace

SegmentCommand::SegmentCommand(CLI::App& app) {
  command_ = app.add_subcommand("segment", "segment one frame with the config's segmenter and draw it "
                                           "(segmentation.png, table.yaml, mask.png, segmentation.txt), without a robot");
  command_->add_option("input", input_, "a recording folder (aom import, aom run --record) or an organised .pcd")
      ->required();
  command_->add_option("--out", out_, "folder for segmentation.png, table.yaml and segmentation.txt")->required();
  command_->add_option("--config", config_.config, "config whose segmenter is used (default: the embedded default)");
  command_->add_option("--set", config_.overrides, "override a value: INSTANCE.KEY=VALUE (repeatable)")
      ->type_name("KEY=VALUE")
      ->allow_extra_args(false);
  command_->add_option("--plugin-path", config_.plugin_paths, "also search this folder for plugins (repeatable)")
      ->allow_extra_args(false);
  command_->add_option("--frame", frame_, "which frame of a recording (0-based)");
  command_->add_option("--at", at_, "the pixel U,V of the object to segment: the segmenter's start_position becomes "
                                   "the table point seen there (default: its configured start_position)")
      ->expected(2)
      ->delimiter(',');
  command_->add_option("--calibration", calibration_, "a camera.yaml whose T_W_C replaces the input's (and is checked)");
}

int SegmentCommand::run() const {
  LoadedFrame loaded;
  ConfigOptions options = config_;
  try {
    loaded = loadFrame(input_, frame_);
    if (!calibration_.empty()) {
      loaded.frame.T_W_C = recording::readCameraFile(calibration_).T_W_C;
      loaded.calibrated = true;
      loaded.pose_source = calibration_;
    }
    if (!at_.empty()) options.overrides.push_back(startPositionAt(loaded.frame, at_[0], at_[1]));
  } catch (const Error& error) {
    std::cerr << "aom segment: " << error.what() << "\n";
    return kExitInvalid;
  }
  core::PluginRegistry registry;
  core::ResolvedConfig config;
  if (!resolveOrReport(options, registry, config)) return kExitInvalid;
  if (config.find("segmenter") == nullptr) {
    std::cerr << config.source << ": aom segment needs a 'segmenter' instance (the segmenter slot)\n";
    return kExitInvalid;
  }
  fs::create_directories(out_);
  core::RunLog log;
  try {
    core::InstanceSet instances(segmenterOnly(config), registry, log, out_);
    Segmenter& segmenter = *instances.get<Segmenter>("segmenter");
    const Segmentation segmentation = segmenter.segment(loaded.frame, {});
    scene::ViewRequest request;
    request.workspace_centre_W = workspaceCentre(config);
    request.calibrated = loaded.calibrated;
    request.pose_source = loaded.pose_source;
    const scene::ViewSummary summary = scene::writeSegmentationView(out_, loaded.frame, segmentation, request);
    scene::writeMaskPng((fs::path(out_) / "mask.png").string(), segmentation.mask.data.empty()
                                                                   ? ImageMask{loaded.frame.intrinsics.width,
                                                                               loaded.frame.intrinsics.height,
                                                                               std::vector<std::uint8_t>(
                                                                                   loaded.frame.intrinsics.pixelCount(), 0)}
                                                                   : segmentation.mask);
    std::ofstream text(fs::path(out_) / "segmentation.txt");
    text << "aom segment " << input_ << " (segmenter '" << config.find("segmenter")->plugin->name << "' of "
         << config.source << ")\n";
    for (const auto& line : summary.lines) text << line << "\n", std::cout << line << "\n";
    for (const auto& warning : summary.warnings) text << "warning: " << warning << "\n", log.warn(warning);
    std::cout << "wrote " << (fs::path(out_) / scene::kOverlayFile).string() << ", " << scene::kTableFile
              << ", mask.png and segmentation.txt\n";
    return segmentation.found ? kExitOk : kExitFailure;
  } catch (const core::InstanceError& e) {
    log.error(core::Problem{e.location(), e.id(), e.what()}.format());
  } catch (const Error& e) {
    log.error(std::string("aom segment: ") + e.what());
  }
  return kExitFailure;
}

}  // namespace aom::app
