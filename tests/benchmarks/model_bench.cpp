// aom-bench-model: the model's statistical outlier removal (20 neighbours,
// 2 standard deviations, as after every loop's merge) against PCL's
// StatisticalOutlierRemoval on the same cloud, with the kept points
// compared; and the final smoothing's time (6 mm, as the default run).
// Usage:
//   aom-bench-model [RUN_DIR/model.ply]
// Without a file (as `make bench` runs it): a 95 x 65 x 195 mm box sampled
// every 2 mm (the model's voxel) with 0.5 mm of noise. Each side runs three
// times and the fastest run counts (the machine may be shared).
#include <time.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <functional>

#include <pcl/filters/statistical_outlier_removal.h>
#include <pcl/point_types.h>

#include <aom/evaluation/metrics.hpp>
#include <aom/perception/model.hpp>

#include "noisy_box.hpp"

namespace {

struct Timing {
  double wall_s = 1e30, cpu_s = 1e30;
};

double cpuSeconds() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return double(t.tv_sec) + 1e-9 * double(t.tv_nsec);
}

Timing fastestOfThree(const std::function<void()>& work) {
  Timing best;
  for (int run = 0; run < 3; ++run) {
    const double cpu = cpuSeconds();
    const auto wall = std::chrono::steady_clock::now();
    work();
    best.wall_s = std::min(best.wall_s, std::chrono::duration<double>(std::chrono::steady_clock::now() - wall).count());
    best.cpu_s = std::min(best.cpu_s, cpuSeconds() - cpu);
  }
  return best;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace aom;
  if (argc > 2) {
    std::fprintf(stderr, "usage: %s [MODEL_PLY] (e.g. a run folder's model.ply; without it a noisy box)\n", argv[0]);
    return 2;
  }
  PointCloud cloud;
  try {
    cloud = argc == 2 ? evaluation::readPlyCloud(argv[1]) : test::noisyBox({0.095f, 0.065f, 0.195f}, 0.002f, 0.0005f);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 1;
  }
  std::printf("aom-bench-model: %zu points from %s\n", cloud.size(), argc == 2 ? argv[1] : "a noisy box");
  pcl::PointCloud<pcl::PointXYZ>::Ptr points(new pcl::PointCloud<pcl::PointXYZ>);
  for (const auto& p : cloud.xyz) points->push_back({p.x(), p.y(), p.z()});
  pcl::Indices pcl_kept;
  const Timing pcl = fastestOfThree([&] {
    pcl::StatisticalOutlierRemoval<pcl::PointXYZ> filter;
    filter.setInputCloud(points);
    filter.setMeanK(20);
    filter.setStddevMulThresh(2.0);
    filter.filter(pcl_kept);
  });
  PointCloud kept;
  const Timing ours = fastestOfThree([&] { kept = perception::removeStatisticalOutliers(cloud, 20, 2.0); });
  bool same = kept.size() == pcl_kept.size();
  for (std::size_t i = 0; same && i < kept.size(); ++i) same = kept.xyz[i] == cloud.xyz[std::size_t(pcl_kept[i])];
  std::printf("%-58s %8s %8s %8s\n", "statistical outlier removal (20 neighbours, 2 sigma)", "wall s", "cpu s", "kept");
  std::printf("%-58s %8.3f %8.3f %8zu\n", "PCL StatisticalOutlierRemoval (kd-tree, one thread)", pcl.wall_s, pcl.cpu_s,
              pcl_kept.size());
  std::printf("%-58s %8.3f %8.3f %8zu\n", "aom removeStatisticalOutliers (NeighbourGrid, all cores)", ours.wall_s,
              ours.cpu_s, kept.size());
  const Timing smoothing = fastestOfThree([&] { perception::smoothSurface(cloud, 0.006, 1, 180.0); });
  std::printf("%-58s %8.3f %8.3f\n", "aom smoothSurface, 6 mm (NeighbourGrid, all cores)", smoothing.wall_s,
              smoothing.cpu_s);
  std::printf("speedup_wall: %.2f\nspeedup_cpu: %.2f\nsame_points: %s\n", pcl.wall_s / ours.wall_s,
              pcl.cpu_s / ours.cpu_s, same ? "yes" : "no");
  return same ? 0 : 1;
}
