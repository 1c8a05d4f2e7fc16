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
  /// ray crosses inside it.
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
  /// Ocplane voxels count as occluded here (they are occluded space that
  /// borders empty space, e.g. the unseen bottom layer).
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
/// normal disables it.
ViewHits castViews(const VoxelMap& map, const std::vector<VirtualView>& views,
                   const Eigen::Vector4d& clip_plane_G = Eigen::Vector4d::Zero());

namespace detail {

/// Slab test (Kay & Kajiya): the parameter range [t0, t1] of o + t d (voxel
/// units of G) inside the grid box [0, dims], intersected with [t0, t1] as
/// given. False when the ray misses the box or the range is empty.
inline bool clipToGrid(const double o[3], const double d[3], const Eigen::Vector3i& dims,
                       double& t0, double& t1) {
  for (int a = 0; a < 3; ++a) {
    if (d[a] == 0.0) {
      if (o[a] < 0.0 || o[a] >= dims[a]) return false;
      continue;
    }
    const double inv = 1.0 / d[a];
    double ta = (0.0 - o[a]) * inv, tb = (double(dims[a]) - o[a]) * inv;
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
  }
  return t0 < t1;
}

/// 3-D DDA (Amanatides & Woo 1987) over the voxels of o + t d from t0 (a
/// parameter inside the grid, from clipToGrid) until the ray leaves the grid
/// or `visit(index, t_leave)` returns false; t_leave is where the ray leaves
/// that voxel. Integer stepping with a per-axis count of voxels left, so the
/// walk never indexes outside the grid whatever the rounding. Where the ray
/// crosses an edge or a corner exactly (ties within 1e-9 of a voxel), all tied
/// axes step at once: only voxels the ray passes through with positive length
/// are visited.
template <class Visit>
inline void walkGrid(const double o[3], const double d[3], const Eigen::Vector3i& dims, double t0,
                     Visit&& visit) {
  const std::int64_t stride[3] = {1, dims[0], std::int64_t(dims[0]) * dims[1]};
  const double inf = std::numeric_limits<double>::infinity();
  std::int64_t index = 0, step[3];
  double t_max[3], t_delta[3];
  int left[3];
  double max_abs = 0.0;
  for (int a = 0; a < 3; ++a) {
    const int c = std::clamp(int(std::floor(o[a] + t0 * d[a])), 0, dims[a] - 1);
    index += c * stride[a];
    max_abs = std::max(max_abs, std::abs(d[a]));
    if (d[a] > 0.0) {
      step[a] = stride[a], t_max[a] = (c + 1 - o[a]) / d[a], t_delta[a] = 1.0 / d[a];
      left[a] = dims[a] - 1 - c;
    } else if (d[a] < 0.0) {
      step[a] = -stride[a], t_max[a] = (c - o[a]) / d[a], t_delta[a] = -1.0 / d[a];
      left[a] = c;
    } else {
      step[a] = 0, t_max[a] = inf, t_delta[a] = inf, left[a] = 0;
    }
  }
  const double tie = 1e-9 / max_abs;
  for (;;) {
    const int a = t_max[0] < t_max[1] ? (t_max[0] < t_max[2] ? 0 : 2) : (t_max[1] < t_max[2] ? 1 : 2);
    const double t_leave = t_max[a];
    if (!visit(index, t_leave)) return;
    const double limit = t_leave + tie;
    for (int b = 0; b < 3; ++b) {
      if (t_max[b] > limit) continue;
      if (left[b] == 0) return;
      --left[b];
      index += step[b];
      t_max[b] += t_delta[b];
    }
  }
}

}  // namespace detail

}  // namespace aom::planning
