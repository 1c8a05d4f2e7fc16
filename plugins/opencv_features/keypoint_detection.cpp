#include "keypoint_detection.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <numeric>
#include <string>
#include <tuple>
#include <utility>

#include <opencv2/imgproc.hpp>

#include <aom/errors.hpp>

namespace aom::opencv_features {

namespace {

/// Strict weak order on (keypoint, descriptor row): position first, then the
/// other keypoint fields, then the descriptor bytes, so that even keypoints
/// that differ only in their descriptor get one order.
class CanonicalOrder {
 public:
  CanonicalOrder(const std::vector<cv::KeyPoint>& keypoints, const cv::Mat& descriptors)
      : keypoints_(keypoints), descriptors_(descriptors) {}

  bool operator()(int a, int b) const {
    const cv::KeyPoint& p = keypoints_[std::size_t(a)];
    const cv::KeyPoint& q = keypoints_[std::size_t(b)];
    const auto key = [](const cv::KeyPoint& k) {
      return std::make_tuple(k.pt.y, k.pt.x, k.size, k.angle, k.response, k.octave, k.class_id);
    };
    if (key(p) != key(q)) return key(p) < key(q);
    const std::size_t row_bytes = descriptors_.cols * descriptors_.elemSize();
    return std::memcmp(descriptors_.ptr(a), descriptors_.ptr(b), row_bytes) < 0;
  }

 private:
  const std::vector<cv::KeyPoint>& keypoints_;
  const cv::Mat& descriptors_;
};

void sortCanonically(FrameFeatures& features) {
  std::vector<int> order(features.keypoints.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), CanonicalOrder(features.keypoints, features.descriptors));
  FrameFeatures sorted;
  sorted.keypoints.reserve(order.size());
  sorted.descriptors.create(features.descriptors.rows, features.descriptors.cols, features.descriptors.type());
  for (std::size_t i = 0; i < order.size(); ++i) {
    sorted.keypoints.push_back(features.keypoints[std::size_t(order[i])]);
    features.descriptors.row(order[i]).copyTo(sorted.descriptors.row(int(i)));
  }
  features = std::move(sorted);
}

// Detectors build image pyramids, and OpenCV's resize fails once a level
// would be 0 px wide (ORB, 20 levels of scale 4, did). A crop never gets
// smaller than this where the image allows; orb checks its levels against it.
constexpr int kMinCropSide = 64;

/// [start, start + length) widened to at least `minimum` about its centre, then shifted inside [0, limit).
std::pair<int, int> widen(int start, int length, int minimum, int limit) {
  const int wanted = std::min(std::max(length, minimum), limit);
  int first = start - (wanted - length) / 2;
  first = std::clamp(first, 0, limit - wanted);
  return {first, wanted};
}

/// Bounding box of the non-zero pixels of `mask`, grown by `margin` and to at least
/// `min_side` a side, inside the image.
cv::Rect grownBoundingBox(const cv::Mat& mask, int margin, int min_side) {
  const cv::Rect box = cv::boundingRect(mask);
  cv::Rect grown = cv::Rect(box.x - margin, box.y - margin, box.width + 2 * margin, box.height + 2 * margin) &
                   cv::Rect(0, 0, mask.cols, mask.rows);
  std::tie(grown.x, grown.width) = widen(grown.x, grown.width, min_side, mask.cols);
  std::tie(grown.y, grown.height) = widen(grown.y, grown.height, min_side, mask.rows);
  return grown;
}

}  // namespace

cv::Mat usableObjectMask(const RgbdFrame& frame, const ImageMask& mask, const char* which) {
  const Intrinsics& K = frame.intrinsics;
  cv::Mat usable = cv::Mat::zeros(K.height, K.width, CV_8UC1);
  if (mask.data.empty()) return usable;
  if (mask.width != K.width || mask.height != K.height || mask.data.size() != K.pixelCount())
    throw InvalidInputError(std::string(which) + " mask: " + std::to_string(mask.width) + "x" +
                            std::to_string(mask.height) + " with " + std::to_string(mask.data.size()) +
                            " values, but the frame is " + std::to_string(K.width) + "x" + std::to_string(K.height) +
                            "; a mask must have the frame's size and one value per pixel (or be empty)");
  for (int v = 0; v < K.height; ++v) {
    std::uint8_t* row = usable.ptr<std::uint8_t>(v);
    for (int u = 0; u < K.width; ++u) {
      const float depth = frame.depthAt(u, v);
      if (mask.data[std::size_t(v) * K.width + u] != 0 && std::isfinite(depth) && depth > 0.0f) row[u] = 255;
    }
  }
  return usable;
}

cv::Mat greyImage(const RgbdFrame& frame) {
  const Intrinsics& K = frame.intrinsics;
  // OpenCV only reads through this header; the const_cast does not lead to writes.
  const cv::Mat rgb(K.height, K.width, CV_8UC3, const_cast<std::uint8_t*>(frame.rgb.data()));
  cv::Mat grey;
  cv::cvtColor(rgb, grey, cv::COLOR_RGB2GRAY);
  return grey;
}

FrameFeatures detectFeatures(cv::Feature2D& detector, const cv::Mat& grey, const cv::Mat& mask, int crop_margin,
                             double image_scale) {
  FrameFeatures features;
  if (cv::countNonZero(mask) == 0) return features;
  // kMinCropSide holds for the image the detector sees, after scaling.
  const int min_side = int(std::ceil(kMinCropSide / image_scale));
  const cv::Rect roi =
      crop_margin >= 0 ? grownBoundingBox(mask, crop_margin, min_side) : cv::Rect(0, 0, grey.cols, grey.rows);
  // Copies, not views: a detector may then not read pixels outside the crop.
  cv::Mat image, image_mask;
  if (image_scale == 1.0) {
    image = grey(roi).clone(), image_mask = mask(roi).clone();
  } else {
    cv::resize(grey(roi), image, cv::Size(), image_scale, image_scale, cv::INTER_AREA);
    cv::resize(mask(roi), image_mask, image.size(), 0.0, 0.0, cv::INTER_NEAREST);
  }
  detector.detectAndCompute(image, image_mask, features.keypoints, features.descriptors);
  if (features.descriptors.rows != int(features.keypoints.size()))
    throw Error(std::string("keypoint detection: ") + std::to_string(features.keypoints.size()) + " keypoints but " +
                std::to_string(features.descriptors.rows) +
                " descriptor rows; the detector must describe every keypoint it returns");
  // Pixel centres: scaled pixel i covers original pixels [i, i + 1) / scale.
  const float to_original = float(1.0 / image_scale), shift = 0.5f * to_original - 0.5f;
  for (cv::KeyPoint& keypoint : features.keypoints) {
    keypoint.pt = keypoint.pt * to_original + cv::Point2f(float(roi.x) + shift, float(roi.y) + shift);
    keypoint.size *= to_original;
  }
  if (!features.keypoints.empty()) sortCanonically(features);
  return features;
}

FrameFeatures combined(const FrameFeatures& a, const FrameFeatures& b) {
  if (a.keypoints.empty()) return {b.keypoints, b.descriptors.clone()};
  if (b.keypoints.empty()) return {a.keypoints, a.descriptors.clone()};
  FrameFeatures both;
  both.keypoints = a.keypoints;
  both.keypoints.insert(both.keypoints.end(), b.keypoints.begin(), b.keypoints.end());
  cv::vconcat(a.descriptors, b.descriptors, both.descriptors);
  sortCanonically(both);
  return both;
}

}  // namespace aom::opencv_features
