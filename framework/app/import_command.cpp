#include "import_command.hpp"

#include <cstdio>
#include <iostream>

#include <aom/errors.hpp>

#include "commands.hpp"

namespace aom::app {

ImportCommand::ImportCommand(CLI::App& app) {
  command_ = app.add_subcommand(
      "import", "real frames into a recording (the layout `aom run --record` writes and replay_camera reads): organised "
                "PCD clouds (a file or a folder), FRAME_rgb.tiff + FRAME_depth.tiff pairs, or a TUM RGB-D folder");
  command_->add_option("source", source_, "a .pcd file, or a folder of .pcd files, TIFF pairs or a TUM RGB-D layout")
      ->required();
  command_->add_option("--out", out_, "the recording folder to write (new or empty)")->required();
  command_->add_option("--fx", fx_, "focal length in x, px (with --fy --cx --cy)");
  command_->add_option("--fy", fy_, "focal length in y, px");
  command_->add_option("--cx", cx_, "principal point x, px");
  command_->add_option("--cy", cy_, "principal point y, px");
  command_->add_option("--intrinsics", options_.intrinsics_file,
                       "intrinsics from a camera.yaml, PCL's grabber .xml or an organised .pcd of the same camera");
  command_->add_option("--tum-camera", options_.tum_camera, "the TUM benchmark's published calibration: fr1, fr2 or fr3")
      ->check(CLI::IsMember({"fr1", "fr2", "fr3"}));
  command_->add_option("--calibration", options_.calibration,
                       "a camera.yaml (aom calibrate) whose T_W_C the recording uses, checked against the table in the "
                       "first frame; without it T_W_C comes from that table");
}

int ImportCommand::run() const {
  scene::ImportOptions options = options_;
  if (command_->count("--fx")) options.fx = fx_;
  if (command_->count("--fy")) options.fy = fy_;
  if (command_->count("--cx")) options.cx = cx_;
  if (command_->count("--cy")) options.cy = cy_;
  try {
    const scene::ImportResult result = scene::importFrames(source_, out_, options);
    std::cout << "aom import: " << result.frames << " " << result.format << " frame(s) into " << out_ << "\n";
    char intrinsics[160];
    std::snprintf(intrinsics, sizeof intrinsics, "intrinsics %d x %d, fx %.3f fy %.3f cx %.3f cy %.3f px", result.K.width,
                  result.K.height, result.K.fx, result.K.fy, result.K.cx, result.K.cy);
    std::cout << "  " << intrinsics << ": " << result.intrinsics_source << "\n  " << result.pose_source << "\n";
    for (const auto& note : result.notes) std::cout << "  " << note << "\n";
    for (const auto& warning : result.warnings) std::cerr << "aom import: warning: " << warning << "\n";
    std::cout << "  run on it: aom run configs/replay.yaml --set camera.recording=" << out_ << "\n";
    return kExitOk;
  } catch (const Error& error) {
    std::cerr << "aom import: " << error.what() << "\n";
    return kExitInvalid;
  }
}

}  // namespace aom::app
