// aom-bench-perception: the method's ICP (icp_color_point_to_plane) against
// PCL IterativeClosestPointWithNormals (point to plane), PCL GICP and
// Open3D 0.16 RegistrationColoredICP on the same simulated frame pairs with
// ground truth; the four feature plugins; and the time of one frame of
// perception (segment + ORB + ICP). Single-threaded throughout: the process
// is pinned to one CPU and OpenMP (Open3D's threading) is set to one thread
// with omp_set_num_threads(1), found at run time in the libgomp that Open3D
// loads.
//
// Times are CPU time of the process (CLOCK_PROCESS_CPUTIME_ID), which counts
// every thread a library might start and is not inflated by other jobs on a
// shared machine; wall time is printed beside it. Each method's time covers
// everything it needs from the raw object clouds: downsampling, normals,
// colour gradients, trees and iterations (not the conversion into PCL or
// Open3D types).
// GCC 12 reports Eigen's unaligned 4-float loads of 3-vectors inside PCL's
// SVD estimation as out of bounds (a false positive on inlined SSE code).
#pragma GCC diagnostic ignored "-Warray-bounds"

#include <dlfcn.h>
#include <sched.h>
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <iostream>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include <open3d/geometry/KDTreeSearchParam.h>
#include <open3d/geometry/PointCloud.h>
#include <open3d/pipelines/registration/ColoredICP.h>
#include <pcl/features/normal_3d.h>
#include <pcl/filters/voxel_grid.h>
#include <pcl/point_types.h>
#include <pcl/registration/gicp.h>
#include <pcl/registration/icp.h>

#include <aom/features.hpp>
#include <aom/registration.hpp>
#include <aom/segmenter.hpp>

#include "perception_support.hpp"
#include "plugin_host.hpp"

