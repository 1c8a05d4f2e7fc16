#pragma once
// Kind "segmenter": extracts the object's points from a frame.
#include <optional>
#include <string>

#include "kind_checks.hpp"
#include "plugin.hpp"
#include "types.hpp"

namespace aom {

struct SegmentationHint {
  std::optional<Eigen::Vector3d> last_centroid_W;  ///< where the object was last seen
};

struct Segmentation {
  bool found = false;
  std::string reason;   ///< when not found: why ("object lost: no cluster above the table")
  PointCloud object_W;  ///< object points in the table frame, with colours, normals, pixels
  ImageMask mask;       ///< object pixels, frame-sized
  Eigen::Vector3d centroid_W = Eigen::Vector3d::Zero();
};

class Segmenter : public Plugin {
 public:
  static constexpr const char* kKind = "segmenter";
  const char* kind() const final { return kKind; }

  /// Not finding the object is a result (found = false), not an exception.
  Segmentation segment(const RgbdFrame& frame, const SegmentationHint& hint = {}) {
    detail::checkFrame(frame, context(), /*produced=*/false);
    Segmentation result = timed("segment", [&] { return doSegment(frame, hint); });
    detail::requireResult(result.object_W.consistent(), context(), "object cloud channels differ in length");
    detail::requireResult(!result.found || (result.mask.width == frame.intrinsics.width &&
                                            result.mask.height == frame.intrinsics.height &&
                                            result.mask.data.size() == frame.intrinsics.pixelCount()),
                          context(), "mask must be frame-sized when the object is found");
    detail::requireResult(result.found || !result.reason.empty(), context(),
                          "a segmentation that found nothing must say why (reason)");
    return result;
  }

 protected:
  virtual Segmentation doSegment(const RgbdFrame& frame, const SegmentationHint& hint) = 0;
};

namespace kinds { using segmenter = Segmenter; }

}  // namespace aom
