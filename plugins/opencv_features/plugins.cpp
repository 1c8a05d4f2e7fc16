// asift, sift, orb, akaze: the detectors of the opencv_features library. Each
// plugin declares its keys and builds its OpenCV Feature2D; the rest (mask,
// matching, 3-D lifting, RANSAC) is OpenCvMatcher's.
#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>
#include <vector>

#include <opencv2/features2d.hpp>

#include "opencv_matcher.hpp"

namespace aom::opencv_features {

namespace {

// Margins: SIFT and AKAZE describe a patch several times a keypoint's scale
// and ORB ignores keypoints within edge_threshold (31 px) of the image border,
// so a crop needs that much context around the object for keypoints at its
// outline.
constexpr std::int64_t kSiftCropMargin = 24;
constexpr std::int64_t kOrbCropMargin = 40;
constexpr std::int64_t kAkazeCropMargin = 32;

/// A number as a config would write it (4, 1.41421, 2.7e+11), for messages.
std::string number(double value) {
  std::ostringstream out;
  out << value;
  return out.str();
}

void declareSiftParameters(ParamSchema& s, const std::string& scope) {
  s.integer("max_features", 0, "", "SIFT: keep the strongest N keypoints" + scope + " (0: all)").range(0, 1000000);
  s.integer("octave_layers", 3, "", "SIFT: layers per octave").range(1, 10);
  s.real("contrast_threshold", 0.04, "", "SIFT: weaker extrema (low contrast) are dropped").range(0.0001, 1.0);
  s.real("edge_threshold", 10.0, "", "SIFT: extrema on edges (principal curvature ratio above this) are dropped")
      .range(1.0, 100.0);
  s.real("sigma", 1.6, "px", "SIFT: Gaussian blur of the first octave").range(0.5, 5.0);
}

cv::Ptr<cv::SIFT> createSift(const Params& params) {
  return cv::SIFT::create(int(params.integer("max_features")), int(params.integer("octave_layers")),
                          params.real("contrast_threshold"), params.real("edge_threshold"), params.real("sigma"));
}

/// SIFT on the object: float descriptors, FLANN matching.
class SiftMatcher final : public OpenCvMatcher {
 public:
  static constexpr const char* kSummary =
      "SIFT keypoints in the object mask, FLANN ratio-test matches, depth-lifted rigid RANSAC";

  static ParamSchema parameters() {
    ParamSchema s;
    declareSiftParameters(s, "");
    declareSharedParameters(s, kSiftCropMargin, true);
    return s;
  }

 protected:
  cv::Ptr<cv::Feature2D> createDetector(const Params& params) const override { return createSift(params); }
};

/// ASIFT (Yu & Morel 2011): SIFT on affinely warped copies of the object, so
/// that faces seen under a changed tilt still match.
class AsiftMatcher final : public OpenCvMatcher {
 public:
  static constexpr const char* kSummary =
      "ASIFT (cv::AffineFeature over SIFT) in the cropped object mask, FLANN matches, depth-lifted rigid RANSAC";

  // Why image_scale 0.5: SIFT doubles its input before the first octave, so
  // the half-size crop is still sampled at the frame's own resolution, and
  // each warped view costs a quarter, for fewer inliers and a slightly
  // larger rotation error that ICP refines (aom-bench-perception, milk box
  // pairs, feature plugins).
  // The default run stays within the targets at 0.5; the soup can, whose
  // only cue for the turn is its label, needs 1.0 (configs/soup_can.yaml).
  static constexpr double kAsiftImageScale = 0.5;
  static constexpr std::int64_t kAsiftMaxTilt = 5;

