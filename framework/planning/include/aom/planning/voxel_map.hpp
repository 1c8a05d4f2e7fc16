#pragma once
// The five-state voxel map of the method: a dense grid over the model's OBB
// plus a margin, one byte per voxel. Views are integrated by 3-D DDA ray
// traversal (Amanatides & Woo 1987) from the camera centre through every
// observed point. Eigen and the standard library only.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include <aom/types.hpp>

namespace aom::planning {

enum class VoxelState : std::uint8_t { Unlabeled = 0, Empty = 1, Occupied = 2, Occluded = 3, Ocplane = 4 };
const char* toString(VoxelState state);

/// Voxels per state: the columns of the method's Table 1.
struct VoxelCounts {
  std::int64_t unlabeled = 0, empty = 0, occupied = 0, occluded = 0, ocplane = 0;
  std::int64_t total() const { return unlabeled + empty + occupied + occluded + ocplane; }
};

struct VoxelMapSettings {
  double voxel = 0.003;                   ///< edge length, m
  double margin = 0.015;                  ///< added to the OBB on every side, m
  std::int64_t max_bytes = 512ll << 20;   ///< refuse larger grids (one byte per voxel)
  /// Voxels closer than this in front of a hit are not carved: a depth error
  /// of the sensor must not carve holes into the surface it measured, which
  /// would leave unknown voxels next to empty ones (false ocplane). m.
  double carve_margin = 0.0;
};

/// Grid frame G: origin at the outer corner of voxel (0, 0, 0), axes along the
/// OBB axes; voxel (i, j, k) spans [i, i+1) x [j, j+1) x [k, k+1) voxels.
/// The grid is centred on the OBB: dims = ceil((extents + 2 margin) / voxel)
/// and the OBB centre is at dims * voxel / 2 in G.
class VoxelMap {
 public:
  /// A map of unlabeled voxels over `obb` grown by the margin. Throws
  /// InvalidInputError for a non-positive voxel or extent, and when the grid
  /// would exceed `max_bytes` (naming both sizes and the settings to change).
  VoxelMap(const Obb& obb, const VoxelMapSettings& settings);

  const Eigen::Vector3i& dims() const { return dims_; }
  double voxelSize() const { return voxel_; }
  const Pose3& T_W_G() const { return T_W_G_; }
  std::int64_t voxelCount() const { return std::int64_t(states_.size()); }
  const std::vector<std::uint8_t>& data() const { return states_; }

  bool contains(const Eigen::Vector3i& v) const {
    return (v.array() >= 0).all() && (v.array() < dims_.array()).all();
  }
  std::int64_t index(const Eigen::Vector3i& v) const {
    return (std::int64_t(v.z()) * dims_.y() + v.y()) * dims_.x() + v.x();
  }
  VoxelState at(const Eigen::Vector3i& v) const { return VoxelState(states_[std::size_t(index(v))]); }
  void set(const Eigen::Vector3i& v, VoxelState state) { states_[std::size_t(index(v))] = std::uint8_t(state); }
  /// Voxel holding a point given in W (may lie outside the grid: check contains()).
  Eigen::Vector3i voxelOf(const Eigen::Vector3d& p_W) const;
  /// Centre of a voxel in W.
  Eigen::Vector3d centreOf(const Eigen::Vector3i& v) const;

  /// The support surface: every voxel whose centre lies below the plane
  /// z = table_z (in W) is space the object cannot occupy and becomes empty,
  /// so the unseen bottom of the object borders empty space and shows up as
  /// ocplane. Call once, before or after integrating.
  void markSupport(double table_z_W = 0.0);