namespace aom::bench {
namespace {
using test::TruthFrame;

// --- measuring ----------------------------------------------------------------

struct Clock {
  double cpu = 0.0, wall = 0.0;  // seconds
  static Clock now() {
    timespec c, w;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &c);
    clock_gettime(CLOCK_MONOTONIC, &w);
    return {c.tv_sec + 1e-9 * c.tv_nsec, w.tv_sec + 1e-9 * w.tv_nsec};
  }
};

/// Milliseconds of CPU and wall time spent in `body`.
struct Timing {
  double cpu_ms = 0.0, wall_ms = 0.0;
};
Timing timeIt(const std::function<void()>& body) {
  const Clock a = Clock::now();
  body();
  const Clock b = Clock::now();
  return {1e3 * (b.cpu - a.cpu), 1e3 * (b.wall - a.wall)};
}

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

/// Pins the process to the CPU it runs on and OpenMP to one thread.
std::string runSingleThreaded() {
  cpu_set_t set;
  CPU_ZERO(&set);
  const int cpu = sched_getcpu();
  CPU_SET(cpu < 0 ? 0 : cpu, &set);
  const bool pinned = sched_setaffinity(0, sizeof(set), &set) == 0;
  using SetThreads = void (*)(int);
  const auto set_threads = reinterpret_cast<SetThreads>(dlsym(RTLD_DEFAULT, "omp_set_num_threads"));
  if (set_threads != nullptr) set_threads(1);
  else setenv("OMP_NUM_THREADS", "1", 1);  // no libgomp loaded: nothing reads it later, but say so
  return std::string(pinned ? "pinned to CPU " + std::to_string(cpu) : "not pinned (sched_setaffinity failed)") +
         (set_threads ? ", OpenMP: omp_set_num_threads(1)" : ", OpenMP: not loaded, OMP_NUM_THREADS=1 set");
}

// --- plugins through the host ---------------------------------------------------

/// The host of a one-line config; none if the plugin is not built (or fails to configure).
std::unique_ptr<test::PluginHost> hostOf(const std::string& yaml) {
  try {
    return std::make_unique<test::PluginHost>(yaml, LogLevel::Error);
  } catch (const std::exception&) {
    return nullptr;
  }
}

/// Its instance of `Kind` (id = the kind); null without a host.
template <class Kind>
Kind* instanceOf(const std::unique_ptr<test::PluginHost>& host) {
  return host ? &host->get<Kind>() : nullptr;
}

std::string slot(const std::string& kind, const std::string& plugin) { return kind + ": {plugin: " + plugin + "}\n"; }

// --- the peers ------------------------------------------------------------------

// The peers get what the method uses: our finest voxel (4 mm) and, where a
// library works coarse to fine, our two levels (12 mm, 4 mm) with our
// correspondence distances (4 cm, 1 cm). Single-level ICP needs the coarse
// distance (4 cm) to reach from the identity guess.
constexpr double kFineVoxel = 0.004, kCoarseVoxel = 0.012, kCoarseDistance = 0.04, kFineDistance = 0.01;

using PclNormalCloud = pcl::PointCloud<pcl::PointNormal>;
using PclCloud = pcl::PointCloud<pcl::PointXYZ>;

PclCloud::Ptr toPcl(const PointCloud& cloud) {
  PclCloud::Ptr out(new PclCloud);
  for (const auto& p : cloud.xyz)
    if (p.allFinite()) out->push_back(pcl::PointXYZ(p.x(), p.y(), p.z()));
  return out;
}

PclCloud::Ptr pclVoxel(const PclCloud::Ptr& cloud, double voxel) {
  pcl::VoxelGrid<pcl::PointXYZ> grid;
  grid.setLeafSize(float(voxel), float(voxel), float(voxel));
  grid.setInputCloud(cloud);
  PclCloud::Ptr out(new PclCloud);
  grid.filter(*out);
  return out;
}

PclNormalCloud::Ptr pclWithNormals(const PclCloud::Ptr& cloud) {
  pcl::NormalEstimation<pcl::PointXYZ, pcl::Normal> estimation;
  estimation.setInputCloud(cloud);
  estimation.setSearchMethod(pcl::search::KdTree<pcl::PointXYZ>::Ptr(new pcl::search::KdTree<pcl::PointXYZ>));
  estimation.setKSearch(10);
  pcl::PointCloud<pcl::Normal> normals;
  estimation.compute(normals);
  PclNormalCloud::Ptr out(new PclNormalCloud);
  pcl::concatenateFields(*cloud, normals, *out);
  // Points whose neighbourhood gave no normal would poison the LLS system.
  PclNormalCloud::Ptr kept(new PclNormalCloud);
  for (const auto& p : *out)
    if (std::isfinite(p.normal_x)) kept->push_back(p);
  return kept;
}

Pose3 toPose(const Eigen::Matrix4f& m) {
  Pose3 T = Pose3::Identity();
  T.matrix() = m.cast<double>();
  return T;
}

Pose3 pclPointToPlane(const PclCloud::Ptr& source, const PclCloud::Ptr& target) {
  const auto s = pclWithNormals(pclVoxel(source, kFineVoxel)), t = pclWithNormals(pclVoxel(target, kFineVoxel));
  pcl::IterativeClosestPointWithNormals<pcl::PointNormal, pcl::PointNormal> icp;
  icp.setMaxCorrespondenceDistance(kCoarseDistance);
  icp.setMaximumIterations(50);
  icp.setTransformationEpsilon(1e-10);
  icp.setEuclideanFitnessEpsilon(1e-12);
  icp.setInputSource(s);
  icp.setInputTarget(t);
  PclNormalCloud aligned;
  icp.align(aligned);
  return toPose(icp.getFinalTransformation());
}

Pose3 pclGicp(const PclCloud::Ptr& source, const PclCloud::Ptr& target) {
  pcl::GeneralizedIterativeClosestPoint<pcl::PointXYZ, pcl::PointXYZ> gicp;
  gicp.setMaxCorrespondenceDistance(kCoarseDistance);
  gicp.setMaximumIterations(50);
  gicp.setInputSource(pclVoxel(source, kFineVoxel));
  gicp.setInputTarget(pclVoxel(target, kFineVoxel));
  PclCloud aligned;
  gicp.align(aligned);
  return toPose(gicp.getFinalTransformation());
}

open3d::geometry::PointCloud toOpen3d(const PointCloud& cloud) {
  open3d::geometry::PointCloud out;
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    if (!cloud.xyz[i].allFinite()) continue;
    out.points_.push_back(cloud.xyz[i].cast<double>());
    const Rgb& c = cloud.rgb[i];
    out.colors_.emplace_back(c.r / 255.0, c.g / 255.0, c.b / 255.0);
  }
  return out;
}

