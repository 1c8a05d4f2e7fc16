// Contracts of the world, camera, segmenter and features kinds.
#include <gtest/gtest.h>

#include "aom/core/ground_truth_access.hpp"
#include "conformance_support.hpp"

namespace aom::conformance {
namespace {

class WorldConformance : public PluginSuite {};

TEST_P(WorldConformance, TimeAdvancesByWhatIsAskedAndNegativeStepsAreRefused) {
  Host host(GetParam());
  World& world = host.get<World>();
  const double start = world.time();
  world.advance(0.25);
  world.advance(0.25);
  EXPECT_NEAR(world.time() - start, 0.5, 1e-9);
  EXPECT_THROW(world.advance(-1.0), InvalidInputError);
}

TEST_P(WorldConformance, GroundTruthWhenPresentIsRigidAndItsMeshIndexesItsVertices) {
  Host host(GetParam());
  const GroundTruth* truth = GroundTruthAccess::of(host.get<World>());
  if (truth == nullptr) GTEST_SKIP() << "this world has no ground truth";
  EXPECT_TRUE(isRigid(truth->objectPose()));
  const TriangleMesh mesh = truth->objectMesh();
  EXPECT_FALSE(mesh.faces.empty());
  for (const auto& face : mesh.faces)
    for (const int index : face) EXPECT_LT(std::size_t(index), mesh.vertices.size());
}

INSTANTIATE_TEST_SUITE_P(Found, WorldConformance, ::testing::ValuesIn(pluginsOfKind("world")), nameOf);

class CameraConformance : public PluginSuite {};

TEST_P(CameraConformance, FramesMatchTheIntrinsicsAndAreNumberedInOrder) {
  Host host(GetParam());
  Camera& camera = host.get<Camera>();
  const Intrinsics K = camera.intrinsics();
  for (std::uint64_t i = 0; i < 2; ++i) {
    const RgbdFrame frame = camera.capture();
    EXPECT_EQ(frame.index, i);
    EXPECT_EQ(frame.intrinsics.width, K.width);
    EXPECT_EQ(frame.intrinsics.height, K.height);
    EXPECT_EQ(frame.depth.size(), K.pixelCount());
    EXPECT_TRUE(isRigid(frame.T_W_C));
    for (const float depth : frame.depth) ASSERT_TRUE(std::isnan(depth) || depth > 0.0f) << depth;
  }
}

INSTANTIATE_TEST_SUITE_P(Found, CameraConformance, ::testing::ValuesIn(pluginsOfKind("camera")), nameOf);

class SegmenterConformance : public PluginSuite {};

TEST_P(SegmenterConformance, FindsTheBoxAndItsPointsLieInItsMask) {
  Host host(GetParam());
  const ReferenceScene& scene = referenceScene();
  const Segmentation result = host.get<Segmenter>().segment(scene.frame);
  ASSERT_TRUE(result.found) << result.reason;
  ASSERT_FALSE(result.object_W.empty());
  for (std::size_t i = 0; i < result.object_W.size(); ++i) {
    // Every object point lies within the box, 5 mm tolerance.
    const Eigen::Vector3f p = result.object_W.xyz[i];
    ASSERT_LE(std::abs(p.x()), 0.064f + 0.005f);
    ASSERT_LE(std::abs(p.y()), 0.1285f + 0.005f);
    ASSERT_LE(p.z(), 0.119f + 0.005f);
    if (result.object_W.hasPixels()) {
      ASSERT_EQ(result.mask.data[std::size_t(result.object_W.pixel[i])], 1);
    }
  }
}

TEST_P(SegmenterConformance, AnEmptyFrameIsAnObjectLostResultNotAnException) {
  Host host(GetParam());
  RgbdFrame empty = referenceScene().frame;
  std::fill(empty.depth.begin(), empty.depth.end(), std::numeric_limits<float>::quiet_NaN());
  const Segmentation result = host.get<Segmenter>().segment(empty);
  EXPECT_FALSE(result.found);
  EXPECT_FALSE(result.reason.empty());
}

INSTANTIATE_TEST_SUITE_P(Found, SegmenterConformance, ::testing::ValuesIn(pluginsOfKind("segmenter")), nameOf);

class FeaturesConformance : public PluginSuite {};

TEST_P(FeaturesConformance, IdenticalFramesGiveIdentityOrTheFlaggedFallback) {
  Host host(GetParam());
  const ReferenceScene& scene = referenceScene();
  const InitialGuess guess = host.get<Features>().estimate(scene.frame, scene.mask, scene.frame, scene.mask);
  EXPECT_LE(guess.inliers, guess.matches);
  const Eigen::AngleAxisd rotation(guess.T_previous_current.linear());
  EXPECT_LT(rotation.angle(), 1e-3);
  EXPECT_LT(guess.T_previous_current.translation().norm(), 1e-3);
}

INSTANTIATE_TEST_SUITE_P(Found, FeaturesConformance, ::testing::ValuesIn(pluginsOfKind("features")), nameOf);

}  // namespace
}  // namespace aom::conformance