  /// One view of the object: for every finite point, the voxels the ray from
  /// `camera_W` crosses before the point become empty (occupied ones stay),
  /// the point's voxel occupied, the voxels behind it occluded unless already
  /// known (empty or occupied). Points outside the grid carve the voxels the
  /// ray crosses inside it; a point in front of the grid (between the camera
  /// and the grid) leaves every voxel its ray crosses behind it: occluded.
  /// Rays that miss the grid box cost one slab test. Throws
  /// InvalidInputError for a non-finite camera; non-finite points are skipped.
  void integrate(const Eigen::Vector3d& camera_W, const std::vector<Eigen::Vector3f>& points_W);
  /// Rays that end on something other than the object (table, background):
  /// only the voxels before the end become empty.
  void integrateFreeSpace(const Eigen::Vector3d& camera_W, const std::vector<Eigen::Vector3f>& ends_W);

  /// Unknown voxels (unlabeled or occluded) with an empty 6-neighbour become
  /// ocplane; ocplane voxels without one go back to occluded. Call after the
  /// last integrate and before counts() or simulated views.
  void labelOcplane();
  VoxelCounts counts() const;
  /// Centroid (W) of the occupied and occluded voxels: the centre-of-mass
  /// estimate of a solid object. The grid centre when there are none.
  Eigen::Vector3d solidCentroid() const;

  /// Binary file: a text header line (magic, dims, voxel, pose) then the bytes.
  void save(const std::string& path) const;
  /// Throws Error naming the file and what is wrong with it.
  static VoxelMap load(const std::string& path);