/// Open3D's coloured ICP as its tutorial runs it, on our two levels:
/// downsample, target normals (hybrid search, radius 2 voxels, 30 points),
/// then RegistrationColoredICP (lambda 0.968) from the previous level's pose.
Pose3 open3dColoredIcp(const open3d::geometry::PointCloud& source, const open3d::geometry::PointCloud& target) {
  namespace reg = open3d::pipelines::registration;
  Eigen::Matrix4d T = Eigen::Matrix4d::Identity();
  const double voxels[] = {kCoarseVoxel, kFineVoxel}, distances[] = {kCoarseDistance, kFineDistance};
  const int iterations[] = {50, 30};
  for (int level = 0; level < 2; ++level) {
    const auto s = source.VoxelDownSample(voxels[level]);
    const auto t = target.VoxelDownSample(voxels[level]);
    t->EstimateNormals(open3d::geometry::KDTreeSearchParamHybrid(2.0 * voxels[level], 30));
    const reg::RegistrationResult r = reg::RegistrationColoredICP(
        *s, *t, distances[level], T, reg::TransformationEstimationForColoredICP(0.968),
        reg::ICPConvergenceCriteria(1e-6, 1e-6, iterations[level]));
    T = r.transformation_;
  }
  Pose3 out = Pose3::Identity();
  out.matrix() = T;
  return out;
}

// --- the comparison -------------------------------------------------------------

struct Pair {
  const TruthFrame* target;
  const TruthFrame* source;
  Pose3 truth;
};

struct MethodFigures {
  std::string name;
  std::vector<double> cpu_ms, wall_ms, rotation_deg, translation_mm;
  std::string note;
};

void record(MethodFigures& m, const Timing& t, const Pose3& estimate, const Pose3& truth) {
  m.cpu_ms.push_back(t.cpu_ms);
  m.wall_ms.push_back(t.wall_ms);
  m.rotation_deg.push_back(test::rotationErrorDeg(estimate, truth));
  m.translation_mm.push_back(1e3 * test::translationError(estimate, truth));
}

MethodFigures runPlugin(const std::string& plugin, const std::vector<Pair>& pairs) {
  MethodFigures m{plugin + " (aom)", {}, {}, {}, {}, ""};
  const auto host = hostOf(slot("registration", plugin));
  Registration* registration = instanceOf<Registration>(host);
  if (registration == nullptr) {
    m.note = "not built";
    return m;
  }
  for (const Pair& p : pairs) {
    RegistrationResult r;
    const Timing t = timeIt([&] { r = registration->align(p.source->object_W, p.target->object_W, Pose3::Identity()); });
    record(m, t, r.T_target_source, p.truth);
  }
  return m;
}

std::vector<MethodFigures> compareRegistration(const std::vector<Pair>& pairs) {
  std::vector<MethodFigures> methods;
  methods.push_back(runPlugin("icp_color_point_to_plane", pairs));
  MethodFigures plane{"PCL IterativeClosestPointWithNormals", {}, {}, {}, {}, ""};
  MethodFigures gicp{"PCL GeneralizedIterativeClosestPoint", {}, {}, {}, {}, ""};
  MethodFigures o3d{"Open3D 0.16 RegistrationColoredICP", {}, {}, {}, {}, ""};
  for (const Pair& p : pairs) {
    const auto s = toPcl(p.source->object_W), t = toPcl(p.target->object_W);
    Pose3 T;
    record(plane, timeIt([&] { T = pclPointToPlane(s, t); }), T, p.truth);
    record(gicp, timeIt([&] { T = pclGicp(s, t); }), T, p.truth);
    const auto so = toOpen3d(p.source->object_W), to = toOpen3d(p.target->object_W);
    record(o3d, timeIt([&] { T = open3dColoredIcp(so, to); }), T, p.truth);
  }
  methods.push_back(plane);
  methods.push_back(gicp);
  methods.push_back(o3d);
  methods.push_back(runPlugin("colored_icp", pairs));
  return methods;
}

