// The opencv_features matchers (asift, sift, orb, akaze) against the simulated
// milk box's ground truth: frames of the box turned about the table normal,
// each plugin built through the host from a one-line config as a run builds it.
// Inliers and times are printed for the report ("[ features ]" lines).
#include <chrono>
#include <cmath>
#include <iomanip>
#include <iostream>
#include <limits>
#include <map>
#include <memory>
#include <sstream>
#include <string>
#include <utility>

#include <gtest/gtest.h>

#include <aom/features.hpp>

#include "perception_support.hpp"
#include "plugin_host.hpp"

namespace aom::test {
namespace {
std::string configOf(const std::string& plugin, const std::string& extra = "") {
  return "features: {plugin: " + plugin + (extra.empty() ? "" : ", " + extra) + "}\n";
}

/// Milk box frames with Kinect noise, rendered once per yaw for the whole run.
const TruthFrame& milkBoxAt(double yaw_deg) {
  static std::map<double, TruthFrame> frames;
  auto it = frames.find(yaw_deg);
  if (it == frames.end()) it = frames.emplace(yaw_deg, frameAtYaw(yaw_deg)).first;
  return it->second;
}

/// What the guess should be: current-frame object points onto the previous frame's.
Pose3 trueMotion(const TruthFrame& previous, const TruthFrame& current) {
  return previous.T_W_O * current.T_W_O.inverse();
}

struct Timed {
  InitialGuess guess;
  double seconds = 0.0;
};

Timed estimateTimed(Features& matcher, const TruthFrame& previous, const TruthFrame& current) {
  const auto start = std::chrono::steady_clock::now();
  Timed result;
  result.guess = matcher.estimate(previous.frame, previous.mask, current.frame, current.mask);
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

void report(const std::string& plugin, const std::string& what, const Timed& t, const Pose3& truth) {
  std::cout << "[ features ] " << std::left << std::setw(6) << plugin << std::setw(22) << what << std::right
            << " keypoints " << std::setw(5) << t.guess.keypoints_previous << "/" << std::setw(5)
            << t.guess.keypoints_current << "  matches " << std::setw(5) << t.guess.matches << "  inliers "
            << std::setw(5) << t.guess.inliers << (t.guess.fallback ? " (fallback)" : "           ") << "  error "
            << std::fixed << std::setprecision(2) << rotationErrorDeg(t.guess.T_previous_current, truth) << " deg "
            << std::setprecision(1) << 1000.0 * translationError(t.guess.T_previous_current, truth) << " mm  time "
            << std::setprecision(0) << 1000.0 * t.seconds << " ms" << std::defaultfloat << std::endl;
}

/// Estimates `previous` -> `current` with a fresh instance of `plugin` and prints the figures.
Timed estimateAndReport(const std::string& plugin, double previous_yaw, double current_yaw) {
  PluginHost host(configOf(plugin));
  const TruthFrame& previous = milkBoxAt(previous_yaw);
  const TruthFrame& current = milkBoxAt(current_yaw);
  const Timed t = estimateTimed(host.get<Features>(), previous, current);
  std::ostringstream what;
  what << previous_yaw << " -> " << current_yaw << " deg";
  report(plugin, what.str(), t, trueMotion(previous, current));
  return t;
}

// Tolerances for "a good transform" between frames 15-40 deg apart. With the
// Kinect model's depth noise (~2 mm at 0.8 m) and its 1 px RGB-to-depth shift
// the four matchers were within 1.2 deg and 3 mm; the bounds leave room for
// other seeds and noise draws.
constexpr double kMaxRotationErrorDeg = 3.0;
constexpr double kMaxTranslationError = 0.008;  // m

void expectGoodMotion(const InitialGuess& guess, const Pose3& truth, int min_inliers) {
  EXPECT_FALSE(guess.fallback);
  EXPECT_GE(guess.inliers, min_inliers);
  EXPECT_LE(guess.inliers, guess.matches);
  EXPECT_EQ(guess.inlier_pairs.size(), std::size_t(guess.inliers));
  EXPECT_LT(rotationErrorDeg(guess.T_previous_current, truth), kMaxRotationErrorDeg);
  EXPECT_LT(translationError(guess.T_previous_current, truth), kMaxTranslationError);
}

void expectFlaggedIdentity(const InitialGuess& guess) {
  EXPECT_TRUE(guess.fallback);
  EXPECT_TRUE(guess.T_previous_current.isApprox(Pose3::Identity()));
  EXPECT_TRUE(guess.inlier_pairs.empty());
}

const std::vector<std::string> kAllPlugins = {"asift", "sift", "orb", "akaze"};

class FeaturesOnMilkBox : public ::testing::TestWithParam<std::string> {};

TEST_P(FeaturesOnMilkBox, FramesFifteenDegreesApartGiveTheTrueMotion) {
  const Timed t = estimateAndReport(GetParam(), 0, 15);
  expectGoodMotion(t.guess, trueMotion(milkBoxAt(0), milkBoxAt(15)), 20);
}

TEST_P(FeaturesOnMilkBox, InlierPairsAreTheSameObjectPointInBothFrames) {
  PluginHost host(configOf(GetParam()));
  const TruthFrame& previous = milkBoxAt(0);
  const TruthFrame& current = milkBoxAt(15);
  const InitialGuess guess = host.get<Features>().estimate(previous.frame, previous.mask, current.frame, current.mask);
  ASSERT_FALSE(guess.inlier_pairs.empty());
  const Pose3 truth = trueMotion(previous, current);
  for (const auto& [p, c] : guess.inlier_pairs) {
    // Within the RANSAC threshold of the fit, and within twice that of the truth.
    EXPECT_LT((guess.T_previous_current * c.cast<double>() - p.cast<double>()).norm(), 0.0101);
    EXPECT_LT((truth * c.cast<double>() - p.cast<double>()).norm(), 0.02);
  }
}

TEST_P(FeaturesOnMilkBox, FramesFortyDegreesApartAreEitherRightOrAFlaggedFallback) {
  const Timed t = estimateAndReport(GetParam(), 0, 40);
  if (t.guess.fallback) expectFlaggedIdentity(t.guess);
  else expectGoodMotion(t.guess, trueMotion(milkBoxAt(0), milkBoxAt(40)), 12);
}

TEST_P(FeaturesOnMilkBox, IdenticalFramesGiveTheIdentity) {
  const Timed t = estimateAndReport(GetParam(), 15, 15);
  EXPECT_FALSE(t.guess.fallback);
  EXPECT_GE(t.guess.inliers, 20);
  EXPECT_LT(rotationErrorDeg(t.guess.T_previous_current, Pose3::Identity()), 1e-3);
  EXPECT_LT(t.guess.T_previous_current.translation().norm(), 1e-5);
}

TEST_P(FeaturesOnMilkBox, AnEmptyMaskIsAFlaggedFallback) {
  PluginHost host(configOf(GetParam()));
  const TruthFrame& f = milkBoxAt(0);
  ImageMask nothing{f.mask.width, f.mask.height, std::vector<std::uint8_t>(f.mask.data.size(), 0)};
  InitialGuess guess;
  ASSERT_NO_THROW(guess = host.get<Features>().estimate(f.frame, f.mask, f.frame, nothing));
  expectFlaggedIdentity(guess);
  EXPECT_EQ(guess.keypoints_current, 0);
  ASSERT_NO_THROW(guess = host.get<Features>().estimate(f.frame, ImageMask{}, f.frame, f.mask));
  expectFlaggedIdentity(guess);
  EXPECT_EQ(guess.keypoints_previous, 0);
}

// A segmenter may hand over a sliver of the object: a crop of a few pixels,
// at the image border, must not upset the detectors.
TEST_P(FeaturesOnMilkBox, ATinyMaskAtTheBorderIsAFlaggedFallback) {
  PluginHost host(configOf(GetParam()));
  const TruthFrame& f = milkBoxAt(0);
  for (const int size : {1, 5}) {
    ImageMask corner{f.mask.width, f.mask.height, std::vector<std::uint8_t>(f.mask.data.size(), 0)};
    for (int v = f.mask.height - size; v < f.mask.height; ++v)
      for (int u = 0; u < size; ++u) corner.data[std::size_t(v) * f.mask.width + u] = 1;
    RgbdFrame near = f.frame;  // give the corner depth, so that it is really used
    for (int v = f.mask.height - size; v < f.mask.height; ++v)
      for (int u = 0; u < size; ++u) near.depth[std::size_t(v) * f.mask.width + u] = 0.9f;
    InitialGuess guess;
    ASSERT_NO_THROW(guess = host.get<Features>().estimate(f.frame, f.mask, near, corner)) << size << " px";
    expectFlaggedIdentity(guess);
  }
}

TEST_P(FeaturesOnMilkBox, AFrameWithoutDepthIsAFlaggedFallback) {
  PluginHost host(configOf(GetParam()));
  const TruthFrame& f = milkBoxAt(0);
  RgbdFrame blind = f.frame;
  std::fill(blind.depth.begin(), blind.depth.end(), std::numeric_limits<float>::quiet_NaN());
  InitialGuess guess;
  ASSERT_NO_THROW(guess = host.get<Features>().estimate(f.frame, f.mask, blind, f.mask));
  expectFlaggedIdentity(guess);
  EXPECT_EQ(guess.inliers, 0);
}

TEST_P(FeaturesOnMilkBox, AMaskOfAnotherSizeIsRefusedByName) {
  PluginHost host(configOf(GetParam()));
  const TruthFrame& f = milkBoxAt(0);
  const ImageMask small{32, 24, std::vector<std::uint8_t>(32 * 24, 1)};
  try {
    host.get<Features>().estimate(f.frame, f.mask, f.frame, small);
    FAIL() << "a 32x24 mask on a 640x480 frame was accepted";
  } catch (const InvalidInputError& e) {
    EXPECT_NE(std::string(e.what()).find("current mask: 32x24"), std::string::npos) << e.what();
  }
}

/// Two estimates that must be the same: keypoints, matches, inliers, pose and pairs.
void expectSameGuess(const InitialGuess& a, const InitialGuess& b) {
  EXPECT_EQ(a.keypoints_previous, b.keypoints_previous);
  EXPECT_EQ(a.keypoints_current, b.keypoints_current);
  EXPECT_EQ(a.matches, b.matches);
  EXPECT_EQ(a.inliers, b.inliers);
  EXPECT_EQ(a.T_previous_current.matrix(), b.T_previous_current.matrix());
  ASSERT_EQ(a.inlier_pairs.size(), b.inlier_pairs.size());
  for (std::size_t i = 0; i < a.inlier_pairs.size(); ++i) EXPECT_EQ(a.inlier_pairs[i], b.inlier_pairs[i]) << i;
}

TEST_P(FeaturesOnMilkBox, TheSameSeedGivesTheSameResult) {
  const TruthFrame& previous = milkBoxAt(0);
  const TruthFrame& current = milkBoxAt(15);
  const auto run = [&] {
    PluginHost host("seed: 7\n" + configOf(GetParam()));
    return host.get<Features>().estimate(previous.frame, previous.mask, current.frame, current.mask);
  };
  expectSameGuess(run(), run());
}

INSTANTIATE_TEST_SUITE_P(Plugins, FeaturesOnMilkBox, ::testing::ValuesIn(kAllPlugins),
                         [](const auto& info) { return info.param; });

TEST(AsiftFeatures, FramesFortyDegreesApartStillGiveTheTrueMotion) {
  const Timed t = estimateAndReport("asift", 0, 40);
  expectGoodMotion(t.guess, trueMotion(milkBoxAt(0), milkBoxAt(40)), 20);
}

// A run matches frame k-1 to k and then k to k+1: the second call reuses the
// features of frame k, and must give what a matcher without memory gives.
TEST(AsiftFeatures, ReusingTheFeaturesOfASharedFrameChangesNothing) {
  PluginHost cached(configOf("asift"));
  PluginHost fresh(configOf("asift", "cached_frames: 0"));
  estimateTimed(cached.get<Features>(), milkBoxAt(0), milkBoxAt(15));
  const Timed reused = estimateTimed(cached.get<Features>(), milkBoxAt(15), milkBoxAt(40));
  const Timed anew = estimateTimed(fresh.get<Features>(), milkBoxAt(15), milkBoxAt(40));
  const Pose3 truth = trueMotion(milkBoxAt(15), milkBoxAt(40));
  report("asift", "15 -> 40 reused", reused, truth);
  report("asift", "15 -> 40 anew", anew, truth);
  expectSameGuess(reused.guess, anew.guess);
  expectGoodMotion(reused.guess, truth, 20);
}

/// The milk box pair 0 -> 15 seen by ASIFT with all of Yu & Morel's views
/// (first) and with the view schedule `schedule` (second).
std::pair<Timed, Timed> allViewsAndScheduled(const std::string& schedule) {
  PluginHost all(configOf("asift", "roll_span_deg: 180"));
  PluginHost scheduled(configOf("asift", schedule));
  return {estimateTimed(all.get<Features>(), milkBoxAt(0), milkBoxAt(15)),
          estimateTimed(scheduled.get<Features>(), milkBoxAt(0), milkBoxAt(15))};
}

// roll_span_deg splits Yu & Morel's views in two; a pair whose first views
// give too few inliers is described in the others too. The two sets together
// must be exactly the full set: the same keypoints, so the same guess.
TEST(AsiftViewSchedule, TheFirstViewsAndTheMoreViewsTogetherAreTheFullSet) {
  const auto [a, b] = allViewsAndScheduled("roll_span_deg: 0, more_views_below_inliers: 100000");
  const Pose3 truth = trueMotion(milkBoxAt(0), milkBoxAt(15));
  report("asift", "0 -> 15 all views", a, truth);
  report("asift", "0 -> 15 split views", b, truth);
  expectSameGuess(a.guess, b.guess);
}

// The horizontal views alone: fewer keypoints, still the true motion 15 deg
// apart (a box turning about the table normal foreshortens its faces along x).
TEST(AsiftViewSchedule, TheHorizontalViewsAloneGiveTheTrueMotionWithFewerKeypoints) {
  const auto [a, b] = allViewsAndScheduled("roll_span_deg: 0, more_views_below_inliers: 0");
  const Pose3 truth = trueMotion(milkBoxAt(0), milkBoxAt(15));
  report("asift", "0 -> 15 horizontal", b, truth);
  EXPECT_LT(b.guess.keypoints_previous, a.guess.keypoints_previous / 2);
  expectGoodMotion(b.guess, truth, 20);
}

// image_scale detects in a shrunk crop and maps the keypoints back: a wrong
// mapping would look depth up at the wrong pixels and give 3-D pairs that are
// not the same object point. asift defaults to 0.5, sift to 1.0; each is run
// at the other's scale here, asift with every view: its horizontal views
// alone at 1.0 put 458 of 1246 keypoints past the mask's edge, on the table,
// and their static depth outvotes the box's motion (docs/architecture.md,
// "keypoints past the mask").
TEST(FeatureImageScale, KeypointsFromAShrunkCropLieOnTheirFullSizePixels) {
  const Pose3 truth = trueMotion(milkBoxAt(0), milkBoxAt(15));
  for (const auto& [plugin, keys] : {std::pair<std::string, std::string>{"sift", "image_scale: 0.5"},
                                     {"asift", "image_scale: 1.0, roll_span_deg: 180"}}) {
    SCOPED_TRACE(plugin + " with " + keys);
    PluginHost host(configOf(plugin, keys));
    const InitialGuess guess =
        host.get<Features>().estimate(milkBoxAt(0).frame, milkBoxAt(0).mask, milkBoxAt(15).frame, milkBoxAt(15).mask);
    expectGoodMotion(guess, truth, 20);
    for (const auto& [p, c] : guess.inlier_pairs) EXPECT_LT((truth * c.cast<double>() - p.cast<double>()).norm(), 0.02);
  }
}

TEST(OrbFeatures, FramesFortyDegreesApartAreRightOrFlagged) {
  const Timed t = estimateAndReport("orb", 0, 40);
  if (t.guess.fallback) expectFlaggedIdentity(t.guess);
  else expectGoodMotion(t.guess, trueMotion(milkBoxAt(0), milkBoxAt(40)), 12);
}

/// Instance construction (and its configure) must fail naming `key`.
void expectConfigureFailure(const std::string& yaml, const std::string& key) {
  try {
    PluginHost host(yaml);
    FAIL() << "accepted: " << yaml;
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(key), std::string::npos) << e.what();
  }
}

TEST(FeaturesConfig, RulesSpanningSeveralKeysAreCheckedAtConfigure) {
  expectConfigureFailure(configOf("asift", "min_tilt: 4, max_tilt: 2"), "min_tilt: 4 is not below max_tilt 2");
  expectConfigureFailure(configOf("asift", "max_tilt: 4, tilt_step: 4"), "highest tilt of 256");
  expectConfigureFailure(configOf("orb", "crop_margin: 10"), "crop_margin: 10 px is below edge_threshold 31");
  expectConfigureFailure(configOf("orb", "levels: 20, scale_factor: 4"), "levels: 20 levels of scale_factor 4");
}

}  // namespace
}  // namespace aom::test
