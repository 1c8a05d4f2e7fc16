#pragma once
// Robust rigid fit between matched 3-D points: RANSAC over 3-point samples
// with the closed-form least-squares fit (Umeyama, no scaling).
#include <cstdint>
#include <vector>

#include <aom/types.hpp>

namespace aom::opencv_features {

/// One match lifted to 3-D: the same object point seen in two frames (table frame).
struct PointPair {
  Eigen::Vector3d previous;
  Eigen::Vector3d current;
};

struct RansacOptions {
  double inlier_threshold = 0.01;  ///< metres, |T * current - previous|
  int iterations = 1000;
  std::uint64_t seed = 0;
};

struct RigidFit {
  Pose3 T_previous_current = Pose3::Identity();  ///< previous ≈ T * current
  std::vector<int> inliers;                      ///< indices into the pairs
};

/// Least-squares rigid transform mapping the `current` points of `pairs[indices]`
/// onto their `previous` points (at least 3 pairs, not collinear).
Pose3 fitRigid(const std::vector<PointPair>& pairs, const std::vector<int>& indices);

/// The transform with the most pairs within the threshold, refitted on all of
/// them. Fewer than 3 pairs, or no usable sample: identity without inliers.
/// Deterministic for a given seed.
RigidFit ransacRigid(const std::vector<PointPair>& pairs, const RansacOptions& options);

}  // namespace aom::opencv_features
