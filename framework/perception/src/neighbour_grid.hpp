#pragma once
// Exact k-nearest-neighbour distances over a uniform grid of cells, for the
// statistical outlier removal of a fused model. The model's points are voxel
// centroids on its surfaces, so a few cells around a point hold its
// neighbours, faster than PCL's KdTreeFLANN for these queries, with the same
// points kept (aom-bench-model, statistical outlier removal).
#include <cstddef>
#include <cstdint>
#include <vector>

#include <Eigen/Core>

namespace aom::perception {

class NeighbourGrid {
 public:
  /// Cells of edge `cell` (> 0) over the points' bounding box; the edge is
  /// doubled until the grid has at most 2^24 cells.
  NeighbourGrid(const std::vector<Eigen::Vector3f>& points, float cell);

  /// A cell edge for `count`-neighbour queries on a cloud sampled over
  /// surfaces: the 5 x 5 x 5 cells around a point then usually hold them.
  static float cellFor(const std::vector<Eigen::Vector3f>& points, std::size_t count);

  /// The `count` smallest squared distances from `query` to the points (a
  /// point at the query itself counts, with 0), ascending. Each is computed
  /// as FLANN's L2 computes it, ((dx dx + dy dy) + dz dz) in float, so sums
  /// over them equal PCL's bit for bit. Fewer when the cloud has fewer points.
  /// `scratch` is the caller's, so that threads can share one grid.
  void nearestSquared(const Eigen::Vector3f& query, std::size_t count, std::vector<float>& out,
                      std::vector<float>& scratch) const;

  /// Points within `radius` of `query` (squared distance <= radius^2, a point
  /// at the query itself included).
  std::size_t countWithin(const Eigen::Vector3f& query, float radius) const;

  /// Calls visit(index into the constructor's points, squared distance) for
  /// every point within `radius` of `query`, in the grid's fixed order.
  template <class Visit>
  void forEachWithin(const Eigen::Vector3f& query, float radius, Visit&& visit) const {
    const Eigen::Vector3i lo = cellOf(query - Eigen::Vector3f::Constant(radius));
    const Eigen::Vector3i hi = cellOf(query + Eigen::Vector3f::Constant(radius));
    const float squared = radius * radius;
    for (int z = lo.z(); z <= hi.z(); ++z)
      for (int y = lo.y(); y <= hi.y(); ++y)
        for (std::uint32_t k = start_[indexOf(lo.x(), y, z)]; k < start_[indexOf(hi.x(), y, z) + 1]; ++k) {
          const Eigen::Vector3f d = sorted_[k] - query;
          const float d2 = d.squaredNorm();
          if (d2 <= squared) visit(order_[k], d2);
        }
  }

 private:
  Eigen::Vector3i cellOf(const Eigen::Vector3f& p) const;
  std::size_t indexOf(int x, int y, int z) const {
    return (std::size_t(z) * std::size_t(dims_.y()) + std::size_t(y)) * std::size_t(dims_.x()) + std::size_t(x);
  }

  float cell_ = 0.0f;
  Eigen::Vector3f origin_ = Eigen::Vector3f::Zero();
  Eigen::Vector3i dims_ = Eigen::Vector3i::Ones();
  std::vector<std::uint32_t> start_;   ///< cell c's points are sorted_[start_[c], start_[c + 1])
  std::vector<Eigen::Vector3f> sorted_;  ///< the points, cell by cell
  std::vector<std::uint32_t> order_;     ///< sorted_[k] is the constructor's points[order_[k]]
};

}  // namespace aom::perception
