// Reader: a recording opened for replay.
#include "aom/recording/recording.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>

#include <aom/errors.hpp>

#include "format_text.hpp"

namespace aom::recording {
namespace fs = std::filesystem;

std::string Reader::path(const std::string& file) const { return (fs::path(folder_) / file).string(); }

Reader::Reader(std::string folder, const std::string& camera_file) : folder_(std::move(folder)) {
  if (!fs::is_directory(folder_))
    throw Error("recording '" + folder_ + "' is not a folder; give the run folder of `aom run --record` "
                "(or another TUM RGB-D layout folder)");
  // The recording's own camera.yaml; `camera_file` (a later calibration) replaces its pose and,
  // when it has them, its intrinsics.
  const bool own = fs::exists(path(kCameraFile));
  if (!own && camera_file.empty())
    throw Error("recording '" + folder_ + "' has no " + kCameraFile + " (intrinsics and T_W_C); recordings of "
                "`aom run --record` have one; for another TUM-layout dataset write one (README, \"Recording and replay\")");
  if (own) camera_ = readCameraFile(path(kCameraFile));
  if (!camera_file.empty()) {
    const CameraFile other = readCameraFile(camera_file);
    camera_.T_W_C = other.T_W_C;
    if (other.intrinsics) camera_.intrinsics = other.intrinsics;
    if (!own) camera_.depth_factor = other.depth_factor;
  }
  if (!camera_.intrinsics)
    throw Error((own ? path(kCameraFile) : camera_file) +
                ": a recording's camera file needs the intrinsics (width, height, fx, fy, cx, cy)");

  if (fs::exists(path("associations.txt")) && !readAssociations(path("associations.txt")).empty()) {
    pairs_ = readAssociations(path("associations.txt"));
  } else if (fs::exists(path("rgb.txt")) && fs::exists(path("depth.txt"))) {
    pairs_ = associate(readFileList(path("rgb.txt")), readFileList(path("depth.txt")), 0.02);
  } else {
    throw Error("recording '" + folder_ + "' has neither associations.txt nor rgb.txt and depth.txt: not a TUM RGB-D "
                "layout (aom run --record writes one)");
  }
  if (pairs_.empty()) throw Error("recording '" + folder_ + "' holds no frames (associations.txt / rgb.txt are empty)");
  for (std::size_t i = 1; i < pairs_.size(); ++i)
    if (pairs_[i].rgb.stamp <= pairs_[i - 1].rgb.stamp)
      throw Error("recording '" + folder_ + "': frame " + std::to_string(i) + " (" + pairs_[i].rgb.file +
                  ") is not later than the one before; the lists must be in time order");

  if (fs::exists(path(kActionsFile))) actions_ = readActions(path(kActionsFile));
  if (fs::exists(path(kMotionFile))) estimates_ = readEstimates(path(kMotionFile));
  for (const auto& a : actions_)
    if (a.frames_before > pairs_.size())
      throw Error(path(kActionsFile) + ": action " + std::to_string(a.index) + " comes after frame " +
                  std::to_string(a.frames_before) + " but the recording holds " + std::to_string(pairs_.size()) +
                  " frames: the lists were cut short");

  if (fs::exists(path(kTruthFile))) {
    // Only aom's object trajectory counts: a TUM benchmark groundtruth.txt is the camera's.
    std::ifstream in(path(kTruthFile));
    std::string line;
    bool object_trajectory = false;
    while (std::getline(in, line) && !line.empty() && line[0] == '#')
      if (line.rfind("# object: ", 0) == 0) object_trajectory = true, object_name_ = line.substr(10);
    if (object_trajectory) {
      const std::vector<StampedPose> poses = readTrajectory(path(kTruthFile));
      std::map<long long, Pose3> by_stamp;
      for (const auto& p : poses) by_stamp[std::llround(p.stamp * 1e6)] = p.pose;
      for (std::size_t i = 0; i < pairs_.size(); ++i) {
        const auto found = by_stamp.find(std::llround(pairs_[i].rgb.stamp * 1e6));
        if (found == by_stamp.end())
          throw Error(path(kTruthFile) + ": no pose at " + stampText(pairs_[i].rgb.stamp) + ", the stamp of frame " +
                      std::to_string(i) + " (" + pairs_[i].rgb.file + "); the object trajectory needs one line per capture");
        truth_.push_back(found->second);
      }
      if (fs::exists(path(kMeshFile))) mesh_ = readMeshPly(path(kMeshFile));
    }
  }
}

const MotionEstimate* Reader::estimate(int loop, const SupportTask& task) const {
  for (const auto& e : estimates_)
    if (e.loop == loop && e.task == task) return &e.estimate;
  return nullptr;
}

RgbdFrame Reader::frame(std::size_t i) const {
  if (i >= pairs_.size())
    throw Error("recording '" + folder_ + "' holds " + std::to_string(pairs_.size()) + " frames; frame " +
                std::to_string(i) + " does not exist");
  RgbdFrame frame;
  frame.intrinsics = *camera_.intrinsics;
  frame.T_W_C = camera_.T_W_C;
  frame.stamp = pairs_[i].rgb.stamp;
  frame.rgb = readRgbPng(path(pairs_[i].rgb.file), frame.intrinsics.width, frame.intrinsics.height);
  frame.depth = readDepthPng(path(pairs_[i].depth.file), frame.intrinsics.width, frame.intrinsics.height,
                             camera_.depth_factor);
  return frame;
}

}  // namespace aom::recording
