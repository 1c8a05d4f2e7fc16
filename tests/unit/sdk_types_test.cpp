// Analytic checks of the SDK's plain types and the host's per-instance seeds.
#include <gtest/gtest.h>

#include <aom/kinds.hpp>

#include "aom/core/instances.hpp"

using namespace aom;

TEST(Intrinsics, ProjectInvertsBackProject) {
  Intrinsics K;
  const Eigen::Vector3d p = K.backProject(100.25, 37.5, 1.7);
  EXPECT_DOUBLE_EQ(p.z(), 1.7);
  const Eigen::Vector2d uv = K.project(p);
  EXPECT_NEAR(uv.x(), 100.25, 1e-12);
  EXPECT_NEAR(uv.y(), 37.5, 1e-12);
  // The principal point looks straight ahead.
  EXPECT_TRUE(K.backProject(K.cx, K.cy, 2.0).isApprox(Eigen::Vector3d(0, 0, 2.0)));
}

TEST(Pose, RigidityCheckRejectsScaleAndReflection) {
  Pose3 pose = Pose3::Identity();
  pose.rotate(Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()));
  pose.translation() << 0.1, -0.2, 0.3;
  EXPECT_TRUE(isRigid(pose));
  Pose3 scaled = pose;
  scaled.linear() *= 1.01;
  EXPECT_FALSE(isRigid(scaled));
  Pose3 mirrored = Pose3::Identity();
  mirrored.linear()(0, 0) = -1;
  EXPECT_FALSE(isRigid(mirrored));
}

TEST(ObbSide, NamesNormalsAndTasks) {
  for (int i = 0; i < 6; ++i) {
    const auto side = static_cast<ObbSide>(i);
    EXPECT_EQ(parseObbSide(toString(side)), side);
    EXPECT_DOUBLE_EQ(sideNormal(side).norm(), 1.0);
  }
  EXPECT_TRUE(sideNormal(ObbSide::NegZ).isApprox(-Eigen::Vector3d::UnitZ()));
  EXPECT_FALSE(parseObbSide("+W").has_value());
  EXPECT_EQ((SupportTask{ObbSide::PosZ, ObbSide::PosZ}.name()), "+Z+Z");
}

TEST(PointCloud, ConsistencyRequiresMatchingChannels) {
  PointCloud cloud;
  cloud.xyz.resize(3);
  EXPECT_TRUE(cloud.consistent());
  cloud.rgb.resize(2);
  EXPECT_FALSE(cloud.consistent());
  cloud.rgb.resize(3);
  cloud.normals.resize(3);
  EXPECT_TRUE(cloud.consistent());
}

TEST(InstanceSeed, IsDeterministicAndDiffersPerInstanceAndRunSeed) {
  using aom::core::instanceSeed;
  EXPECT_EQ(instanceSeed(7, "camera"), instanceSeed(7, "camera"));
  EXPECT_NE(instanceSeed(7, "camera"), instanceSeed(7, "arm"));
  EXPECT_NE(instanceSeed(7, "camera"), instanceSeed(8, "camera"));
}
