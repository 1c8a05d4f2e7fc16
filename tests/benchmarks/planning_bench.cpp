// aom-bench-planning: the five-state voxel map against OctoMap on the same
// rays, and the cost of castViews for the candidate support changes.
// One function per section; main() prints the summary lines last, in a fixed
// order; the last three are the ones the planning issue names.
//
// Scene: a milk-box-sized box (128 x 257 x 119 mm) standing on the table, seen
// by a Kinect-like camera (640 x 480, f = 525 px) 0.8 m away at 45 degrees
// elevation, depth noise sigma 1 mm along the ray; the rays are cast exactly
// against the box and the table plane.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <ctime>
#include <random>
#include <vector>

#include <octomap/octomap.h>

#include <aom/grasp_evaluator.hpp>
#include <aom/stability_checker.hpp>
#include <aom/task_scorer.hpp>
#include <aom/planning/candidates.hpp>
#include <aom/planning/voxel_map.hpp>

#include "plugin_host.hpp"

namespace {

using aom::planning::VoxelMap;
using aom::planning::VoxelMapSettings;
using aom::planning::VirtualView;
using Clock = std::chrono::steady_clock;
double last_wall_ms = 0.0;

const Eigen::Vector3d kBoxExtents(0.128, 0.257, 0.119);
const Eigen::Vector3d kBoxCentre(0.0, 0.0, 0.119 / 2);

struct Frame {
  Eigen::Vector3d camera_W;
  std::vector<Eigen::Vector3f> object, table;  ///< end points of the rays
};

aom::Obb boxObb() {
  aom::Obb obb;
  obb.T_W_B = Eigen::Translation3d(kBoxCentre) * Eigen::Isometry3d::Identity();
  obb.extents = kBoxExtents;
  return obb;
}

VoxelMapSettings mapSettings(double voxel) {
  VoxelMapSettings s;
  s.voxel = voxel;
  s.margin = 0.003;  // 45 x 88 x 42 voxels at 3 mm
  return s;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

double threadCpuMs() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return ts.tv_sec * 1e3 + ts.tv_nsec * 1e-6;
}

/// CPU time of this thread (ms): the machine is shared, and CPU time does not
/// count the time other processes hold the core. Wall time is printed too.
template <class F>
double timeMs(F&& f) {
  const auto w0 = Clock::now();
  const double t0 = threadCpuMs();
  f();
  last_wall_ms = std::chrono::duration<double, std::milli>(Clock::now() - w0).count();
  return threadCpuMs() - t0;
}

/// Distance along u from o to the box, or a negative number when it misses.
double hitBox(const Eigen::Vector3d& o, const Eigen::Vector3d& u) {
  const Eigen::Vector3d lo = kBoxCentre - kBoxExtents / 2, hi = kBoxCentre + kBoxExtents / 2;
  double t0 = 0.0, t1 = 1e9;
  for (int a = 0; a < 3; ++a) {
    double ta = (lo[a] - o[a]) / u[a], tb = (hi[a] - o[a]) / u[a];
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta), t1 = std::min(t1, tb);
  }
  return t0 < t1 ? t0 : -1.0;
}

/// True when the segment from o to e crosses the grid box (both maps can
/// only change voxels there).
bool crossesGrid(const VoxelMap& map, const Eigen::Vector3d& o, const Eigen::Vector3f& e) {
  const Eigen::Vector3d og = map.T_W_G().inverse() * o / map.voxelSize();
  const Eigen::Vector3d d = map.T_W_G().inverse() * e.cast<double>() / map.voxelSize() - og;
  double t0 = 0.0, t1 = 1.0;
  return aom::planning::dda::clipToGrid(og.data(), d.data(), map.dims(), t0, t1);
}

/// One synthetic frame from azimuth `az`: object points, and table points
/// within 0.35 m of the box (the segmenter's crop), only rays that cross
/// the grid box (the rest change neither map).
Frame renderFrame(const VoxelMap& map, double az, unsigned seed) {
  Frame f;
  const double el = 0.25 * M_PI, dist = 0.8;
  f.camera_W = kBoxCentre + dist * Eigen::Vector3d(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el));
  const Eigen::Vector3d z = (kBoxCentre - f.camera_W).normalized();
  const Eigen::Vector3d x = z.cross(Eigen::Vector3d::UnitZ()).normalized(), y = z.cross(x);
  const aom::Intrinsics K;
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0.0, 0.001);
  for (int v = 0; v < K.height; ++v)
    for (int u = 0; u < K.width; ++u) {
      const Eigen::Vector3d ray = ((u - K.cx) / K.fx * x + (v - K.cy) / K.fy * y + z).normalized();
      const double t = hitBox(f.camera_W, ray);
      if (t > 0) {
        f.object.push_back((f.camera_W + (t + noise(rng)) * ray).cast<float>());
      } else if (ray.z() < 0) {
        const Eigen::Vector3d p = f.camera_W - f.camera_W.z() / ray.z() * ray;
        if ((p - kBoxCentre).head<2>().norm() < 0.35 && crossesGrid(map, f.camera_W, p.cast<float>()))
          f.table.push_back(p.cast<float>());
      }
    }
  return f;
}

