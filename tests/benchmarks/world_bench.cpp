// aom-bench-world: cost of the simulated world. One 640 x 480 RGB-D frame
// (Kinect v1 model on, one core) and one push of physics, medians of repeats.
// The last two lines are machine-readable: render_ms_median, push_s_median.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <vector>

#include "sim_host.hpp"

namespace {

double median(std::vector<double> values) {
  std::sort(values.begin(), values.end());
  return values[values.size() / 2];
}

template <class Body>
double seconds(Body&& body) {
  const auto start = std::chrono::steady_clock::now();
  body();
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace

int main() {
  aom::test::SimHost sim("world: {plugin: mujoco_world}\ncamera: {plugin: sim_kinect_v1}\narm: {plugin: sim_arm}\n");
  std::vector<double> render, render_exact, push;
  sim.camera().capture();  // warm up
  for (int i = 0; i < 15; ++i) render.push_back(seconds([&] { sim.camera().capture(); }));
  for (int i = 0; i < 7; ++i) {
    const aom::Pose3 T = sim.truth().objectPose();
    aom::PushAction action;  // the near long face, off-centre, inwards (chosen from ground truth: a benchmark)
    action.contact_W = T * Eigen::Vector3d(-0.064, 0.1, 0.0);
    action.contact_W.z() = 0.06;
    action.direction_W = T.linear().col(0);
    action.direction_W.z() = 0;
    action.direction_W.normalize();
    push.push_back(seconds([&] { sim.arm().push(action); }));
  }
  aom::test::SimHost exact("world: {plugin: mujoco_world}\ncamera: {plugin: sim_kinect_v1, noise: none}\n");
  for (int i = 0; i < 15; ++i) render_exact.push_back(seconds([&] { exact.camera().capture(); }));

  std::printf("%-40s %10s %10s %10s\n", "measure", "median", "min", "max");
  const auto row = [](const char* name, const std::vector<double>& v, double scale, const char* unit) {
    std::printf("%-40s %9.1f%s %9.1f%s %9.1f%s\n", name, median(v) * scale, unit,
                *std::min_element(v.begin(), v.end()) * scale, unit, *std::max_element(v.begin(), v.end()) * scale, unit);
  };
  row("frame 640x480, kinect_v1 noise (1 core)", render, 1000, "ms");
  row("frame 640x480, noise none (1 core)", render_exact, 1000, "ms");
  row("push (approach, push 5 cm, retreat)", push, 1, "s ");
  std::printf("ratio noisy/exact frame: %.2f\n", median(render) / median(render_exact));
  std::printf("render_ms_median: %.1f\n", median(render) * 1000);
  std::printf("push_s_median: %.3f\n", median(push));
  return 0;
}
