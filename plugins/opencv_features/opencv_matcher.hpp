#pragma once
// The part every matcher of this library shares: object mask, detection,
// ratio-test matching, lifting to 3-D with depth and the rigid RANSAC. A
// plugin only says which OpenCV detector to use and declares its parameters.
#include <opencv2/features2d.hpp>

#include <aom/features.hpp>

#include "descriptor_matching.hpp"
#include "feature_cache.hpp"
#include "keypoint_detection.hpp"
#include "rigid_ransac.hpp"

namespace aom::opencv_features {

class OpenCvMatcher : public Features {
 public:
  /// Declares the keys every matcher reads. `crop_margin` and `image_scale`
  /// are the plugin's defaults; `float_descriptors` adds the FLANN setting.
  static void declareSharedParameters(ParamSchema& schema, std::int64_t crop_margin, bool float_descriptors,
                                      double image_scale = 1.0);

 protected:
  void onConfigure(const Params& params, Context& context) final;
  InitialGuess doEstimate(const RgbdFrame& previous, const ImageMask& previous_mask, const RgbdFrame& current,
                          const ImageMask& current_mask) final;

  /// The detector and describer, built from the plugin's own keys. Throw
  /// ConfigError for rules that span several keys.
  virtual cv::Ptr<cv::Feature2D> createDetector(const Params& params) const = 0;
  /// A second stage, or nullptr: further views of the same scene whose
  /// keypoints are added to the first detector's when a pair's guess has
  /// fewer than `more_views_below_inliers` inliers (a plugin that has one
  /// declares that key).
  virtual cv::Ptr<cv::Feature2D> createMoreViews(const Params&) const { return nullptr; }

 private:
  InitialGuess estimateWithOpenCv(const RgbdFrame& previous, const ImageMask& previous_mask, const RgbdFrame& current,
                                  const ImageMask& current_mask);
  /// The guess from the features of `stage` (0: the detector's, 1: with the more views too).
  InitialGuess estimateAt(int stage, const RgbdFrame& previous, const ImageMask& previous_mask,
                          const RgbdFrame& current, const ImageMask& current_mask);
  FrameFeatures describe(const RgbdFrame& frame, const ImageMask& mask, const char* which, int stage);
  InitialGuess fallback(InitialGuess guess, const std::string& reason) const;

  cv::Ptr<cv::Feature2D> detector_, more_views_;
  int more_views_below_inliers_ = 0;
  int crop_margin_ = -1;
  double image_scale_ = 1.0;
  int min_inliers_ = 12;
  MatchingOptions matching_;
  RansacOptions ransac_;
  FeatureCache cache_{0};
};

}  // namespace aom::opencv_features