/// Section 1: one frame into our map and into OctoMap at the same 3 mm.
/// Fair terms: the same rays (object + table rays that cross the grid box);
/// OctoMap's update is limited to the grid box by its BBX (useBBXLimit), no
/// max range. OctoMap still walks each ray from the camera (its API has no
/// ray start), and it does less work per ray than we do: it marks free and
/// occupied only, we also mark the occluded voxels behind every hit.
double benchIntegration() {
  const double voxel = 0.003;
  const VoxelMap blank(boxObb(), mapSettings(voxel));
  const Frame f = renderFrame(blank, 0.6, 1);

  std::vector<double> ours, octo;
  for (int r = 0; r < 9; ++r) {
    VoxelMap map = blank;
    ours.push_back(timeMs([&] {
      map.integrate(f.camera_W, f.object);
      map.integrateFreeSpace(f.camera_W, f.table);
    }));
  }
  octomap::Pointcloud cloud;
  for (const auto* points : {&f.object, &f.table})
    for (const Eigen::Vector3f& p : *points) cloud.push_back(p.x(), p.y(), p.z());
  const Eigen::Vector3d lo = blank.T_W_G().translation();
  const Eigen::Vector3d hi = lo + blank.dims().cast<double>() * voxel;  // the grid is axis-aligned in W here
  for (int r = 0; r < 3; ++r) {
    octomap::OcTree tree(voxel);
    octomap::point3d bbx_min(float(lo.x()), float(lo.y()), float(lo.z()));
    octomap::point3d bbx_max(float(hi.x()), float(hi.y()), float(hi.z()));
    tree.setBBXMin(bbx_min);  // OctoMap 1.9 takes these by non-const reference
    tree.setBBXMax(bbx_max);
    tree.useBBXLimit(true);
    const octomap::point3d origin(float(f.camera_W.x()), float(f.camera_W.y()), float(f.camera_W.z()));
    octo.push_back(timeMs([&] { tree.insertPointCloud(cloud, origin); }));
  }
  const double a = median(ours), b = median(octo);
  std::printf("== integration of one frame at 3 mm: %zu object + %zu table rays crossing the %d x %d x %d grid\n",
              f.object.size(), f.table.size(), blank.dims().x(), blank.dims().y(), blank.dims().z());
  std::printf("  %-44s %10s\n", "method (median CPU time)", "ms");
  std::printf("  %-44s %10.2f\n", "aom VoxelMap integrate + integrateFreeSpace", a);
  std::printf("  %-44s %10.2f\n", "OctoMap 1.9 OcTree::insertPointCloud (BBX)", b);
  std::printf("  ratio OctoMap / aom: %.1f x\n\n", b / a);
  return b / a;
}

/// The 24 proper rotations of a cube (signed permutation matrices, det +1).
std::vector<Eigen::Matrix3d> cubeRotations() {
  std::vector<Eigen::Matrix3d> out;
  const int perms[6][3] = {{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}};
  for (const auto& p : perms)
    for (int signs = 0; signs < 8; ++signs) {
      Eigen::Matrix3d R = Eigen::Matrix3d::Zero();
      for (int r = 0; r < 3; ++r) R(r, p[r]) = (signs >> r & 1) ? -1.0 : 1.0;
      if (R.determinant() > 0) out.push_back(R);
    }
  return out;
}

/// The map of one loop: four frames around the box, the support, ocplane.
VoxelMap loopMap(double voxel) {
  VoxelMap map(boxObb(), mapSettings(voxel));
  map.markSupport(0.0);
  for (int i = 0; i < 4; ++i) {
    const Frame f = renderFrame(map, 0.6 + i * M_PI / 2, 10 + unsigned(i));
    map.integrate(f.camera_W, f.object);
    map.integrateFreeSpace(f.camera_W, f.table);
  }
  map.labelOcplane();
  return map;
}

/// 24 views (8 azimuths x 3 elevations, 0.8 m) of the map turned by R about
/// its centre, one pixel about one voxel at the object; and the table plane.
std::vector<VirtualView> candidateViews(const VoxelMap& map, const Eigen::Matrix3d& R, Eigen::Vector4d& plane) {
  const double voxel = map.voxelSize(), dist = 0.8;
  const Eigen::Vector3d c_G = map.dims().cast<double>() * voxel / 2;
  const Eigen::Vector3d n_G = R.transpose() * Eigen::Vector3d::UnitZ();
  const double z_min = -(R.cwiseAbs() * kBoxExtents).z() / 2;  // lowest point of the turned box
  plane << n_G, -n_G.dot(c_G) - z_min;
  const int size = int(std::ceil(kBoxExtents.norm() / voxel));
  std::vector<VirtualView> views;
  for (double el : {0.35, 0.7, 1.05})
    for (int a = 0; a < 8; ++a) {
      const double az = a * M_PI / 4;
      const Eigen::Vector3d eye_N = dist * Eigen::Vector3d(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el));
      const Eigen::Vector3d z = -eye_N.normalized(), x = z.cross(Eigen::Vector3d::UnitZ()).normalized(), y = z.cross(x);
      VirtualView view;
      view.T_G_C.linear() = R.transpose() * (Eigen::Matrix3d() << x, y, z).finished();
      view.T_G_C.translation() = R.transpose() * eye_N + c_G;
      view.intrinsics.width = view.intrinsics.height = size;
      view.intrinsics.fx = view.intrinsics.fy = dist / voxel;
      view.intrinsics.cx = view.intrinsics.cy = (size - 1) / 2.0;
      views.push_back(view);
    }
  return views;
}

