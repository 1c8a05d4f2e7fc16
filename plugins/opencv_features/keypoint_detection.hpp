#pragma once
// Keypoints and descriptors of one RGB-D frame, restricted to the object.
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/features2d.hpp>

#include <aom/types.hpp>

namespace aom::opencv_features {

/// Keypoints in full-image pixel coordinates and one descriptor row each, in a
/// canonical order (see detectFeatures).
struct FrameFeatures {
  std::vector<cv::KeyPoint> keypoints;
  cv::Mat descriptors;
};

/// The object pixels that can give a 3-D point: set in `mask` and with finite,
/// positive depth. 8-bit, 255 = usable, the frame's size. A mask whose size
/// differs from the frame's is refused (InvalidInputError naming `which`); an
/// empty mask (no data) gives an all-zero result.
cv::Mat usableObjectMask(const RgbdFrame& frame, const ImageMask& mask, const char* which);

/// The frame as an 8-bit grey image (a view is not possible: RGB to grey converts).
cv::Mat greyImage(const RgbdFrame& frame);

/// Detects and describes keypoints inside `mask` (non-zero pixels). With
/// `crop_margin` >= 0 only the mask's bounding box grown by that many pixels
/// (and to at least 64 px a side) is processed; keypoints are shifted back to
/// full-image coordinates. With `image_scale` below 1 the crop is shrunk by
/// that factor (area averaging) before detection and keypoint positions and
/// sizes are mapped back to full-image pixels.
/// Keypoints are sorted into a canonical order so that results do not depend
/// on the order OpenCV's worker threads deliver them.
FrameFeatures detectFeatures(cv::Feature2D& detector, const cv::Mat& grey, const cv::Mat& mask, int crop_margin,
                             double image_scale = 1.0);

/// The keypoints of both, in the canonical order: what one detector whose
/// views are those of `a`'s and `b`'s detectors together would have found.
FrameFeatures combined(const FrameFeatures& a, const FrameFeatures& b);

}  // namespace aom::opencv_features
