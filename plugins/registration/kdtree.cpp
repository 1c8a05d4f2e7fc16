#include "kdtree.hpp"

#include <algorithm>
#include <limits>
#include <numeric>

namespace aom::registration {
namespace {

// 8 points per leaf: for 1-NN queries on the 4 mm milk-box level 4 is slower
// (a deeper descent) and 16 no faster.
constexpr std::int32_t kLeafSize = 8;
constexpr int kStackSize = 64;  // deeper than any tree of < 2^60 points

}  // namespace

void KdTree::build(const std::vector<Eigen::Vector3f>& points) {
  points_ = points;
  original_.resize(points.size());
  std::iota(original_.begin(), original_.end(), 0);
  nodes_.clear();
  if (points.empty()) return;
  nodes_.reserve(2 * (points.size() / kLeafSize + 1));
  nodes_.emplace_back();
  buildNode(0, 0, std::int32_t(points.size()));
  std::vector<Eigen::Vector3f> ordered(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) ordered[i] = points[std::size_t(original_[i])];
  points_.swap(ordered);
}

std::int32_t KdTree::buildNode(std::int32_t node, std::int32_t begin, std::int32_t end) {
  if (end - begin <= kLeafSize) {
    nodes_[std::size_t(node)].first = begin;
    nodes_[std::size_t(node)].count = end - begin;
    return node;
  }
  Eigen::Vector3f lo = points_[std::size_t(original_[std::size_t(begin)])], hi = lo;
  for (std::int32_t i = begin + 1; i < end; ++i) {
    lo = lo.cwiseMin(points_[std::size_t(original_[std::size_t(i)])]);
    hi = hi.cwiseMax(points_[std::size_t(original_[std::size_t(i)])]);
  }
  Eigen::Index axis = 0;
  (hi - lo).maxCoeff(&axis);
  const std::int32_t mid = begin + (end - begin) / 2;
  std::nth_element(original_.begin() + begin, original_.begin() + mid, original_.begin() + end,
                   [&](std::int32_t a, std::int32_t b) {
                     return points_[std::size_t(a)][axis] < points_[std::size_t(b)][axis];
                   });
  const std::int32_t left = std::int32_t(nodes_.size());
  nodes_.emplace_back();
  nodes_.emplace_back();
  Node& self = nodes_[std::size_t(node)];
  self.axis = std::uint8_t(axis);
  self.split = points_[std::size_t(original_[std::size_t(mid)])][axis];
  self.first = left;
  self.count = 0;
  buildNode(left, begin, mid);
  buildNode(left + 1, mid, end);
  return node;
}

template <class Bound, class Visit>
void KdTree::forEachCandidateLeaf(const Eigen::Vector3f& query, const Bound& bound, const Visit& visit) const {
  struct Pending {
    std::int32_t node;
    float bound;
  } stack[kStackSize];
  int top = 0;
  stack[top++] = {0, 0.0f};
  while (top > 0) {
    const Pending item = stack[--top];
    if (item.bound >= bound()) continue;
    std::int32_t index = item.node;
    // Descend to the leaf on the query's side, remembering the far children.
    while (nodes_[std::size_t(index)].count == 0) {
      const Node& node = nodes_[std::size_t(index)];
      const float diff = query[node.axis] - node.split;
      const std::int32_t near = diff < 0.0f ? node.first : node.first + 1;
      const float far_bound = diff * diff;
      if (far_bound < bound() && top < kStackSize)
        stack[top++] = {near == node.first ? node.first + 1 : node.first, far_bound};
      index = near;
    }
    visit(nodes_[std::size_t(index)].first, nodes_[std::size_t(index)].count);
  }
}

std::int32_t KdTree::nearest(const Eigen::Vector3f& query, float max_squared, float& squared) const {
  squared = max_squared;
  std::int32_t best = -1;
  if (nodes_.empty()) return best;
  forEachCandidateLeaf(query, [&] { return squared; }, [&](std::int32_t first, std::int32_t count) {
    for (std::int32_t i = first; i < first + count; ++i) {
      const float d = (points_[std::size_t(i)] - query).squaredNorm();
      if (d < squared) {
        squared = d;
        best = i;
      }
    }
  });
  return best < 0 ? -1 : original_[std::size_t(best)];
}

int KdTree::knn(const Eigen::Vector3f& query, int k, std::int32_t* indices, float* squared) const {
  k = std::min(k, kMaxK);
  if (nodes_.empty() || k <= 0) return 0;
  int found = 0;
  float worst = std::numeric_limits<float>::infinity();
  forEachCandidateLeaf(query, [&] { return worst; }, [&](std::int32_t first, std::int32_t count) {
    for (std::int32_t i = first; i < first + count; ++i) {
      const float d = (points_[std::size_t(i)] - query).squaredNorm();
      if (found == k && d >= worst) continue;
      // Insertion into the sorted list of the best k so far.
      int slot = found < k ? found++ : k - 1;
      while (slot > 0 && squared[slot - 1] > d) {
        squared[slot] = squared[slot - 1];
        indices[slot] = indices[slot - 1];
        --slot;
      }
      squared[slot] = d;
      indices[slot] = i;
      if (found == k) worst = squared[k - 1];
    }
  });
  for (int i = 0; i < found; ++i) indices[i] = original_[std::size_t(indices[i])];
  return found;
}

}  // namespace aom::registration