/// Section 2: castViews for 17 candidate support changes x 24 views; returns
/// the median total over the 17 calls (ms).
double benchCastViews(double voxel) {
  const VoxelMap map = loopMap(voxel);
  const std::vector<Eigen::Matrix3d> rotations = cubeRotations();
  std::vector<std::vector<VirtualView>> candidates;
  std::vector<Eigen::Vector4d> planes;
  for (std::size_t i = 1; i <= 17; ++i) {  // rotation 0 is the identity: no change
    planes.emplace_back();
    candidates.push_back(candidateViews(map, rotations[i], planes.back()));
  }
  std::vector<double> totals;
  std::int64_t rays = 0, seen = 0;
  for (int r = 0; r < 5; ++r) {
    rays = seen = 0;
    totals.push_back(timeMs([&] {
      for (std::size_t i = 0; i < candidates.size(); ++i) {
        const aom::planning::ViewHits hits = aom::planning::castViews(map, candidates[i], planes[i]);
        rays += hits.rays, seen += hits.occupied + hits.ocplane;
      }
    }));
  }
  const double total = median(totals);
  const auto n = map.counts();
  std::printf("== castViews at %.1f mm: %d x %d x %d map (occupied %lld, ocplane %lld), 17 x 24 views of %d x %d px\n",
              voxel * 1e3, map.dims().x(), map.dims().y(), map.dims().z(), (long long)n.occupied,
              (long long)n.ocplane, candidates[0][0].intrinsics.width, candidates[0][0].intrinsics.height);
  std::printf("  total %.2f ms (median of 5), %.3f ms a castViews call, %lld rays in the grid, %lld voxels seen\n\n",
              total, total / 17, (long long)rays, (long long)seen);
  return total;
}

/// Section 3: evaluateCandidates as the pipeline calls it: 17 simulated
/// loops (one view per expected 15 deg push, from the real camera's distance
/// and elevation), the parallel_jaw, obb_center and product plugins through
/// the host, and no arm cost model (the WAM's inverse kinematics is priced
/// by aom-bench-world). Returns the median total (ms).
double benchCandidates(double voxel) {
  const VoxelMap map = loopMap(voxel);
  aom::PointCloud model;
  for (int i = 0; i < 4; ++i) {
    const Frame f = renderFrame(map, 0.6 + i * M_PI / 2, 10 + unsigned(i));
    model.xyz.insert(model.xyz.end(), f.object.begin(), f.object.end());
  }
  aom::test::PluginHost judges(
      "grasp_evaluator: {plugin: parallel_jaw}\nstability_checker: {plugin: obb_center}\ntask_scorer: {plugin: product}\n");
  aom::planning::PlanningScene scene;
  scene.model_W = &model;
  scene.obb = boxObb();
  scene.map = &map;
  scene.T_W_camera.translation() = kBoxCentre + 0.8 * Eigen::Vector3d(std::cos(0.7), 0.0, std::sin(0.7));
  const aom::planning::PlanningPlugins plugins{&judges.get<aom::GraspEvaluator>(), &judges.get<aom::StabilityChecker>(),
                                               &judges.get<aom::TaskScorer>(), nullptr};
  std::vector<double> totals;
  std::vector<aom::planning::CandidateEvaluation> result;
  for (int r = 0; r < 5; ++r) totals.push_back(timeMs([&] { result = aom::planning::evaluateCandidates(scene, plugins); }));
  const int best = aom::planning::bestCandidate(result);
  std::printf("== evaluateCandidates at %.1f mm: 17 candidates x %d views, %zu model points: %.2f ms (median of 5), "
              "best %s\n\n",
              voxel * 1e3, result.front().views, model.size(), median(totals),
              best >= 0 ? result[std::size_t(best)].factors.task.name().c_str() : "none");
  return median(totals);
}

}  // namespace

int main() {
  const double speedup = benchIntegration();
  const double cast_3 = benchCastViews(0.003);
  const double cast_15 = benchCastViews(0.0015);
  std::printf("castViews cost growth 3 mm -> 1.5 mm: %.1f x (8 x the voxels, 4 x the pixels)\n", cast_15 / cast_3);
  const double candidates_3 = benchCandidates(0.003);
  const double candidates_15 = benchCandidates(0.0015);
  std::printf("castviews_ms_3mm: %.2f\n", cast_3);
  std::printf("castviews_ms_1_5mm: %.2f\n", cast_15);
  std::printf("speedup_vs_octomap: %.1f\n", speedup);
  std::printf("candidates_ms_3mm: %.2f\n", candidates_3);
  std::printf("candidates_ms_1_5mm: %.2f\n", candidates_15);
  return 0;
}