  // Why crop_margin: ASIFT runs SIFT's whole pyramid on each of its
  // warped views (43 at max_tilt 5), and a detection mask only
  // drops keypoints afterwards, so the cost follows the image area, not the
  // mask. On the milk box frame, cropping the 640 x 480 image to the object
  // pixels' box + 24 px takes a fraction of the time for nearly as many
  // keypoints inside the mask and the same motion estimate (figures in
  // docs/performance.md, aom-bench-perception).
  static ParamSchema parameters() {
    ParamSchema s;
    // Yu & Morel's 5 (tilts up to 5.66, faces up to 80 deg from the view).
    // 3 (tilts 1, 1.41, 2) halves the cost (each tilt costs about 2.5
    // unwarped images; aom-bench-perception, milk box pairs) and the default
    // run keeps its figures, but the robustness seeds lose accuracy (seed
    // 10's per-frame error and F-score), so ICP does not fully undo a poorer
    // guess. Kept at 5; `max_tilt: 3` in a
    // config is the faster variant.
    s.integer("max_tilt", kAsiftMaxTilt, "",
              "highest tilt index: tilts tilt_step^k up to k = max_tilt (5 in Yu & Morel); the highest tilt "
              "must stay within 16")
        .range(1, 10);
    s.integer("min_tilt", 0, "",
              "lowest tilt index, below max_tilt; 0 adds the unwarped image. OpenCV 4.6 starts the tilts at "
              "tilt_step whatever min_tilt is: min_tilt >= 1 gives max_tilt - min_tilt + 1 tilts tilt_step^1, "
              "^2, ... (min 3, max 5: 1.41, 2, 2.83)")
        .range(0, 9);
    s.real("tilt_step", 1.4142135623730951, "", "ratio between successive tilts (sqrt 2 in Yu & Morel)")
        .range(1.01, 4.0);
    s.real("rotate_step_base", 72.0, "deg", "rotation step at tilt t is rotate_step_base / t (72 in Yu & Morel)")
        .range(10.0, 180.0);
    // Why the horizontal views first: turning about the table normal
    // foreshortens the faces along the image's x axis, and those 6 of the
    // 43 views match the milk box's consecutive frames at a fraction of the
    // cost, with fewer inliers but the same ICP result (aom-bench-perception,
    // feature plugins). A pair they leave below 30 inliers is described in
    // the other views too, which with the first ones are exactly Yu & Morel's
    // set (tested): YCB textures need them (the sugar box's pairs mostly do),
    // and the object configs set 180.
    s.real("roll_span_deg", 0.0, "deg",
           "the views described first: tilt directions (rolls) within +-span/2 of the image's x axis (180: every "
           "direction at once, as Yu & Morel). Turning about the table normal foreshortens the faces along x")
        .range(0.0, 180.0);
    s.integer("more_views_below_inliers", 30, "",
              "when the first views give a pair fewer inliers than this, both frames are also described in the "
              "other views of the full set and the pair is matched again (only with roll_span_deg below 180)")
        .range(0, 100000);
    declareSiftParameters(s, " per simulated view");
    declareSharedParameters(s, kSiftCropMargin, true, kAsiftImageScale);
    return s;
  }

 protected:
  cv::Ptr<cv::Feature2D> createDetector(const Params& params) const override {
    const int max_tilt = int(params.integer("max_tilt"));
    const int min_tilt = int(params.integer("min_tilt"));
    const double tilt_step = params.real("tilt_step");
    if (min_tilt >= max_tilt)  // cv::AffineFeature::create asserts this
      throw ConfigError("min_tilt", std::to_string(min_tilt) + " is not below max_tilt " + std::to_string(max_tilt) +
                                        "; min_tilt must be smaller than max_tilt: lower min_tilt or raise max_tilt");
    // Views at tilt t are blurred by 0.8 sqrt(t^2 - 1) px and sampled every
    // rotate_step_base / t degrees, so the cost explodes with the highest
    // tilt (max_tilt 4 at tilt_step 4, tilt 256: one frame pair ran for more
    // than 8 minutes) while a face foreshortened beyond about 16:1 has
    // nothing left to match.
    const double highest = std::pow(tilt_step, max_tilt - std::max(min_tilt, 1) + 1);
    if (highest > kMaxTilt)
      throw ConfigError("max_tilt", std::to_string(max_tilt) + " with tilt_step " + number(tilt_step) +
                                        " gives a highest tilt of " + number(highest) + ", above " +
                                        std::to_string(int(kMaxTilt)) + "; lower max_tilt or tilt_step");
    return viewsOf(params, true);
  }

  cv::Ptr<cv::Feature2D> createMoreViews(const Params& params) const override {
    cv::Ptr<cv::AffineFeature> rest = viewsOf(params, false);
    std::vector<float> tilts, rolls;
    rest->getViewParams(tilts, rolls);
    return tilts.empty() ? nullptr : rest;
  }

 private:
  static constexpr double kMaxTilt = 16.0;

  /// Yu & Morel's views whose roll (tilt direction, 0-180 deg; 0 and 180
  /// both foreshorten along x) lies within roll_span_deg / 2 of the x axis
  /// (`within`), or the others. The two sets together are the full set.
  static cv::Ptr<cv::AffineFeature> viewsOf(const Params& params, bool within) {
    cv::Ptr<cv::AffineFeature> asift =
        cv::AffineFeature::create(createSift(params), int(params.integer("max_tilt")), int(params.integer("min_tilt")),
                                  float(params.real("tilt_step")), float(params.real("rotate_step_base")));
    const double half_span = 0.5 * params.real("roll_span_deg") + 1e-3;
    std::vector<float> tilts, rolls, kept_tilts, kept_rolls;
    asift->getViewParams(tilts, rolls);
    for (std::size_t i = 0; i < tilts.size(); ++i) {
      const double from_x = std::min<double>(rolls[i], 180.0 - rolls[i]);
      if ((from_x <= half_span) == within) kept_tilts.push_back(tilts[i]), kept_rolls.push_back(rolls[i]);
    }
    asift->setViewParams(kept_tilts, kept_rolls);
    return asift;
  }
};

/// ORB: binary descriptors, brute-force Hamming matching. Fast; weak under
/// large viewpoint changes.
class OrbMatcher final : public OpenCvMatcher {
 public:
  static constexpr const char* kSummary =
      "ORB keypoints in the object mask, Hamming ratio-test matches, depth-lifted rigid RANSAC";

