// Writer: a recording written frame by frame and action by action during a run.
#include "aom/recording/recording.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>

#include <aom/errors.hpp>
#include <aom/state.hpp>

#include "format_text.hpp"

namespace aom::recording {
namespace fs = std::filesystem;

Writer::Writer(std::string folder, std::string camera_source)
    : folder_(std::move(folder)), camera_source_(std::move(camera_source)) {
  const fs::path root(folder_);
  fs::create_directories(root / "rgb");
  fs::create_directories(root / "depth");
  const auto header = [&](const char* file, const std::string& text) {
    if (fs::exists(root / file)) return;
    std::ofstream out(root / file);
    if (!out) throw Error("cannot write '" + (root / file).string() + "'; check that the run folder is writable");
    out << text;
  };
  const std::string name = fs::path(folder_).lexically_normal().filename().string();
  header("rgb.txt", "# color images\n# file: '" + name + "' (aom run --record)\n# timestamp filename\n");
  header("depth.txt", "# depth maps\n# file: '" + name + "' (aom run --record)\n# timestamp filename\n");
  header("associations.txt", "");
  header(kActionsFile, "");
  header(kMotionFile, "");
}

void Writer::append(const char* file, const std::string& line) const {
  const fs::path path = fs::path(folder_) / file;
  std::ofstream out(path, std::ios::app);
  out << line << '\n';
  out.flush();
  if (!out) throw Error("cannot append to '" + path.string() + "': " + std::strerror(errno) + "; free space on the disk that holds it, or make its folder writable");
}

void Writer::addFrame(const RgbdFrame& frame, const Pose3* T_W_O) {
  const Intrinsics& K = frame.intrinsics;
  if (!camera_written_) {
    camera_.intrinsics = K;
    camera_.T_W_C = frame.T_W_C;
    camera_.source = camera_source_;
    writeCameraFile((fs::path(folder_) / kCameraFile).string(), camera_);
    camera_written_ = true;
  } else {
    const Intrinsics& R = *camera_.intrinsics;
    const bool same_intrinsics = K.width == R.width && K.height == R.height && std::abs(K.fx - R.fx) < 1e-9 &&
                                 std::abs(K.fy - R.fy) < 1e-9 && std::abs(K.cx - R.cx) < 1e-9 && std::abs(K.cy - R.cy) < 1e-9;
    const double moved = (frame.T_W_C.matrix() - camera_.T_W_C.matrix()).cwiseAbs().maxCoeff();
    if (!same_intrinsics || moved > 1e-9)
      throw Error("recording: frame " + std::to_string(frame.index) + " has other " +
                  (same_intrinsics ? "camera pose" : "intrinsics") + " than the first frame (camera.yaml); recordings hold "
                  "one fixed camera: run without --record, or keep the camera still");
  }
  char name[32];
  std::snprintf(name, sizeof name, "%06llu.png", static_cast<unsigned long long>(frame.index));
  double stamp = frame.stamp;
  if (stamp <= last_stamp_) stamp = last_stamp_ + 1e-6;
  // The text has microseconds: make the stamp what a reader will parse.
  stamp = std::stod(stampText(stamp));
  if (stamp <= last_stamp_) stamp = std::stod(stampText(last_stamp_ + 1e-6));
  const std::string rgb = std::string("rgb/") + name, depth = std::string("depth/") + name;
  writeRgbPng((fs::path(folder_) / rgb).string(), frame);
  std::size_t dropped = 0;
  writeDepthPng((fs::path(folder_) / depth).string(), frame, kDepthFactor, &dropped);
  out_of_range_ += dropped;
  const std::string t = stampText(stamp);
  append("rgb.txt", t + " " + rgb);
  append("depth.txt", t + " " + depth);
  append("associations.txt", t + " " + rgb + " " + t + " " + depth);
  if (T_W_O != nullptr) append(kTruthFile, trajectoryLine(stamp, *T_W_O));
  last_stamp_ = stamp;
  ++frames_;
}

void Writer::addAction(RecordedAction action) {
  action.index = actions_++;
  action.frames_before = frames_;
  action.stamp = std::max(0.0, last_stamp_);
  append(kActionsFile, toJsonLine(action));
}

void Writer::addEstimates(const std::vector<RecordedEstimate>& estimates) {
  for (const auto& e : estimates) append(kMotionFile, toJsonLine(e));
}

void Writer::writeObject(const std::string& name, const TriangleMesh& mesh_O) {
  writeMeshPly((fs::path(folder_) / kMeshFile).string(), mesh_O);
  const fs::path truth = fs::path(folder_) / kTruthFile;
  if (fs::exists(truth)) return;
  std::ofstream out(truth);
  if (!out) throw Error("cannot write '" + truth.string() + "'");
  out << "# ground truth trajectory of the object: T_W_O (object frame O in the table frame W) at every capture\n"
      << "# object: " << name << "\n# mesh: " << kMeshFile << "\n# timestamp tx ty tz qx qy qz qw\n";
}

std::vector<std::string> Writer::appendedFiles() {
  return {"rgb.txt", "depth.txt", "associations.txt", kActionsFile, kTruthFile, kMotionFile};
}

std::string Writer::saveState() const {
  StateWriter out;
  out.put(frames_), out.put(actions_), out.put(last_stamp_), out.put(out_of_range_), out.put(camera_written_);
  return out.take();
}

void Writer::restoreState(const std::string& bytes) {
  StateReader in(bytes, "the recorder");
  in.get(frames_), in.get(actions_), in.get(last_stamp_), in.get(out_of_range_), in.get(camera_written_);
  in.expectEnd();
  if (camera_written_) camera_ = readCameraFile((fs::path(folder_) / kCameraFile).string());
}

}  // namespace aom::recording
