#pragma once
// Synthetic frames and recordings with known content, for the recording and
// replay tests: every pixel's colour and depth follows from its position and
// the frame number, so a frame read back can be checked exactly.
#include <cmath>
#include <filesystem>
#include <limits>
#include <string>
#include <vector>

#include "aom/recording/recording.hpp"

namespace aom::test {

inline Intrinsics syntheticIntrinsics(int width = 64, int height = 48) {
  Intrinsics K;
  K.width = width;
  K.height = height;
  K.fx = K.fy = 52.5;
  K.cx = (width - 1) / 2.0;
  K.cy = (height - 1) / 2.0;
  return K;
}

/// A camera 0.8 m from the table origin, 35 degrees above the table, looking at it.
inline Pose3 syntheticCameraPose() {
  const double elevation = 35.0 * M_PI / 180.0;
  const Eigen::Vector3d eye(-0.8 * std::cos(elevation), 0.0, 0.8 * std::sin(elevation));
  return lookAt(eye, Eigen::Vector3d::Zero());
}

/// Frame `n`: colour (u * 3 + n, v * 5 + 2n, u + v + 7n) mod 256; depth
/// 0.6 + 0.0137 u + 0.0071 v + 0.01 n metres, no return where (u + v + n) % 11 == 0.
inline RgbdFrame syntheticFrame(int n, const Intrinsics& K = syntheticIntrinsics()) {
  RgbdFrame frame;
  frame.intrinsics = K;
  frame.T_W_C = syntheticCameraPose();
  frame.stamp = 1.5 + 0.25 * n;
  frame.index = std::uint64_t(n);
  frame.rgb.resize(3 * K.pixelCount());
  frame.depth.resize(K.pixelCount());
  for (int v = 0; v < K.height; ++v)
    for (int u = 0; u < K.width; ++u) {
      const std::size_t i = std::size_t(v) * K.width + u;
      frame.rgb[3 * i] = std::uint8_t((u * 3 + n) % 256);
      frame.rgb[3 * i + 1] = std::uint8_t((v * 5 + 2 * n) % 256);
      frame.rgb[3 * i + 2] = std::uint8_t((u + v + 7 * n) % 256);
      frame.depth[i] = (u + v + n) % 11 == 0 ? std::numeric_limits<float>::quiet_NaN()
                                             : float(0.6 + 0.0137 * u + 0.0071 * v + 0.01 * n);
    }
  return frame;
}

/// The object's pose at frame n: turned 10 degrees per frame about the table normal.
inline Pose3 syntheticObjectPose(int n) {
  Pose3 pose(Eigen::AngleAxisd(n * 10.0 * M_PI / 180.0, Eigen::Vector3d::UnitZ()));
  pose.translation() << 0.001 * n, -0.002 * n, 0.0595;
  return pose;
}

inline TriangleMesh syntheticBoxMesh() {
  TriangleMesh mesh;
  const Eigen::Vector3f h(0.064f, 0.1285f, 0.0595f);
  for (int i = 0; i < 8; ++i)
    mesh.vertices.emplace_back(i & 1 ? h.x() : -h.x(), i & 2 ? h.y() : -h.y(), i & 4 ? h.z() : -h.z());
  mesh.faces = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
                {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
  return mesh;
}

inline recording::RecordedAction recordedPush(int loop, int attempt, bool success, const std::string& message) {
  recording::RecordedAction a;
  a.type = recording::RecordedAction::Type::Push;
  a.loop = loop;
  a.attempt = attempt;
  a.push.contact_W = {-0.064, 0.01 * attempt, 0.06};
  a.push.direction_W = Eigen::Vector3d::UnitX();
  a.push.distance = 0.02;
  a.result = {success, message, 1.25, Pose3::Identity()};
  a.call_s = 0.5;
  return a;
}

inline recording::RecordedAction recordedChange(int loop, int attempt, SupportTask task, bool success,
                                                const std::string& message) {
  recording::RecordedAction a;
  a.type = recording::RecordedAction::Type::SupportChange;
  a.loop = loop;
  a.attempt = attempt;
  a.support_change.task = task;
  a.support_change.obb.extents = {0.128, 0.257, 0.119};
  a.support_change.obb.T_W_B.translation() = Eigen::Vector3d(0, 0, 0.0595);
  Pose3 flip(Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitX()));
  a.result = {success, message, 9.5, success ? flip : Pose3::Identity()};
  return a;
}

/// The script of the replay tests, in capture order:
///   f0 | push #0 | f1 | push #1 | f2 f3 (a second capture) | change #2 +X+Z fails |
///   change #3 +Y+Z succeeds | f4 | push #4 (loop 2) | f5
inline void writeSyntheticRecording(const std::filesystem::path& folder, int width = 64, int height = 48) {
  recording::Writer writer(folder.string(), "synthetic test recording");
  writer.writeObject("synthetic_box", syntheticBoxMesh());
  const Intrinsics K = syntheticIntrinsics(width, height);
  const auto frame = [&](int n) {
    const Pose3 pose = syntheticObjectPose(n);
    writer.addFrame(syntheticFrame(n, K), &pose);
  };
  frame(0);
  writer.addAction(recordedPush(0, 0, true, "pushed"));
  frame(1);
  writer.addAction(recordedPush(0, 1, true, "pushed"));
  frame(2);
  frame(3);
  writer.addAction(recordedChange(0, 0, {ObbSide::PosX, ObbSide::PosZ}, false, "unreachable: test"));
  writer.addAction(recordedChange(0, 1, {ObbSide::PosY, ObbSide::PosZ}, true, "support changed: +Y+Z"));
  writer.addEstimates({{0, {ObbSide::PosX, ObbSide::PosZ}, {false, 0.0, "unreachable: test"}},
                       {0, {ObbSide::PosY, ObbSide::PosZ}, {true, 2.5, ""}}});
  frame(4);
  writer.addAction(recordedPush(1, 0, true, "pushed"));
  frame(5);
}

}  // namespace aom::test
