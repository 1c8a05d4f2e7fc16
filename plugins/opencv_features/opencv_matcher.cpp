#include "opencv_matcher.hpp"

#include <cmath>
#include <optional>
#include <string>

namespace aom::opencv_features {

namespace {

/// Table-frame point of a keypoint: depth of the pixel it lies in, back-projected
/// at the keypoint's sub-pixel position. None where the depth has no return.
std::optional<Eigen::Vector3d> tablePoint(const RgbdFrame& frame, const cv::KeyPoint& keypoint) {
  const Intrinsics& K = frame.intrinsics;
  const int u = int(std::lround(keypoint.pt.x));
  const int v = int(std::lround(keypoint.pt.y));
  if (u < 0 || v < 0 || u >= K.width || v >= K.height) return std::nullopt;
  const float depth = frame.depthAt(u, v);
  if (!std::isfinite(depth) || depth <= 0.0f) return std::nullopt;
  return frame.T_W_C * K.backProject(keypoint.pt.x, keypoint.pt.y, depth);
}

/// The matches whose keypoints both have depth, as 3-D pairs (NaN depth drops the match).
std::vector<PointPair> liftMatches(const RgbdFrame& previous, const FrameFeatures& a, const RgbdFrame& current,
                                   const FrameFeatures& b, const std::vector<cv::DMatch>& matches) {
  std::vector<PointPair> pairs;
  pairs.reserve(matches.size());
  for (const cv::DMatch& match : matches) {
    const auto p = tablePoint(previous, a.keypoints[std::size_t(match.queryIdx)]);
    const auto c = tablePoint(current, b.keypoints[std::size_t(match.trainIdx)]);
    if (p && c) pairs.push_back({*p, *c});
  }
  return pairs;
}

std::vector<std::pair<Eigen::Vector3f, Eigen::Vector3f>> inlierPairs(const std::vector<PointPair>& pairs,
                                                                     const std::vector<int>& inliers) {
  std::vector<std::pair<Eigen::Vector3f, Eigen::Vector3f>> result;
  result.reserve(inliers.size());
  for (const int i : inliers)
    result.emplace_back(pairs[std::size_t(i)].previous.cast<float>(), pairs[std::size_t(i)].current.cast<float>());
  return result;
}

}  // namespace

void OpenCvMatcher::declareSharedParameters(ParamSchema& s, std::int64_t crop_margin, bool float_descriptors,
                                            double image_scale) {
  s.integer("crop_margin", crop_margin, "px",
            "detect only in the mask's bounding box grown by this margin (-1: whole image); the margin keeps "
            "descriptor patches at the object's outline whole")
      .range(-1, 4096);
  s.real("image_scale", image_scale, "",
         "detect in the crop shrunk by this factor (area averaging); keypoints are mapped back to full-image "
         "pixels, so their depth is looked up at full resolution")
      .range(0.25, 1.0);
  s.real("ratio", 0.75, "", "Lowe's ratio test: keep a match when its distance is below ratio x the second best")
      .range(0.1, 1.0);
  s.flag("cross_check", false, "keep only matches that are also the best match from the current frame back");
  // 32 instead of 64 saves little (aom-bench-perception, ASIFT at max_tilt 3)
  // and costs robustness seed 10 F-score at 3 mm.
  if (float_descriptors)
    s.integer("flann_checks", 64, "", "FLANN kd-tree leaves searched per descriptor (more: slower, more exact)")
        .range(1, 100000);
  s.integer("cached_frames", 2, "",
            "frames whose features are kept for reuse: the pipeline's frame k is the current frame of one call "
            "and the previous frame of the next (0: describe every frame anew)")
      .range(0, 16);
  s.real("inlier_threshold", 0.01, "m",
         "RANSAC: a match is an inlier when the fit maps it within this distance; samples whose triangle is "
         "flatter than this are skipped")
      .range(0.0005, 0.05);
  s.integer("ransac_iterations", 1000, "", "RANSAC: number of 3-point samples drawn").range(1, 1000000);
  s.integer("min_inliers", 12, "", "fewer inliers than this give the identity fallback").range(3, 100000);
}

void OpenCvMatcher::onConfigure(const Params& params, Context& context) {
  crop_margin_ = int(params.integer("crop_margin"));
  image_scale_ = params.real("image_scale");
  min_inliers_ = int(params.integer("min_inliers"));
  matching_.ratio = params.real("ratio");
  matching_.cross_check = params.flag("cross_check");
  if (params.has("flann_checks")) matching_.flann_checks = int(params.integer("flann_checks"));
  // One seed for every call: the same frames always give the same guess,
  // whatever was estimated before.
  matching_.seed = context.seed();
  ransac_.seed = context.seed();
  ransac_.inlier_threshold = params.real("inlier_threshold");
  ransac_.iterations = int(params.integer("ransac_iterations"));
  cache_ = FeatureCache(std::size_t(params.integer("cached_frames")));
  detector_ = createDetector(params);
  more_views_ = createMoreViews(params);
  if (params.has("more_views_below_inliers")) more_views_below_inliers_ = int(params.integer("more_views_below_inliers"));
}

FrameFeatures OpenCvMatcher::describe(const RgbdFrame& frame, const ImageMask& mask, const char* which, int stage) {
  const cv::Mat usable = usableObjectMask(frame, mask, which);
  if (cv::countNonZero(usable) == 0) return {};
  if (const FrameFeatures* known = cache_.find(frame.rgb, usable, stage)) return *known;
  FrameFeatures features =
      stage == 0 ? detectFeatures(*detector_, greyImage(frame), usable, crop_margin_, image_scale_)
                 : combined(describe(frame, mask, which, 0),
                            detectFeatures(*more_views_, greyImage(frame), usable, crop_margin_, image_scale_));
  cache_.store(frame.rgb, usable, stage, features);
  return features;
}

InitialGuess OpenCvMatcher::fallback(InitialGuess guess, const std::string& reason) const {
  guess.T_previous_current = Pose3::Identity();
  guess.fallback = true;
  guess.inlier_pairs.clear();
  log().debug("identity fallback: " + reason);
  return guess;
}

InitialGuess OpenCvMatcher::doEstimate(const RgbdFrame& previous, const ImageMask& previous_mask,
                                       const RgbdFrame& current, const ImageMask& current_mask) {
  try {
    return estimateWithOpenCv(previous, previous_mask, current, current_mask);
  } catch (const cv::Exception& e) {
    // cv::Exception says where in OpenCV, not which instance: name it here.
    throw Error(detail::who(context()) + ": OpenCV failed: " + e.what() +
                "; the parameters or the frames are outside what OpenCV accepts: check this instance's keys");
  }
}

InitialGuess OpenCvMatcher::estimateWithOpenCv(const RgbdFrame& previous, const ImageMask& previous_mask,
                                               const RgbdFrame& current, const ImageMask& current_mask) {
  const InitialGuess first = estimateAt(0, previous, previous_mask, current, current_mask);
  if (more_views_ == nullptr || first.inliers >= more_views_below_inliers_) return first;
  InitialGuess more = estimateAt(1, previous, previous_mask, current, current_mask);
  log().debug(std::to_string(first.inliers) + " inliers from the first views, below more_views_below_inliers " +
              std::to_string(more_views_below_inliers_) + "; " + std::to_string(more.inliers) + " with the more views");
  // More keypoints can also lose matches (a closer second best fails the ratio test).
  return more.inliers >= first.inliers ? more : first;
}

InitialGuess OpenCvMatcher::estimateAt(int stage, const RgbdFrame& previous, const ImageMask& previous_mask,
                                       const RgbdFrame& current, const ImageMask& current_mask) {
  InitialGuess guess;
  const FrameFeatures a = describe(previous, previous_mask, "previous", stage);
  const FrameFeatures b = describe(current, current_mask, "current", stage);
  guess.keypoints_previous = int(a.keypoints.size());
  guess.keypoints_current = int(b.keypoints.size());
  if (a.keypoints.empty() || b.keypoints.empty())
    return fallback(guess, "no keypoints inside a mask with depth (previous " +
                               std::to_string(guess.keypoints_previous) + ", current " +
                               std::to_string(guess.keypoints_current) + ")");

  const std::vector<cv::DMatch> matches = matchDescriptors(a.descriptors, b.descriptors, matching_);
  guess.matches = int(matches.size());
  const std::vector<PointPair> pairs = liftMatches(previous, a, current, b, matches);
  const RigidFit fit = ransacRigid(pairs, ransac_);
  // On a fallback `inliers` still reports the rejected consensus, for diagnosis;
  // its pairs are dropped because they do not belong to the identity.
  guess.inliers = int(fit.inliers.size());
  if (guess.inliers < min_inliers_)
    return fallback(guess, std::to_string(guess.inliers) + " inliers of " + std::to_string(pairs.size()) +
                               " matches with depth, below min_inliers " + std::to_string(min_inliers_));
  // Cannot happen with >= 3 non-collinear inliers; kept so that no NaN ever leaves the plugin.
  if (!isRigid(fit.T_previous_current, 1e-6)) return fallback(guess, "the rigid fit is not finite or not a rotation");
  guess.T_previous_current = fit.T_previous_current;
  guess.fallback = false;
  log().debug("guess from " + std::to_string(guess.inliers) + " inliers: turn " +
              std::to_string(Eigen::AngleAxisd(fit.T_previous_current.linear()).angle() * 180.0 / M_PI) +
              " deg, shift " + std::to_string(fit.T_previous_current.translation().norm() * 1e3) + " mm");
  guess.inlier_pairs = inlierPairs(pairs, fit.inliers);
  return guess;
}

}  // namespace aom::opencv_features