void printRegistration(const std::vector<MethodFigures>& methods, std::size_t pairs) {
  std::printf("\n== pairwise registration: %zu consecutive pairs of a milk_box_blue push loop (Kinect noise), identity "
              "guess (true motion ~10.6 deg, ~3 cm)\n",
              pairs);
  std::printf("%-40s %9s %9s %10s %10s %9s %9s\n", "method", "cpu ms", "wall ms", "rot deg", "rot max", "trans mm",
              "trans max");
  for (const MethodFigures& m : methods) {
    if (m.cpu_ms.empty()) {
      std::printf("%-40s %s\n", m.name.c_str(), m.note.c_str());
      continue;
    }
    std::printf("%-40s %9.2f %9.2f %10.3f %10.3f %9.2f %9.2f\n", m.name.c_str(), median(m.cpu_ms), median(m.wall_ms),
                median(m.rotation_deg), *std::max_element(m.rotation_deg.begin(), m.rotation_deg.end()),
                median(m.translation_mm), *std::max_element(m.translation_mm.begin(), m.translation_mm.end()));
  }
  std::printf("(medians over the pairs; cpu = process CPU time)\n");
}

// --- features and the per-frame pipeline ----------------------------------------

void compareFeatures(const std::vector<TruthFrame>& frames) {
  std::printf("\n== feature plugins: consecutive frame pairs, time and inliers (medians)\n");
  std::printf("%-40s %9s %9s %9s %10s %10s %10s %10s\n", "plugin", "cpu ms", "wall ms", "inliers", "rot deg",
              "trans mm", "icp rot", "icp mm");
  // What the guess is for: ICP (the default registration) from it.
  const auto icp_host = hostOf(slot("registration", "icp_color_point_to_plane"));
  Registration* icp = instanceOf<Registration>(icp_host);
  const std::vector<std::pair<std::string, std::string>> variants = {
      {"asift", ""},
      {"asift", "more_views_below_inliers: 0"},
      {"asift", "roll_span_deg: 180"},
      {"asift", "roll_span_deg: 180, max_tilt: 3"},
      {"asift", "image_scale: 1.0"},
      {"asift", "image_scale: 0.35"},
      {"asift", "flann_checks: 32"},
      {"asift", "contrast_threshold: 0.06"},
      {"sift", ""},
      {"orb", ""},
      {"akaze", ""}};
  for (const auto& [plugin, keys] : variants) {
    const std::string label = keys.empty() ? plugin : plugin + " " + keys;
    const auto host = hostOf("features: {plugin: " + plugin + (keys.empty() ? "" : ", " + keys) + "}\n");
    Features* matcher = instanceOf<Features>(host);
    if (matcher == nullptr) {
      std::printf("%-40s not built\n", label.c_str());
      continue;
    }
    std::vector<double> cpu, wall, inliers, rotation, translation, icp_rotation, icp_translation;
    for (std::size_t i = 0; i + 1 < frames.size(); ++i) {
      const TruthFrame &a = frames[i], &b = frames[i + 1];
      InitialGuess g;
      const Timing t = timeIt([&] { g = matcher->estimate(a.frame, a.mask, b.frame, b.mask); });
      const Pose3 truth = a.T_W_O * b.T_W_O.inverse();
      cpu.push_back(t.cpu_ms);
      wall.push_back(t.wall_ms);
      inliers.push_back(g.inliers);
      rotation.push_back(test::rotationErrorDeg(g.T_previous_current, truth));
      translation.push_back(1e3 * test::translationError(g.T_previous_current, truth));
      if (icp == nullptr) continue;
      const RegistrationResult r = icp->align(b.object_W, a.object_W, g.T_previous_current);
      icp_rotation.push_back(test::rotationErrorDeg(r.T_target_source, truth));
      icp_translation.push_back(1e3 * test::translationError(r.T_target_source, truth));
    }
    std::printf("%-40s %9.2f %9.2f %9.0f %10.3f %10.2f %10.3f %10.2f\n", label.c_str(), median(cpu), median(wall),
                median(inliers), median(rotation), median(translation), median(icp_rotation), median(icp_translation));
  }
}

struct FramePipeline {
  std::vector<double> cpu_ms, wall_ms, rotation_deg;
  std::vector<double> segment_ms, features_ms, icp_ms;  // CPU time of each stage
  std::string segmentation;
};

