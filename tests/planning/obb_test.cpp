// computeObb against analytic answers: points sampled on an exact box of
// 128 x 257 x 119 mm at a known yaw and position, a cylinder, and the inputs
// the contract refuses (empty, NaN only, too few points, flat, unknown method).
#include <cmath>
#include <limits>
#include <string>

#include <gtest/gtest.h>

#include <aom/errors.hpp>

#include "aom/planning/obb.hpp"

namespace aom::planning {
namespace {

constexpr double kDeg = M_PI / 180.0;
const Eigen::Vector3d kBox(0.128, 0.257, 0.119);

/// Points on the six faces of a box of `extents` (grid of about `step`),
/// turned by `yaw` about W z and standing on the table at (x, y).
PointCloud sampleBox(const Eigen::Vector3d& extents, double yaw, const Eigen::Vector2d& xy, double step = 0.004) {
  PointCloud cloud;
  const Pose3 T_W_B = Eigen::Translation3d(xy.x(), xy.y(), extents.z() / 2) *
                      Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ());
  for (int axis = 0; axis < 3; ++axis)
    for (double sign : {-1.0, 1.0}) {
      const int u = (axis + 1) % 3, v = (axis + 2) % 3;
      const int nu = int(std::ceil(extents[u] / step)), nv = int(std::ceil(extents[v] / step));
      for (int i = 0; i <= nu; ++i)
        for (int j = 0; j <= nv; ++j) {
          Eigen::Vector3d p;
          p[axis] = sign * extents[axis] / 2;
          p[u] = (double(i) / nu - 0.5) * extents[u];
          p[v] = (double(j) / nv - 0.5) * extents[v];
          cloud.xyz.push_back((T_W_B * p).cast<float>());
        }
    }
  return cloud;
}

/// Side and lids of an upright cylinder centred at (x, y) on the table.
PointCloud sampleCylinder(double radius, double height, const Eigen::Vector2d& xy) {
  PointCloud cloud;
  for (int k = 0; k < 360; ++k) {
    const double a = k * kDeg;
    for (int j = 0; j <= 50; ++j)
      cloud.xyz.emplace_back(float(xy.x() + radius * std::cos(a)), float(xy.y() + radius * std::sin(a)),
                             float(height * j / 50));
  }
  return cloud;
}

/// Difference of two yaws modulo the box's 180° symmetry, in degrees.
double yawErrorDeg(double a, double b) {
  double d = std::fmod(std::abs(a - b), M_PI);
  return std::min(d, M_PI - d) / kDeg;
}

void expectBox(const Obb& obb, double yaw, const Eigen::Vector2d& xy, double yaw_tolerance_deg = 0.5) {
  EXPECT_NEAR(obb.extents.x(), kBox.x(), 0.001);
  EXPECT_NEAR(obb.extents.y(), kBox.y(), 0.001);
  EXPECT_NEAR(obb.extents.z(), kBox.z(), 0.001);
  const Eigen::Vector3d x = obb.T_W_B.linear().col(0), z = obb.T_W_B.linear().col(2);
  EXPECT_LT(yawErrorDeg(std::atan2(x.y(), x.x()), yaw), yaw_tolerance_deg);
  EXPECT_GE(x.x(), 0.0) << "x points to +x of W within ±90°";
  EXPECT_GT(z.z(), std::cos(0.5 * kDeg)) << "z is (nearly) W z";
  EXPECT_TRUE(isRigid(obb.T_W_B, 1e-6));
  EXPECT_LT((obb.T_W_B.translation() - Eigen::Vector3d(xy.x(), xy.y(), kBox.z() / 2)).norm(), 0.001);
}

TEST(Obb, UprightFindsAnExactBoxAtKnownYawsAndPositions) {
  for (double yaw_deg : {0.0, 17.0, 30.0, 63.0, 90.0, 120.0, 151.0}) {
    SCOPED_TRACE("yaw " + std::to_string(yaw_deg));
    const Eigen::Vector2d xy(0.12, -0.07);
    expectBox(computeObb(sampleBox(kBox, yaw_deg * kDeg, xy)), yaw_deg * kDeg, xy);
  }
}

TEST(Obb, UprightXIsTheShorterSideAndPointsToPlusX) {
  // At 120° the box's short side points to (-0.5, 0.87): the box must flip it to (0.5, -0.87).
  const Obb obb = computeObb(sampleBox(kBox, 120 * kDeg, {0, 0}));
  const Eigen::Vector3d x = obb.T_W_B.linear().col(0);
  EXPECT_NEAR(x.x(), 0.5, 1e-3);
  EXPECT_NEAR(x.y(), -std::sqrt(3.0) / 2, 1e-3);
  EXPECT_LT(obb.extents.x(), obb.extents.y());
  EXPECT_NEAR(obb.T_W_B.linear().col(1).dot(obb.T_W_B.linear().col(2).cross(x)), 1.0, 1e-9) << "y = z x x";
}

TEST(Obb, Full3dFindsTheSameBoxInTheSameConventions) {
  for (double yaw_deg : {0.0, 30.0, 120.0}) {
    SCOPED_TRACE("yaw " + std::to_string(yaw_deg));
    const Eigen::Vector2d xy(-0.05, 0.2);
    ObbOptions options;
    options.method = "full_3d";
    expectBox(computeObb(sampleBox(kBox, yaw_deg * kDeg, xy), options), yaw_deg * kDeg, xy);
  }
}

TEST(Obb, Full3dIsDeterministic) {
  ObbOptions options;
  options.method = "full_3d";
  const PointCloud cloud = sampleBox(kBox, 40 * kDeg, {0.1, 0.1});
  const Obb a = computeObb(cloud, options), b = computeObb(cloud, options);
  EXPECT_EQ(a.extents, b.extents);
  EXPECT_TRUE(a.T_W_B.isApprox(b.T_W_B, 0.0));
}

TEST(Obb, NanPointsAreSkipped) {
  PointCloud cloud = sampleBox(kBox, 30 * kDeg, {0.0, 0.0});
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (int i = 0; i < 100; ++i) cloud.xyz.insert(cloud.xyz.begin() + 7 * i, Eigen::Vector3f(nan, 0.f, nan));
  expectBox(computeObb(cloud), 30 * kDeg, {0.0, 0.0});
}

TEST(Obb, ACylinderHasASquareFootprintOfItsDiameter) {
  // The soup can: radius 33 mm, height 102 mm.
  const Obb obb = computeObb(sampleCylinder(0.033, 0.102, {0.05, 0.02}));
  EXPECT_NEAR(obb.extents.x(), 0.066, 0.001);
  EXPECT_NEAR(obb.extents.y(), 0.066, 0.001);
  EXPECT_NEAR(obb.extents.z(), 0.102, 1e-6);
  EXPECT_LT((obb.T_W_B.translation() - Eigen::Vector3d(0.05, 0.02, 0.051)).norm(), 0.001);
  EXPECT_GE(obb.T_W_B.linear()(0, 0), 0.0);
}

/// The message of the InvalidInputError `body` throws ("" when it throws none).
template <class Body>
std::string refusal(Body&& body) {
  try {
    body();
  } catch (const InvalidInputError& e) {
    return e.what();
  }
  return "";
}

TEST(Obb, AnEmptyModelIsRefusedByName) {
  const std::string message = refusal([] { computeObb(PointCloud{}); });
  EXPECT_NE(message.find("empty"), std::string::npos) << message;
}

TEST(Obb, NanOnlyAndTooFewPointsAreRefused) {
  PointCloud nan_only;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  nan_only.xyz.assign(50, Eigen::Vector3f(nan, nan, nan));
  std::string message = refusal([&] { computeObb(nan_only); });
  EXPECT_NE(message.find("0 finite points of 50"), std::string::npos) << message;
  PointCloud three;
  three.xyz = {{0, 0, 0}, {0.1f, 0, 0}, {0, 0.1f, 0.1f}};
  message = refusal([&] { computeObb(three); });
  EXPECT_NE(message.find("at least 4"), std::string::npos) << message;
}

TEST(Obb, AFlatPlaneIsADegenerateBoxNamingItsExtents) {
  PointCloud plane;
  for (int i = 0; i < 20; ++i)
    for (int j = 0; j < 20; ++j) plane.xyz.emplace_back(0.01f * i, 0.015f * j, 0.03f);
  for (const char* method : {"upright", "full_3d"}) {
    ObbOptions options;
    options.method = method;
    const std::string message = refusal([&] { computeObb(plane, options); });
    EXPECT_NE(message.find("degenerate"), std::string::npos) << message;
    EXPECT_NE(message.find("min_extent 0.002"), std::string::npos) << message;
    // The measured extents: the plane's own for upright; CGAL's 3-D box of a
    // flat set has zero volume at any in-plane angle, so only its zero height is exact.
    const std::string extents = std::string(method) == "upright" ? "box 0.19 x 0.285 x 0 m" : " x 0 m";
    EXPECT_NE(message.find(extents), std::string::npos) << message;
  }
}

TEST(Obb, PointsOnALineAreDegenerate) {
  PointCloud line;
  for (int i = 0; i < 20; ++i) line.xyz.emplace_back(0.01f * i, 0.0f, 0.002f * i);
  const std::string message = refusal([&] { computeObb(line); });
  EXPECT_NE(message.find("degenerate"), std::string::npos) << message;
}

TEST(Obb, AnUnknownMethodNamesTheAcceptedOnes) {
  ObbOptions options;
  options.method = "pca";
  const std::string message = refusal([&] { computeObb(sampleBox(kBox, 0, {0, 0}), options); });
  EXPECT_NE(message.find("'pca'"), std::string::npos) << message;
  EXPECT_NE(message.find("upright"), std::string::npos) << message;
  EXPECT_NE(message.find("full_3d"), std::string::npos) << message;
}

}  // namespace
}  // namespace aom::planning
