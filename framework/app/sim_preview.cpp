// aom sim-preview: what the simulated camera sees, before and after pushes,
// as pictures and a point cloud a person can look at.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <aom/arm.hpp>
#include <aom/camera.hpp>

#include "aom/core/config.hpp"
#include "aom/core/instances.hpp"
#include "commands.hpp"

namespace aom::app {
namespace {
namespace fs = std::filesystem;

void writeImages(const RgbdFrame& frame, const fs::path& folder) {
  const Intrinsics& K = frame.intrinsics;
  cv::Mat rgb(K.height, K.width, CV_8UC3, const_cast<std::uint8_t*>(frame.rgb.data()));
  cv::Mat bgr;
  cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
  cv::imwrite((folder / "rgb.png").string(), bgr);
  // Depth 0.4 m (red) to 1.6 m (blue); no return is black.
  cv::Mat scaled(K.height, K.width, CV_8UC1), colour;
  for (int v = 0; v < K.height; ++v)
    for (int u = 0; u < K.width; ++u) {
      const float z = frame.depthAt(u, v);
      scaled.at<std::uint8_t>(v, u) = std::isfinite(z) ? std::uint8_t(std::clamp(255.0 * (1.6 - z) / 1.2, 1.0, 255.0)) : 0;
    }
  cv::applyColorMap(scaled, colour, cv::COLORMAP_JET);
  colour.setTo(cv::Scalar(0, 0, 0), scaled == 0);
  cv::imwrite((folder / "depth.png").string(), colour);
}

/// Every valid pixel back-projected into the table frame, with its colour.
void writeCloud(const RgbdFrame& frame, const fs::path& file) {
  const Intrinsics& K = frame.intrinsics;
  std::vector<std::pair<Eigen::Vector3d, std::size_t>> points;
  for (int v = 0; v < K.height; ++v)
    for (int u = 0; u < K.width; ++u)
      if (const float z = frame.depthAt(u, v); std::isfinite(z))
        points.push_back({frame.T_W_C * K.backProject(u, v, z), std::size_t(v) * K.width + u});
  std::ofstream out(file);
  out << "ply\nformat ascii 1.0\ncomment table frame, metres\nelement vertex " << points.size()
      << "\nproperty float x\nproperty float y\nproperty float z\nproperty uchar red\nproperty uchar green\n"
         "property uchar blue\nend_header\n";
  for (const auto& [p, i] : points)
    out << float(p.x()) << ' ' << float(p.y()) << ' ' << float(p.z()) << ' ' << int(frame.rgb[3 * i]) << ' '
        << int(frame.rgb[3 * i + 1]) << ' ' << int(frame.rgb[3 * i + 2]) << '\n';
}

void writeView(Camera& camera, const fs::path& folder) {
  fs::create_directories(folder);
  const RgbdFrame frame = camera.capture();
  writeImages(frame, folder);
  writeCloud(frame, folder / "cloud.ply");
}

/// A preview push, chosen from what the camera sees (no ground truth): the
/// object point leftmost in the image, pushed along the line of sight at
/// half the object's visible height, so the object turns about the table normal.
std::optional<PushAction> previewPush(Camera& camera) {
  const RgbdFrame frame = camera.capture();
  const Intrinsics& K = frame.intrinsics;
  double best_u = K.width, top = 0.0;
  Eigen::Vector3d best = Eigen::Vector3d::Zero();
  for (int v = 0; v < K.height; ++v)
    for (int u = 0; u < K.width; ++u) {
      const float z = frame.depthAt(u, v);
      if (!std::isfinite(z)) continue;
      const Eigen::Vector3d p = frame.T_W_C * K.backProject(u, v, z);
      if (p.z() < 0.01 || p.head<2>().norm() > 0.4) continue;  // the object: above the table, near its centre
      top = std::max(top, p.z());
      if (u < best_u) best_u = u, best = p;
    }
  if (best_u >= K.width) return std::nullopt;
  PushAction push;
  const Eigen::Vector3d forward = frame.T_W_C.linear().col(2);
  push.direction_W = Eigen::Vector3d(forward.x(), forward.y(), 0.0).normalized();
  push.contact_W = Eigen::Vector3d(best.x(), best.y(), 0.5 * top);
  push.distance = 0.03;
  return push;
}

}  // namespace

int simPreviewCommand(const ConfigOptions& options, const std::string& out, int pushes) {
  core::PluginRegistry registry;
  core::ResolvedConfig config;
  if (!resolveOrReport(options, registry, config)) return kExitInvalid;
  core::RunLog log;
  fs::create_directories(out);
  try {
    core::InstanceSet instances(config, registry, log, out);
    auto* camera = instances.get<Camera>("camera");
    if (camera == nullptr) {
      std::cerr << config.source << ": sim-preview needs a 'camera' instance\n";
      return kExitInvalid;
    }
    writeView(*camera, fs::path(out) / "settled");
    log.info("wrote " + (fs::path(out) / "settled").string());
    auto* arm = instances.get<Arm>("arm");
    if (pushes > 0 && arm == nullptr) {
      std::cerr << config.source << ": --pushes needs an 'arm' instance\n";
      return kExitInvalid;
    }
    for (int i = 1; i <= pushes; ++i) {
      const auto push = previewPush(*camera);
      if (!push) {
        log.error("push " + std::to_string(i) + ": the object is not in view");
        return kExitFailure;
      }
      const ActionResult result = arm->push(*push);
      log.info("push " + std::to_string(i) + ": " + (result.success ? "done" : "failed: " + result.message));
      const fs::path folder = fs::path(out) / ("push_" + std::to_string(i));
      writeView(*camera, folder);
      log.info("wrote " + folder.string());
    }
  } catch (const core::InstanceError& e) {
    log.error(core::Problem{e.location(), e.id(), e.what()}.format());
    return kExitFailure;
  }
  return kExitOk;
}

}  // namespace aom::app
