#pragma once
// The features of the last few frames described, kept with the inputs they
// came from. The pipeline matches frame k-1 to k and then k to k+1, so without
// this every frame would be described twice (ASIFT's description is costly).
#include <cstdint>
#include <deque>
#include <vector>

#include "keypoint_detection.hpp"

namespace aom::opencv_features {

class FeatureCache {
 public:
  explicit FeatureCache(std::size_t capacity) : capacity_(capacity) {}

  /// Features of exactly this image and usable mask from detector `stage`
  /// (see OpenCvMatcher), or nullptr. Inputs are compared byte for byte: no
  /// hash, so no collision can return wrong features.
  const FrameFeatures* find(const std::vector<std::uint8_t>& rgb, const cv::Mat& usable_mask, int stage) const;
  /// Remembers `features`, forgetting the oldest entry of the stage beyond the capacity.
  void store(const std::vector<std::uint8_t>& rgb, const cv::Mat& usable_mask, int stage, const FrameFeatures& features);

 private:
  struct Entry {
    int stage = 0;
    std::vector<std::uint8_t> rgb;
    cv::Mat usable_mask;
    FrameFeatures features;
  };
  std::size_t capacity_;  // per stage
  std::deque<Entry> entries_;  // newest first
};

}  // namespace aom::opencv_features
