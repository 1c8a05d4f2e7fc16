#pragma once
// Descriptor matching with Lowe's ratio test and an optional mutual check.
#include <cstdint>
#include <vector>

#include <opencv2/core.hpp>

namespace aom::opencv_features {

struct MatchingOptions {
  /// Keep a match when best distance < ratio x second-best distance.
  double ratio = 0.75;
  /// Keep only matches that are also the best match in the other direction.
  bool cross_check = false;
  /// FLANN leaves visited per query (float descriptors only).
  int flann_checks = 64;
  /// Seeds FLANN's randomised kd-trees so that matching is reproducible.
  std::uint64_t seed = 0;
};

/// Matches from `query` rows to `train` rows. Float (CV_32F) descriptors go
/// through FLANN kd-trees, binary (CV_8U) ones through brute-force Hamming.
/// DMatch::queryIdx indexes `query`, trainIdx `train`; sorted by queryIdx.
std::vector<cv::DMatch> matchDescriptors(const cv::Mat& query, const cv::Mat& train, const MatchingOptions& options);

}  // namespace aom::opencv_features
