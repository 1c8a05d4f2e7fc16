// Simulated views through the five-state map: one DDA ray per pixel, stopping
// at the first voxel that is not empty. This runs for every candidate support
// change (17 x ~24 views per loop), so the per-pixel work is kept to the slab
// test and the integer walk: ray directions are built incrementally along a
// row, and distinct voxels are counted with a byte bitmap, not a set.
#include <aom/planning/voxel_map.hpp>

#include <algorithm>
#include <string>
#include <thread>

#include <aom/parallel.hpp>

#include <aom/errors.hpp>

namespace aom::planning {
namespace {

constexpr std::uint8_t kEmpty = std::uint8_t(VoxelState::Empty);
constexpr std::uint8_t kOccupied = std::uint8_t(VoxelState::Occupied);
constexpr std::uint8_t kOcplane = std::uint8_t(VoxelState::Ocplane);

struct Counter {
  const std::uint8_t* states;
  std::vector<std::uint8_t> seen;
  ViewHits hits;

  void hit(std::int64_t n) {
    const std::uint8_t v = states[n];
    if ((v != kOccupied && v != kOcplane) || seen[std::size_t(n)]) return;
    seen[std::size_t(n)] = 1;
    (v == kOccupied ? hits.occupied : hits.ocplane) += 1;
  }
};

/// One ray: o and d in voxel units of G, t in metres of camera depth;
/// s0 + t sd is the clip-plane value along the ray (sd = 0 and s0 = 1 when off).
void castRay(const double o[3], const double d[3], double s0, double sd, const Eigen::Vector3i& dims,
             Counter& counter) {
  const dda::GridRay ray(o, d);
  if (s0 < 0.0) return;  // the camera is below the clip plane: the ray is stopped at once
  const double t_clip = sd < 0.0 ? -s0 / sd : std::numeric_limits<double>::infinity();
  double t0 = 0.0, t1 = t_clip;
  if (!dda::clipToGrid(ray, dims, t0, t1)) return;
  ++counter.hits.rays;
  const std::uint8_t* const s = counter.states;
  dda::walkGrid(ray, dims, t0, [&](std::int64_t n, double t_leave) {
    if (s[n] != kEmpty) {
      counter.hit(n);
      return false;
    }
    return t_leave < t_clip;
  });
}

/// Pixel rectangle [u0, u1) x [v0, v1) holding every pixel whose ray can
/// meet the grid: the bounding box of the projected grid corners, one pixel
/// of slack. The whole image when a corner is not in front of the camera.
/// About half the pixels of a candidate view miss the grid; this skips them
/// without a slab test.
Eigen::Vector4i gridRectangle(const VoxelMap& map, const VirtualView& view) {
  const Intrinsics& K = view.intrinsics;
  const Pose3 T_C_G = view.T_G_C.inverse(Eigen::Isometry);
  double u0 = 1e300, u1 = -1e300, v0 = 1e300, v1 = -1e300;
  for (int corner = 0; corner < 8; ++corner) {
    const Eigen::Vector3d g(corner & 1 ? map.dims().x() : 0, corner & 2 ? map.dims().y() : 0,
                            corner & 4 ? map.dims().z() : 0);
    const Eigen::Vector3d p = T_C_G * (g * map.voxelSize());
    if (!(p.z() > 1e-9)) return {0, K.width, 0, K.height};
    const Eigen::Vector2d px = K.project(p);
    u0 = std::min(u0, px.x()), u1 = std::max(u1, px.x()), v0 = std::min(v0, px.y()), v1 = std::max(v1, px.y());
  }
  const auto clampTo = [](double x, int hi) { return int(std::clamp(x, 0.0, double(hi))); };
  return {clampTo(std::floor(u0) - 1, K.width), clampTo(std::ceil(u1) + 2, K.width),
          clampTo(std::floor(v0) - 1, K.height), clampTo(std::ceil(v1) + 2, K.height)};
}

void castView(const VoxelMap& map, const VirtualView& view, const Eigen::Vector4d& plane, Counter& counter) {
  const Intrinsics& K = view.intrinsics;
  const double inv_voxel = 1.0 / map.voxelSize();
  const Eigen::Matrix3d R = view.T_G_C.linear();
  const Eigen::Vector3d origin = view.T_G_C.translation();
  const Eigen::Vector3d o = origin * inv_voxel;
  const Eigen::Vector3d n = plane.head<3>();
  const bool clipping = n.squaredNorm() > 0.0;
  const double s0 = clipping ? n.dot(origin) + plane.w() : 1.0;
  // Direction of pixel (u, v) for unit depth: R (x, y, 1); x grows by 1/fx a pixel.
  const Eigen::Vector3d du = R.col(0) / K.fx;
  const Eigen::Vector3d dv = R.col(1) / K.fy;
  const Eigen::Vector3d d00 = R.col(2) - K.cx * du - K.cy * dv;
  const Eigen::Vector3i& dims = map.dims();
  const Eigen::Vector4i box = gridRectangle(map, view);
  for (int v = box[2]; v < box[3]; ++v) {
    Eigen::Vector3d dir = d00 + v * dv + box[0] * du;
    for (int u = box[0]; u < box[1]; ++u, dir += du) {
      const double d[3] = {dir.x() * inv_voxel, dir.y() * inv_voxel, dir.z() * inv_voxel};
      castRay(o.data(), d, s0, clipping ? n.dot(dir) : 0.0, dims, counter);
    }
  }
}

void checkInputs(const std::vector<VirtualView>& views, const Eigen::Vector4d& plane) {
  if (!plane.allFinite())
    throw InvalidInputError("castViews: clip_plane_G is not finite: pass (n, d) of the table in G, or zero to disable");
  for (std::size_t i = 0; i < views.size(); ++i) {
    const VirtualView& v = views[i];
    const std::string which = "castViews: view " + std::to_string(i) + ": ";
    if (!v.T_G_C.matrix().allFinite())
      throw InvalidInputError(which + "T_G_C is not finite: pass the camera pose in the grid frame");
    if (!(v.intrinsics.fx > 0.0) || !(v.intrinsics.fy > 0.0) || !std::isfinite(v.intrinsics.fx + v.intrinsics.fy) ||
        !std::isfinite(v.intrinsics.cx + v.intrinsics.cy))
      throw InvalidInputError(which + "intrinsics fx = " + std::to_string(v.intrinsics.fx) + ", fy = " +
                              std::to_string(v.intrinsics.fy) + ": focal lengths must be finite and > 0 px");
  }
}

}  // namespace

ViewHits castViews(const VoxelMap& map, const std::vector<VirtualView>& views, const Eigen::Vector4d& clip_plane_G) {
  checkInputs(views, clip_plane_G);
  // The views on all cores, each worker with its own bitmap of voxels hit;
  // distinct voxels are counted on the union, so any split gives the same hits.
  const std::size_t workers = std::max<std::size_t>(1, std::min<std::size_t>(views.size(), std::thread::hardware_concurrency()));
  const std::uint8_t* states = map.data().data();
  std::vector<Counter> counters(workers, Counter{states, std::vector<std::uint8_t>(map.data().size(), 0), {}});
  parallelFor(
      workers,
      [&](std::size_t w) {
        for (std::size_t v = w; v < views.size(); v += workers) castView(map, views[v], clip_plane_G, counters[w]);
      },
      1);
  ViewHits hits;
  for (const Counter& c : counters) hits.rays += c.hits.rays;
  for (std::size_t n = 0; n < map.data().size(); ++n) {
    bool seen = false;
    for (const Counter& c : counters) seen |= c.seen[n] != 0;
    if (seen) (states[n] == kOccupied ? hits.occupied : hits.ocplane) += 1;
  }
  return hits;
}

}  // namespace aom::planning
