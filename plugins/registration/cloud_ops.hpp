#pragma once
// Cloud preparation shared by the registration plugins: dropping invalid
// points, voxel downsampling, a fixed point budget, normals and intensity
// gradients. Std + Eigen only: PCL stays in pcl_adapters.cpp.
#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include <aom/types.hpp>

#include "kdtree.hpp"

namespace aom::registration {

/// A working copy of a cloud. Every point remembers the index of the input
/// point it stands for (`origin`), so that correspondences can be reported
/// against the caller's clouds after filtering and downsampling.
struct WorkCloud {
  std::vector<Eigen::Vector3f> xyz;
  std::vector<Eigen::Vector3f> normals;  ///< unit, or zero where none could be estimated; may be empty
  std::vector<Eigen::Vector3f> color;    ///< RGB in [0, 1]; empty when the input has no colours
  std::vector<std::int32_t> origin;      ///< index into the input cloud

  std::size_t size() const { return xyz.size(); }
  bool empty() const { return xyz.empty(); }
  bool hasNormals() const { return !normals.empty(); }
  bool hasColor() const { return !color.empty(); }
  float intensity(std::size_t i) const { return (color[i].x() + color[i].y() + color[i].z()) / 3.0f; }
};

/// The input's finite points. Input normals are kept only when every kept
/// point has a finite, non-zero one; otherwise they are dropped (and estimated
/// later), since a half-valid normal channel would silently disable matches.
WorkCloud sanitize(const PointCloud& cloud);

/// Hash map from voxel coordinates to a voxel's slot (open addressing).
class VoxelMap {
 public:
  /// Empties the map, sized for about `expected` voxels (it grows as needed).
  void reset(std::size_t expected);
  /// The slot of `key`, or `next_slot` if the key is new (then inserted).
  std::int32_t findOrInsert(std::uint64_t key, std::int32_t next_slot);
  /// The slot of `key`, or -1.
  std::int32_t find(std::uint64_t key) const;

 private:
  void grow();
  std::vector<std::uint64_t> keys_;
  std::vector<std::int32_t> slots_;
  std::size_t size_ = 0;
  int shift_ = 60;
  std::size_t mask_ = 15;
};

/// One voxel level of a cloud: one point per occupied voxel of edge `voxel`
/// (the mean position and colour of the points inside, and their
/// sign-aligned, renormalised normal if the input had normals; the origin is
/// the input point nearest the mean), plus each voxel's scatter matrix about
/// its mean. Normals then come from PCA over a voxel's 3 x 3 x 3
/// neighbourhood with no nearest-neighbour search: 27 hash look-ups instead
/// of a 10-NN query: on the 4 mm level of a milk-box frame faster than 10-NN
/// PCA with the own kd-tree and than pcl::NormalEstimation (k = 10, its
/// kd-tree included). Voxels appear in the order
/// their first point appears, so everything is deterministic.
class VoxelLevel {
 public:
  VoxelLevel() = default;
  /// `voxel` must be > 0.
  VoxelLevel(const WorkCloud& cloud, float voxel) { assign(cloud, voxel); }
  /// A coarser level built from a finer one: scatter matrices add exactly.
  VoxelLevel(const VoxelLevel& finer, float voxel) { assign(finer, voxel); }
  /// Rebuild in place, reusing this level's memory. Fresh arrays of a 7 k
  /// voxel level are mapped and unmapped by malloc on every call; the page
  /// faults cost a 4 mm level of a 20 k-point frame several times its own
  /// work, so the ICP plugin keeps its levels between calls.
  void assign(const WorkCloud& cloud, float voxel);
  void assign(const VoxelLevel& finer, float voxel);

  const WorkCloud& points() const { return points_; }
  std::size_t size() const { return points_.size(); }
  float voxel() const { return voxel_; }
  /// Unit normal of voxel i (the input's, averaged, when it had normals;
  /// else PCA of the neighbourhood, computed on first use), or zero where
  /// the neighbourhood holds no plane (fewer than 3 points, or collinear).
  const Eigen::Vector3f& normal(std::size_t i) const;
  /// The occupied voxels of the 3 x 3 x 3 block around voxel i (i included):
  /// `count` of them from the returned pointer. Found on first use and kept,
  /// since ICP asks for the same voxels in every iteration. The pointer is
  /// valid until the next call.
  const std::int32_t* neighbours(std::size_t i, int& count) const;

 private:
  struct Element;
  /// `element(e)` gives the e-th of `count` inputs (a point or a finer voxel).
  template <class ElementAt>
  void build(std::size_t count, const ElementAt& element, float voxel, bool colors, bool normals);
  Eigen::Vector3f pcaNormal(std::size_t i) const;

  float voxel_ = 0.0f;
  WorkCloud points_;
  std::vector<Eigen::Matrix<std::int32_t, 3, 1>> cell_;  // integer voxel coordinates
  std::vector<std::int32_t> count_;                      // input points per voxel
  std::vector<Eigen::Matrix<float, 6, 1>> scatter_;      // xx xy xz yy yz zz about the mean
  VoxelMap map_;
  mutable std::vector<Eigen::Vector3f> normals_;
  mutable std::vector<std::uint8_t> known_;
  mutable std::vector<std::int32_t> adjacency_start_;  // into adjacency_, -1 until asked for
  mutable std::vector<std::int32_t> adjacency_;        // per asked voxel: count, then the voxels
};

/// The points of VoxelLevel(cloud, voxel); `voxel` <= 0 returns the cloud unchanged.
WorkCloud voxelDownsample(const WorkCloud& cloud, float voxel);

/// At most `budget` points, evenly spread over the cloud's order (every
/// n/budget-th point). `budget` == 0 keeps all.
WorkCloud subsample(const WorkCloud& cloud, std::size_t budget);

/// PCA normals over the k nearest neighbours (the smallest eigenvector of
/// their covariance), as pcl::NormalEstimation does, using `tree` built over
/// `cloud.xyz`. Points with fewer than 3 neighbours get a zero normal.
void estimateNormals(WorkCloud& cloud, const KdTree& tree, int k);

/// Normal of one point from its neighbours (zero when undefined).
Eigen::Vector3f normalAt(const WorkCloud& cloud, const KdTree& tree, std::size_t index, int k);

/// Per point, the gradient of intensity on its tangent plane (Park, Zhou &
/// Koltun 2017, eq. 10): least squares over the k nearest neighbours
/// projected onto the plane, constrained orthogonal to the normal. Needs
/// normals and colours.
std::vector<Eigen::Vector3f> intensityGradients(const WorkCloud& cloud, const KdTree& tree, int k);

/// Mean of the points (zero for an empty cloud).
Eigen::Vector3d centroid(const WorkCloud& cloud);

}  // namespace aom::registration
