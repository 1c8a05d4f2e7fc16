#include "perception_support.hpp"

#include <sstream>

#include "sim_host.hpp"

namespace aom::test {

namespace {

std::string cameraYaml(const std::string& noise) { return "camera: {plugin: sim_kinect_v1, noise: " + noise + "}\n"; }

TruthFrame capture(SimHost& sim) {
  TruthFrame result;
  result.frame = sim.camera().capture();
  result.T_W_O = sim.truth().objectPose();
  extractObject(result, result.T_W_O.translation());
  return result;
}

}  // namespace

void extractObject(TruthFrame& f, const Eigen::Vector3d& centre, double radius, double min_height) {
  const Intrinsics& K = f.frame.intrinsics;
  f.mask = {K.width, K.height, std::vector<std::uint8_t>(K.pixelCount(), 0)};
  f.object_W = {};
  for (int v = 0; v < K.height; ++v)
    for (int u = 0; u < K.width; ++u) {
      const float z = f.frame.depthAt(u, v);
      if (!std::isfinite(z)) continue;
      const Eigen::Vector3d p = f.frame.T_W_C * K.backProject(u, v, z);
      if (p.z() < min_height || (p - centre).head<2>().norm() > radius) continue;
      const std::int32_t pixel = v * K.width + u;
      f.mask.data[std::size_t(pixel)] = 1;
      f.object_W.xyz.push_back(p.cast<float>());
      f.object_W.rgb.push_back({f.frame.rgb[3 * pixel], f.frame.rgb[3 * pixel + 1], f.frame.rgb[3 * pixel + 2]});
      f.object_W.pixel.push_back(pixel);
    }
}

TruthFrame frameAtYaw(double yaw_deg, const std::string& noise, const std::string& object, std::uint64_t seed) {
  std::ostringstream yaml;
  yaml << "seed: " << seed << "\nworld: {plugin: mujoco_world, object: " << object << ", object_start: [0, 0, " << yaw_deg
       << "]}\n" << cameraYaml(noise);
  SimHost sim(yaml.str());
  return capture(sim);
}

std::vector<TruthFrame> rotationLoop(int pushes, const std::string& noise, std::uint64_t seed) {
  SimHost sim("seed: " + std::to_string(seed) + "\nworld: {plugin: mujoco_world}\narm: {plugin: sim_arm}\n" + cameraYaml(noise));
  std::vector<TruthFrame> frames{capture(sim)};
  for (int i = 0; i < pushes; ++i) {
    // A push near one end of a long side, inwards: turns the box (see the world tests).
    const Pose3 T = sim.truth().objectPose();
    const double side = i % 2 == 0 ? 1.0 : -1.0;
    PushAction push;
    push.contact_W = T * Eigen::Vector3d(-side * 0.064, side * 0.105, 0.0);
    push.contact_W.z() = 0.06;
    push.direction_W = T.linear() * Eigen::Vector3d(side, 0, 0);
    push.direction_W.z() = 0;
    push.direction_W.normalize();
    push.distance = 0.05;
    sim.arm().push(push);
    frames.push_back(capture(sim));
  }
  return frames;
}

double rotationErrorDeg(const Pose3& estimate, const Pose3& truth) {
  return Eigen::AngleAxisd(estimate.linear() * truth.linear().transpose()).angle() * 180.0 / M_PI;
}

double translationError(const Pose3& estimate, const Pose3& truth) {
  return (estimate.translation() - truth.translation()).norm();
}

}  // namespace aom::test