  static ParamSchema parameters() {
    ParamSchema s;
    s.integer("max_features", 1000, "", "ORB: keep the strongest N keypoints").range(1, 1000000);
    s.real("scale_factor", 1.2, "", "ORB: scale ratio between pyramid levels").range(1.01, 4.0);
    s.integer("levels", 8, "", "ORB: pyramid levels").range(1, 20);
    s.integer("edge_threshold", 31, "px", "ORB: no keypoints this close to the (cropped) image border")
        .range(1, 256);
    s.integer("patch_size", 31, "px", "ORB: size of the patch the descriptor samples").range(2, 256);
    s.integer("fast_threshold", 20, "", "ORB: FAST corner threshold, grey levels").range(1, 255);
    declareSharedParameters(s, kOrbCropMargin, false);
    return s;
  }

 protected:
  cv::Ptr<cv::Feature2D> createDetector(const Params& params) const override {
    const std::int64_t margin = params.integer("crop_margin");
    const std::int64_t edge = params.integer("edge_threshold");
    if (margin >= 0 && margin < edge)
      throw ConfigError("crop_margin", std::to_string(margin) + " px is below edge_threshold " + std::to_string(edge) +
                                           " px; ORB drops keypoints within edge_threshold of the crop's border, "
                                           "which would cut the object's outline: raise crop_margin or use -1");
    // The coarsest level of a 64 px crop (the smallest this library makes) must keep 2 px.
    const double coarsest = std::pow(params.real("scale_factor"), double(params.integer("levels") - 1));
    if (coarsest > kMaxOrbDownscale)
      throw ConfigError("levels", std::to_string(params.integer("levels")) + " levels of scale_factor " +
                                      number(params.real("scale_factor")) + " shrink the image " + number(coarsest) +
                                      " times, more than " +
                                      std::to_string(int(kMaxOrbDownscale)) +
                                      "; lower levels or scale_factor");
    return cv::ORB::create(int(params.integer("max_features")), float(params.real("scale_factor")),
                           int(params.integer("levels")), int(edge), 0, 2, cv::ORB::HARRIS_SCORE,
                           int(params.integer("patch_size")), int(params.integer("fast_threshold")));
  }

 private:
  static constexpr double kMaxOrbDownscale = 32.0;
};

cv::KAZE::DiffusivityType diffusivityOf(const std::string& name) {
  if (name == "pm_g1") return cv::KAZE::DIFF_PM_G1;
  if (name == "weickert") return cv::KAZE::DIFF_WEICKERT;
  if (name == "charbonnier") return cv::KAZE::DIFF_CHARBONNIER;
  return cv::KAZE::DIFF_PM_G2;
}

/// AKAZE: nonlinear scale space, binary MLDB descriptors, Hamming matching.
class AkazeMatcher final : public OpenCvMatcher {
 public:
  static constexpr const char* kSummary =
      "AKAZE keypoints (MLDB) in the object mask, Hamming ratio-test matches, depth-lifted rigid RANSAC";

  static ParamSchema parameters() {
    ParamSchema s;
    s.real("threshold", 0.001, "", "AKAZE: detector response threshold").range(1e-6, 1.0);
    s.integer("octaves", 4, "", "AKAZE: octaves of the scale space").range(1, 10);
    s.integer("octave_layers", 4, "", "AKAZE: sublevels per octave").range(1, 10);
    s.choice("diffusivity", "pm_g2", {"pm_g1", "pm_g2", "weickert", "charbonnier"},
             "AKAZE: conductance function of the nonlinear diffusion");
    declareSharedParameters(s, kAkazeCropMargin, false);
    return s;
  }

 protected:
  cv::Ptr<cv::Feature2D> createDetector(const Params& params) const override {
    return cv::AKAZE::create(cv::AKAZE::DESCRIPTOR_MLDB, 0, 3, float(params.real("threshold")),
                             int(params.integer("octaves")), int(params.integer("octave_layers")),
                             diffusivityOf(params.text("diffusivity")));
  }
};

}  // namespace

AOM_PLUGIN(features, AsiftMatcher, "asift")
AOM_PLUGIN(features, SiftMatcher, "sift")
AOM_PLUGIN(features, OrbMatcher, "orb")
AOM_PLUGIN(features, AkazeMatcher, "akaze")

}  // namespace aom::opencv_features
