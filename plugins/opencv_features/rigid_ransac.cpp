#include "rigid_ransac.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <random>

#include <Eigen/Geometry>

namespace aom::opencv_features {

namespace {

// Refits converge in two or three rounds; the bound only guards against a
// consensus that oscillates between two sets.
constexpr int kMaxRefits = 10;

bool isInlier(const Pose3& T, const PointPair& pair, double threshold_squared) {
  return (T * pair.current - pair.previous).squaredNorm() < threshold_squared;
}

std::size_t countInliers(const Pose3& T, const std::vector<PointPair>& pairs, double threshold) {
  const double t2 = threshold * threshold;
  return std::size_t(std::count_if(pairs.begin(), pairs.end(), [&](const PointPair& p) { return isInlier(T, p, t2); }));
}

std::vector<int> inliersOf(const Pose3& T, const std::vector<PointPair>& pairs, double threshold) {
  const double t2 = threshold * threshold;
  std::vector<int> inliers;
  for (std::size_t i = 0; i < pairs.size(); ++i)
    if (isInlier(T, pairs[i], t2)) inliers.push_back(int(i));
  return inliers;
}

/// A sample is worth fitting only when its points span a real triangle
/// (collinear points leave the rotation about their line free) and both
/// frames agree on its side lengths: a rigid motion keeps distances, so a
/// disagreement reveals an outlier before any fit.
bool plausibleSample(const std::vector<PointPair>& pairs, const std::array<int, 3>& s, double threshold) {
  double longest = 0.0;
  for (int i = 0; i < 3; ++i) {
    const PointPair& a = pairs[std::size_t(s[i])];
    const PointPair& b = pairs[std::size_t(s[(i + 1) % 3])];
    const double side_current = (a.current - b.current).norm();
    if (std::abs((a.previous - b.previous).norm() - side_current) > 2.0 * threshold) return false;
    longest = std::max(longest, side_current);
  }
  const Eigen::Vector3d& c0 = pairs[std::size_t(s[0])].current;
  const double twice_area = (pairs[std::size_t(s[1])].current - c0).cross(pairs[std::size_t(s[2])].current - c0).norm();
  // twice_area / longest is the triangle's smallest height.
  return longest > 0.0 && twice_area / longest >= threshold;
}

std::array<int, 3> drawSample(std::mt19937_64& rng, int n) {
  std::uniform_int_distribution<int> pick(0, n - 1);
  std::array<int, 3> s{pick(rng), 0, 0};
  do s[1] = pick(rng); while (s[1] == s[0]);
  do s[2] = pick(rng); while (s[2] == s[0] || s[2] == s[1]);
  return s;
}

}  // namespace

Pose3 fitRigid(const std::vector<PointPair>& pairs, const std::vector<int>& indices) {
  Eigen::Matrix3Xd current(3, Eigen::Index(indices.size()));
  Eigen::Matrix3Xd previous(3, Eigen::Index(indices.size()));
  for (std::size_t i = 0; i < indices.size(); ++i) {
    current.col(Eigen::Index(i)) = pairs[std::size_t(indices[i])].current;
    previous.col(Eigen::Index(i)) = pairs[std::size_t(indices[i])].previous;
  }
  Pose3 T = Pose3::Identity();
  T.matrix() = Eigen::umeyama(current, previous, false);
  return T;
}

RigidFit ransacRigid(const std::vector<PointPair>& pairs, const RansacOptions& options) {
  const int n = int(pairs.size());
  if (n < 3) return {};
  std::mt19937_64 rng(options.seed);
  Pose3 best = Pose3::Identity();
  std::size_t best_support = 0;
  for (int iteration = 0; iteration < options.iterations; ++iteration) {
    const std::array<int, 3> sample = drawSample(rng, n);
    if (!plausibleSample(pairs, sample, options.inlier_threshold)) continue;
    const Pose3 candidate = fitRigid(pairs, {sample.begin(), sample.end()});
    const std::size_t support = countInliers(candidate, pairs, options.inlier_threshold);
    if (support > best_support) best = candidate, best_support = support;
  }
  if (best_support < 3) return {};

  // Final least-squares fit on the whole consensus, repeated until the
  // consensus of the refit is the set it was fitted to (two or three rounds):
  // then every reported inlier lies within the threshold of the reported pose.
  RigidFit fit{best, inliersOf(best, pairs, options.inlier_threshold)};
  for (int round = 0; round < kMaxRefits; ++round) {
    const Pose3 refit = fitRigid(pairs, fit.inliers);
    std::vector<int> support = inliersOf(refit, pairs, options.inlier_threshold);
    if (support.size() < 3) break;  // the refit lost its support: keep the last consistent fit
    const bool converged = support == fit.inliers;
    fit = {refit, std::move(support)};
    if (converged) break;
  }
  return fit;
}

}  // namespace aom::opencv_features
