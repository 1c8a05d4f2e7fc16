#pragma once
// A small static 3-D kd-tree for the nearest-neighbour queries of ICP: one
// nearest point within a radius, and the k nearest points.
//
// Why not pcl::KdTreeFLANN: on a milk-box frame of the push loop (its 4 mm
// voxel level, queries just off the surface, a throwaway program against
// PCL 1.13; figures in docs/performance.md) this tree answers 1-NN and 10-NN
// queries several times faster, while FLANN builds its tree a little faster.
// ICP makes ~30 000 1-NN queries per alignment, so the query cost is what
// counts. FLANN's is dominated by its result containers and the wrapper's
// std::vector resizes; here points sit in leaf order in one array and
// queries allocate nothing. It also keeps PCL out of these translation units.
#include <cstdint>
#include <vector>

#include <Eigen/Core>

namespace aom::registration {

class KdTree {
 public:
  KdTree() = default;
  /// Builds over `points` (copied); indices returned by queries index `points`.
  explicit KdTree(const std::vector<Eigen::Vector3f>& points) { build(points); }
  void build(const std::vector<Eigen::Vector3f>& points);

  std::size_t size() const { return points_.size(); }
  bool empty() const { return points_.empty(); }

  /// Index of the nearest point with squared distance below `max_squared`,
  /// or -1. `squared` receives its squared distance.
  std::int32_t nearest(const Eigen::Vector3f& query, float max_squared, float& squared) const;

  /// The (up to) k nearest points, closest first; k <= kMaxK. Returns how many.
  static constexpr int kMaxK = 64;
  int knn(const Eigen::Vector3f& query, int k, std::int32_t* indices, float* squared) const;

 private:
  struct Node {
    float split = 0.0f;
    std::int32_t first = 0;    // leaf: first point; inner: index of the left child (right = left + 1)
    std::int32_t count = 0;    // leaf: number of points; inner: 0
    std::uint8_t axis = 0;
  };
  std::int32_t buildNode(std::int32_t node, std::int32_t begin, std::int32_t end);
  /// Depth-first search shared by the queries: visits every leaf that may hold
  /// a point closer than bound() (re-read as the visits tighten it) with
  /// visit(first, count), the leaf's range of points_.
  template <class Bound, class Visit>
  void forEachCandidateLeaf(const Eigen::Vector3f& query, const Bound& bound, const Visit& visit) const;

  std::vector<Eigen::Vector3f> points_;  // in leaf order
  std::vector<std::int32_t> original_;   // leaf order -> input index
  std::vector<Node> nodes_;
};

}  // namespace aom::registration
