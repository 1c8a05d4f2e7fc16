#include "feature_cache.hpp"

#include <cstring>
#include <iterator>

namespace aom::opencv_features {

namespace {

bool sameMask(const cv::Mat& a, const cv::Mat& b) {
  // Both come from usableObjectMask: continuous, 8-bit, one channel.
  return a.size() == b.size() && a.type() == b.type() && std::memcmp(a.data, b.data, a.total() * a.elemSize()) == 0;
}

}  // namespace

const FrameFeatures* FeatureCache::find(const std::vector<std::uint8_t>& rgb, const cv::Mat& usable_mask,
                                        int stage) const {
  for (const Entry& entry : entries_)
    if (entry.stage == stage && entry.rgb == rgb && sameMask(entry.usable_mask, usable_mask)) return &entry.features;
  return nullptr;
}

void FeatureCache::store(const std::vector<std::uint8_t>& rgb, const cv::Mat& usable_mask, int stage,
                         const FrameFeatures& features) {
  if (capacity_ == 0) return;
  entries_.push_front({stage, rgb, usable_mask.clone(), {features.keypoints, features.descriptors.clone()}});
  std::size_t of_stage = 0;
  for (auto entry = entries_.begin(); entry != entries_.end();)
    entry = entry->stage == stage && ++of_stage > capacity_ ? entries_.erase(entry) : std::next(entry);
}

}  // namespace aom::opencv_features