 private:
  VoxelMap() = default;
  Pose3 T_W_G_ = Pose3::Identity();
  Eigen::Vector3i dims_ = Eigen::Vector3i::Zero();
  double voxel_ = 0.003;
  double carve_margin_ = 0.0;
  std::vector<std::uint8_t> states_;
};

/// What the rays of a set of views see: distinct voxels where rays stop.
struct ViewHits {
  std::int64_t occupied = 0;  ///< overlap with what is known
  std::int64_t ocplane = 0;   ///< new surface
  std::int64_t rays = 0;      ///< rays that entered the grid
};

/// A virtual pinhole camera; T_G_C is its pose in the grid frame (as the map
/// sits after a hypothetical support change, see candidates).
struct VirtualView {
  Pose3 T_G_C = Pose3::Identity();
  Intrinsics intrinsics;
};

/// Casts one ray per pixel of every view through the map: rays pass empty
/// voxels and stop at the first other one, counted when it is occupied or
/// ocplane (each voxel once over all views). Rays stop where they cross the
/// clip plane n·p + d < 0 (p in G; the table after the change); a zero
/// normal disables it, and a view whose camera is on the negative side sees
/// nothing. Throws InvalidInputError for a non-finite plane or view pose, or
/// intrinsics with fx, fy not > 0.
ViewHits castViews(const VoxelMap& map, const std::vector<VirtualView>& views,
                   const Eigen::Vector4d& clip_plane_G = Eigen::Vector4d::Zero());

/// The ray traversal shared by voxel_map.cpp, view_casting.cpp and the
/// benchmark: inline templates so the visitor inlines into the walk (no
/// std::function in the inner loop). Not a stable API.
namespace dda {

/// A ray o + t d in voxel units of G with the reciprocals of d, shared by
/// the slab test and the walk so that each ray costs three divisions. Along
/// an axis the ray does not move on, inv is 1e300 rather than infinity: the
/// slab test then needs no branch (0 x 1e300 is 0, where 0 x inf is NaN).
struct GridRay {
  double o[3], d[3], inv[3];
  GridRay(const double* origin, const double* direction) {
    for (int a = 0; a < 3; ++a) {
      o[a] = origin[a], d[a] = direction[a];
      inv[a] = d[a] != 0.0 ? 1.0 / d[a] : 1e300;
    }
  }
};

/// floor() without the libm call (the hot loops are built without SSE4.1).
inline int floorInt(double x) {
  const int i = int(x);
  return i - (double(i) > x);
}

/// Slab test (Kay & Kajiya): intersects [t0, t1] with the parameter range of
/// the ray inside the grid box [0, dims]. False when nothing is left.
inline bool clipToGrid(const GridRay& r, const Eigen::Vector3i& dims, double& t0, double& t1) {
  for (int a = 0; a < 3; ++a) {
    const double ta = (0.0 - r.o[a]) * r.inv[a], tb = (double(dims[a]) - r.o[a]) * r.inv[a];
    t0 = std::max(t0, std::min(ta, tb));
    t1 = std::min(t1, std::max(ta, tb));
  }
  return t0 < t1;
}
inline bool clipToGrid(const double o[3], const double d[3], const Eigen::Vector3i& dims, double& t0, double& t1) {
  return clipToGrid(GridRay(o, d), dims, t0, t1);
}

/// One axis of the walk: where the ray leaves the current slab, the step in
/// t between slabs, the index step and how many slabs are left in the grid.
struct AxisWalk {
  double t_max, t_delta;
  std::int64_t step;
  int left;
};

inline AxisWalk startAxis(const GridRay& r, int a, int c, std::int64_t stride, int dim) {
  if (r.d[a] > 0.0) return {(c + 1 - r.o[a]) * r.inv[a], r.inv[a], stride, dim - 1 - c};
  if (r.d[a] < 0.0) return {(c - r.o[a]) * r.inv[a], -r.inv[a], -stride, c};
  return {std::numeric_limits<double>::infinity(), 0.0, 0, 0};
}

/// 3-D DDA (Amanatides & Woo 1987) over the voxels of the ray from t0 (a
/// parameter inside the grid, from clipToGrid) until the ray leaves the grid
/// or `visit(index, t_leave)` returns false; t_leave is where the ray leaves
/// that voxel. Integer stepping with a per-axis count of voxels left, so the
/// walk never indexes outside the grid whatever the rounding. Where the ray
/// crosses an edge or a corner exactly (ties within 1e-9 of a voxel), all tied
/// axes step at once: only voxels the ray passes through with positive length
/// are visited. Scalars, not arrays indexed by axis, keep the state in registers.
template <class Visit>
inline void walkGrid(const GridRay& r, const Eigen::Vector3i& dims, double t0, Visit&& visit) {
  const int cx = std::clamp(floorInt(r.o[0] + t0 * r.d[0]), 0, dims[0] - 1);
  const int cy = std::clamp(floorInt(r.o[1] + t0 * r.d[1]), 0, dims[1] - 1);
  const int cz = std::clamp(floorInt(r.o[2] + t0 * r.d[2]), 0, dims[2] - 1);
  const std::int64_t sy = dims[0], sz = std::int64_t(dims[0]) * dims[1];
  AxisWalk x = startAxis(r, 0, cx, 1, dims[0]), y = startAxis(r, 1, cy, sy, dims[1]),
           z = startAxis(r, 2, cz, sz, dims[2]);
  // A NaN (non-finite input) would make every comparison false and the walk
  // endless; t_max is otherwise >= 0 or +inf, so the sum is NaN only then.
  if (std::isnan(x.t_max + y.t_max + z.t_max)) return;
  std::int64_t index = cx + cy * sy + cz * sz;
  const double tie = 1e-9 * std::min({std::abs(r.inv[0]), std::abs(r.inv[1]), std::abs(r.inv[2])});
  for (;;) {
    const double t_leave = std::min(x.t_max, std::min(y.t_max, z.t_max));
    if (!visit(index, t_leave)) return;
    const double limit = t_leave + tie;
    if (x.t_max <= limit) {
      if (x.left-- == 0) return;
      index += x.step, x.t_max += x.t_delta;
    }
    if (y.t_max <= limit) {
      if (y.left-- == 0) return;
      index += y.step, y.t_max += y.t_delta;
    }
    if (z.t_max <= limit) {
      if (z.left-- == 0) return;
      index += z.step, z.t_max += z.t_delta;
    }
  }
}

}  // namespace dda

}  // namespace aom::planning
