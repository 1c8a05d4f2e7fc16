#include "feature_cache.hpp"

#include <cstring>

namespace aom::opencv_features {

namespace {

bool sameMask(const cv::Mat& a, const cv::Mat& b) {
  // Both come from usableObjectMask: continuous, 8-bit, one channel.
  return a.size() == b.size() && a.type() == b.type() && std::memcmp(a.data, b.data, a.total() * a.elemSize()) == 0;
}

}  // namespace

const FrameFeatures* FeatureCache::find(const std::vector<std::uint8_t>& rgb, const cv::Mat& usable_mask) const {
  for (const Entry& entry : entries_)
    if (entry.rgb == rgb && sameMask(entry.usable_mask, usable_mask)) return &entry.features;
  return nullptr;
}

void FeatureCache::store(const std::vector<std::uint8_t>& rgb, const cv::Mat& usable_mask,
                         const FrameFeatures& features) {
  if (capacity_ == 0) return;
  entries_.push_front({rgb, usable_mask.clone(), {features.keypoints, features.descriptors.clone()}});
  while (entries_.size() > capacity_) entries_.pop_back();
}

}  // namespace aom::opencv_features
