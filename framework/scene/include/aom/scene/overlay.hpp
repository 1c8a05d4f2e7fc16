#pragma once
// The segmentation drawn over the colour frame (PNG): the table's inliers,
// the chosen object's mask and outline, the other objects outlined, and a
// caption that says which was chosen and why.
#include <cstdint>
#include <string>
#include <vector>

#include <aom/types.hpp>

namespace aom::scene {

struct OutlinedObject {
  std::vector<std::int32_t> pixels;
  std::string label;  ///< drawn beside it ("0.21 m")
};

struct OverlayContent {
  std::vector<std::int32_t> table_pixels;
  std::vector<std::int32_t> chosen_pixels;  ///< empty: nothing was segmented
  std::string chosen_label;
  std::vector<OutlinedObject> others;
  std::vector<std::string> caption;  ///< lines on a dark band above the image
};

/// The mask as an 8-bit PNG, 255 = object (for tools and tests).
void writeMaskPng(const std::string& path, const ImageMask& mask);

/// Caption lines are wrapped to the image's width. Deterministic: the same frame and content give the same bytes.
void writeOverlayPng(const std::string& path, const RgbdFrame& frame, const OverlayContent& content);

}  // namespace aom::scene