/// Per frame after the first: segment it, ORB guess against the previous
/// frame, ICP onto the previous frame's object from that guess.
FramePipeline perFrame(std::vector<TruthFrame> frames) {
  FramePipeline out;
  const auto segmenter_host = hostOf(slot("segmenter", "table_cluster"));
  const auto orb_host = hostOf(slot("features", "orb"));
  const auto icp_host = hostOf(slot("registration", "icp_color_point_to_plane"));
  Segmenter* segmenter = instanceOf<Segmenter>(segmenter_host);
  Features* orb = instanceOf<Features>(orb_host);
  Registration* icp = instanceOf<Registration>(icp_host);
  if (icp == nullptr) return out;
  out.segmentation = segmenter ? "table_cluster" : "table_cluster not built: perception_support extractObject timed instead";
  if (orb == nullptr) out.segmentation += "; orb not built: identity guess";
  const auto segment = [&](TruthFrame& f) {
    if (segmenter == nullptr) {
      test::extractObject(f, f.object_W.empty() ? Eigen::Vector3d::Zero() : Eigen::Vector3d(f.T_W_O.translation()));
      return;
    }
    const Segmentation s = segmenter->segment(f.frame);
    f.object_W = s.object_W;
    f.mask = s.mask;
  };
  segment(frames[0]);
  for (std::size_t i = 1; i < frames.size(); ++i) {
    TruthFrame &previous = frames[i - 1], &current = frames[i];
    Pose3 T = Pose3::Identity(), guess = Pose3::Identity();
    const Timing s = timeIt([&] { segment(current); });
    const Timing f = timeIt([&] {
      if (orb == nullptr) return;
      const InitialGuess g = orb->estimate(previous.frame, previous.mask, current.frame, current.mask);
      if (!g.fallback) guess = g.T_previous_current;
    });
    const Timing r = timeIt([&] {
      if (!current.object_W.empty() && !previous.object_W.empty())
        T = icp->align(current.object_W, previous.object_W, guess).T_target_source;
    });
    out.segment_ms.push_back(s.cpu_ms);
    out.features_ms.push_back(f.cpu_ms);
    out.icp_ms.push_back(r.cpu_ms);
    out.cpu_ms.push_back(s.cpu_ms + f.cpu_ms + r.cpu_ms);
    out.wall_ms.push_back(s.wall_ms + f.wall_ms + r.wall_ms);
    out.rotation_deg.push_back(test::rotationErrorDeg(T, previous.T_W_O * current.T_W_O.inverse()));
  }
  return out;
}

}  // namespace
}  // namespace aom::bench

int main() {
  using namespace aom::bench;
  const std::string threads = runSingleThreaded();
  constexpr int kPushes = 12;
  std::printf("aom-bench-perception: %s\nsimulating %d pushes of milk_box_blue (Kinect v1 noise) ...\n", threads.c_str(),
              kPushes);
  std::fflush(stdout);
  const std::vector<aom::test::TruthFrame> frames = aom::test::rotationLoop(kPushes);
  std::vector<Pair> pairs;
  for (std::size_t i = 0; i + 1 < frames.size(); ++i)
    pairs.push_back({&frames[i], &frames[i + 1], frames[i].T_W_O * frames[i + 1].T_W_O.inverse()});

  const std::vector<MethodFigures> methods = compareRegistration(pairs);
  printRegistration(methods, pairs.size());
  compareFeatures(frames);
  const FramePipeline pipeline = perFrame(frames);
  std::printf("\n== one frame of perception (segment + ORB + ICP), %zu frames: cpu %.2f ms, wall %.2f ms median; "
              "rotation error %.3f deg median\n   cpu medians: segment %.2f ms, ORB %.2f ms, ICP from the ORB guess "
              "%.2f ms\n   segmentation: %s\n",
              pipeline.cpu_ms.size(), median(pipeline.cpu_ms), median(pipeline.wall_ms), median(pipeline.rotation_deg),
              median(pipeline.segment_ms), median(pipeline.features_ms), median(pipeline.icp_ms),
              pipeline.segmentation.c_str());

  const MethodFigures& ours = methods[0];
  if (ours.cpu_ms.empty()) {
    std::fprintf(stderr, "icp_color_point_to_plane is not built; build aom_registration\n");
    return 1;
  }
  const double ours_ms = median(ours.cpu_ms);
  std::printf("\nframe_ms_median: %.2f\n", median(pipeline.cpu_ms));
  std::printf("speedup_vs_pcl_point_to_plane: %.2f\n", median(methods[1].cpu_ms) / ours_ms);
  std::printf("speedup_vs_open3d_colored_icp: %.2f\n", median(methods[3].cpu_ms) / ours_ms);
  std::printf("rotation_error_deg_median: %.3f\n", median(ours.rotation_deg));
  return 0;
}
