// The registration plugins (icp_color_point_to_plane, colored_icp, pcl_icp,
// pcl_gicp) against the simulated milk box's ground truth. Each plugin is
// built through the host from a one-line config, as a run builds it. The
// true motion between frames a (target) and b (source) is
// T_W_O(a) * T_W_O(b)^-1. Error figures are printed as "[ registration ]".
#include <algorithm>
#include <chrono>
#include <cmath>
#include <iomanip>
#include <iostream>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>

#include <aom/registration.hpp>

#include "perception_support.hpp"
#include "plugin_host.hpp"

namespace aom::test {
namespace {
std::string configFor(const std::string& plugin, const std::string& extra = "") {
  return "registration: {plugin: " + plugin + (extra.empty() ? "" : ", " + extra) + "}\n";
}

const std::vector<std::string> kPlugins = {"icp_color_point_to_plane", "colored_icp", "pcl_icp", "pcl_gicp"};

/// The adapters get a 4 mm voxel grid: PCL on the full 15 k-point clouds
/// takes seconds per pair and is no more accurate.
std::string perturbationConfig(const std::string& plugin) {
  if (plugin == "pcl_icp") return configFor(plugin, "voxel_size: 0.004, max_iterations: 100");
  if (plugin == "pcl_gicp")  // PCL's default epsilons stop GICP after 5 iterations, 1.4 deg short
    return configFor(plugin, "voxel_size: 0.004, rotation_epsilon: 1e-4, transformation_epsilon: 1e-5");
  return configFor(plugin);
}

/// A push sequence of the milk box with Kinect noise, simulated once.
const std::vector<TruthFrame>& loopFrames() {
  static const std::vector<TruthFrame> frames = rotationLoop(34);
  return frames;
}

Pose3 trueMotion(const TruthFrame& target, const TruthFrame& source) { return target.T_W_O * source.T_W_O.inverse(); }

/// `truth` moved by `degrees` about a tilted axis and `metres` along a diagonal.
Pose3 perturbed(const Pose3& truth, double degrees, double metres) {
  Pose3 delta = Pose3::Identity();
  delta.linear() = Eigen::AngleAxisd(degrees * M_PI / 180.0, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  delta.translation() = metres * Eigen::Vector3d(1, -1, 1).normalized();
  // About the object's centre, so that the rotation does not add translation.
  const Eigen::Vector3d c = truth.translation();
  Pose3 about = Pose3::Identity();
  about.translation() = c - delta.linear() * c;
  return about * delta * truth;
}

double median(std::vector<double> values) {
  std::sort(values.begin(), values.end());
  const std::size_t n = values.size();
  return n == 0 ? std::numeric_limits<double>::quiet_NaN()
                : (n % 2 ? values[n / 2] : 0.5 * (values[n / 2 - 1] + values[n / 2]));
}

bool positiveSemiDefinite(const Matrix6d& information) {
  const Eigen::SelfAdjointEigenSolver<Matrix6d> solver(information);
  return solver.eigenvalues()(0) >= -1e-9 * (1.0 + std::abs(solver.eigenvalues()(5)));
}

bool symmetric(const Matrix6d& information) {
  return (information - information.transpose()).cwiseAbs().maxCoeff() <=
         1e-9 * (1.0 + information.cwiseAbs().maxCoeff());
}

/// A 20 x 20 cm textured plane on the table (z = 0), 2 mm grid, mild noise.
PointCloud flatPlane() {
  PointCloud cloud;
  for (int i = 0; i < 100; ++i)
    for (int j = 0; j < 100; ++j) {
      const float noise = 0.0005f * std::sin(float(37 * i + 11 * j));
      cloud.xyz.emplace_back(0.002f * i, 0.002f * j, noise);
      const std::uint8_t shade = std::uint8_t((i / 10 + j / 10) % 2 ? 200 : 60);
      cloud.rgb.push_back({shade, std::uint8_t(255 - shade), 128});
    }
  return cloud;
}

void expectFiniteRigid(const RegistrationResult& r) {
  EXPECT_TRUE(r.T_target_source.matrix().allFinite());
  EXPECT_TRUE(isRigid(r.T_target_source, 1e-6));
  EXPECT_TRUE(r.information.allFinite());
  EXPECT_TRUE(std::isfinite(r.inlier_rmse));
}

// --- the method's ICP on a whole push loop --------------------------------

struct LoopErrors {
  std::vector<double> rotation_deg, translation_m, milliseconds;
  int not_converged = 0, iterations = 0;
};

/// Every consecutive pair of the loop, source b = i + 1 onto target a = i.
LoopErrors alignLoop(Registration& registration, bool identity_guess) {
  const auto& frames = loopFrames();
  LoopErrors errors;
  for (std::size_t i = 0; i + 1 < frames.size(); ++i) {
    const Pose3 truth = trueMotion(frames[i], frames[i + 1]);
    const Pose3 guess = identity_guess ? Pose3::Identity() : perturbed(truth, 5.0, 0.0);
    const auto start = std::chrono::steady_clock::now();
    const RegistrationResult r = registration.align(frames[i + 1].object_W, frames[i].object_W, guess);
    errors.milliseconds.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count());
    errors.rotation_deg.push_back(rotationErrorDeg(r.T_target_source, truth));
    errors.translation_m.push_back(translationError(r.T_target_source, truth));
    if (!r.converged) ++errors.not_converged;
    errors.iterations += r.iterations;
  }
  return errors;
}

void printLoop(const std::string& label, const LoopErrors& e) {
  std::cout << "[ registration ] icp_color_point_to_plane, " << label << ", " << e.rotation_deg.size()
            << " pairs: rotation error median " << std::fixed << std::setprecision(3) << median(e.rotation_deg)
            << " deg (max " << *std::max_element(e.rotation_deg.begin(), e.rotation_deg.end())
            << "), translation median " << 1000.0 * median(e.translation_m) << " mm (max "
            << 1000.0 * *std::max_element(e.translation_m.begin(), e.translation_m.end()) << "), time median "
            << median(e.milliseconds) << " ms, not converged " << e.not_converged << "\n";
}

TEST(IcpColorPointToPlane, RotationLoopFromIdentityGuessIsWithinHalfADegreeAndTwoMillimetres) {
  ASSERT_GE(loopFrames().size(), 30u);
  PluginHost host(configFor("icp_color_point_to_plane"));
  const LoopErrors e = alignLoop(host.get<Registration>(), true);
  printLoop("identity guess", e);
  EXPECT_LE(median(e.rotation_deg), 0.5);
  EXPECT_LE(median(e.translation_m), 0.002);
}

TEST(IcpColorPointToPlane, RotationLoopFromAGuessFiveDegreesOffIsWithinHalfADegreeAndTwoMillimetres) {
  PluginHost host(configFor("icp_color_point_to_plane"));
  const LoopErrors e = alignLoop(host.get<Registration>(), false);
  printLoop("guess 5 deg from truth", e);
  EXPECT_LE(median(e.rotation_deg), 0.5);
  EXPECT_LE(median(e.translation_m), 0.002);
  // Colour-guided pairs jitter by ~1e-4 rad per update: a pair may reach the
  // iteration cap above the tolerance although it is as accurate as the rest.
  EXPECT_LE(e.not_converged, 2);
}

// Colour-guided pairs keep a motion only colour holds creeping by about their
// own resolution; update_sigma_tolerance ends a level once an update is a
// small share of the pose's own uncertainty. Without it the same pairs end
// later or at the iteration cap, no more accurate.
TEST(IcpColorPointToPlane, UpdatesBelowTheirUncertaintyEndALevelWithoutLosingAccuracy) {
  PluginHost with(configFor("icp_color_point_to_plane"));
  PluginHost without(configFor("icp_color_point_to_plane", "update_sigma_tolerance: 0"));
  const LoopErrors e = alignLoop(with.get<Registration>(), false);
  const LoopErrors e0 = alignLoop(without.get<Registration>(), false);
  printLoop("guess 5 deg from truth", e);
  printLoop("guess 5 deg from truth, update_sigma_tolerance 0", e0);
  std::cout << "[ registration ] iterations " << e.iterations << " against " << e0.iterations << "\n";
  EXPECT_LT(e.iterations, e0.iterations);
  EXPECT_LE(e.not_converged, e0.not_converged);
  EXPECT_LE(median(e.rotation_deg), median(e0.rotation_deg) + 0.05);
  EXPECT_LE(median(e.translation_m), median(e0.translation_m) + 0.0003);
}

TEST(IcpColorPointToPlane, LevelListsOfDifferentLengthsAreRefusedByName) {
  try {
    PluginHost host(configFor("icp_color_point_to_plane", "voxel_sizes: [0.01, 0.005], max_iterations: [10]"));
    FAIL() << "a config with two voxel sizes and one iteration count was accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("max_correspondence_distances"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("same length"), std::string::npos) << e.what();
  }
}

TEST(IcpColorPointToPlane, VoxelSizesGrowingTowardsTheFineLevelAreRefused) {
  EXPECT_THROW(PluginHost(configFor("icp_color_point_to_plane", "voxel_sizes: [0.003, 0.006, 0.012]")), Error);
}

// --- every plugin -----------------------------------------------------------

class RegistrationPlugin : public ::testing::TestWithParam<std::string> {};

TEST_P(RegistrationPlugin, RecoversATenDegreeTwoCentimetrePerturbation) {
  PluginHost host(perturbationConfig(GetParam()));
  const auto& frames = loopFrames();
  const Pose3 truth = trueMotion(frames[3], frames[4]);
  const RegistrationResult r = host.get<Registration>().align(frames[4].object_W, frames[3].object_W, perturbed(truth, 10.0, 0.02));
  const double rotation = rotationErrorDeg(r.T_target_source, truth), translation = translationError(r.T_target_source, truth);
  std::cout << "[ registration ] " << GetParam() << ", 10 deg / 2 cm perturbation: rotation error " << std::fixed
            << std::setprecision(3) << rotation << " deg, translation " << 1000.0 * translation << " mm, fitness "
            << r.fitness << ", rmse " << 1000.0 * r.inlier_rmse << " mm, " << r.iterations << " iterations\n";
  EXPECT_TRUE(r.converged);
  EXPECT_LE(rotation, 1.0);
  EXPECT_LE(translation, 0.004);
  EXPECT_GT(r.fitness, 0.5);
  EXPECT_FALSE(r.correspondences.empty());
}

TEST_P(RegistrationPlugin, InformationIsSymmetricPositiveSemiDefinite) {
  PluginHost host(perturbationConfig(GetParam()));
  const auto& frames = loopFrames();
  const RegistrationResult r =
      host.get<Registration>().align(frames[1].object_W, frames[0].object_W, trueMotion(frames[0], frames[1]));
  EXPECT_TRUE(symmetric(r.information));
  EXPECT_TRUE(positiveSemiDefinite(r.information));
  EXPECT_GT(r.information.trace(), 0.0);
}

TEST_P(RegistrationPlugin, CorrespondencesPairNearbyPointsOfTheCallersClouds) {
  PluginHost host(perturbationConfig(GetParam()));
  const auto& frames = loopFrames();
  const PointCloud &source = frames[1].object_W, &target = frames[0].object_W;
  const RegistrationResult r = host.get<Registration>().align(source, target, trueMotion(frames[0], frames[1]));
  ASSERT_FALSE(r.correspondences.empty());
  std::vector<double> distances;
  for (const Correspondence& c : r.correspondences) {
    const Eigen::Vector3d q = r.T_target_source * source.xyz[std::size_t(c.source)].cast<double>();
    distances.push_back((q - target.xyz[std::size_t(c.target)].cast<double>()).norm());
    EXPECT_GT(c.weight, 0.0f);
    EXPECT_LE(c.weight, 1.0f);
  }
  EXPECT_LE(median(distances), 0.004);
}

TEST_P(RegistrationPlugin, AFlatPlaneAloneIsFlaggedAndFinite) {
  PluginHost host(configFor(GetParam()));
  const PointCloud plane = flatPlane();
  PointCloud shifted = plane;
  for (auto& p : shifted.xyz) p += Eigen::Vector3f(0.01f, 0.005f, 0.0f);
  RegistrationResult r;
  ASSERT_NO_THROW(r = host.get<Registration>().align(shifted, plane, Pose3::Identity()));
  EXPECT_FALSE(r.converged);
  expectFiniteRigid(r);
}

TEST_P(RegistrationPlugin, CloudsOfNaNOnlyAreFlaggedAndFinite) {
  PluginHost host(configFor(GetParam()));
  PointCloud nan_cloud;
  nan_cloud.xyz.assign(500, Eigen::Vector3f::Constant(std::numeric_limits<float>::quiet_NaN()));
  const PointCloud& real = loopFrames()[0].object_W;
  using Pair = std::pair<const PointCloud*, const PointCloud*>;
  for (const auto& [source, target] : {Pair{&nan_cloud, &real}, Pair{&real, &nan_cloud}}) {
    RegistrationResult r;
    ASSERT_NO_THROW(r = host.get<Registration>().align(*source, *target, Pose3::Identity()));
    EXPECT_FALSE(r.converged);
    EXPECT_EQ(r.fitness, 0.0);
    expectFiniteRigid(r);
  }
}

TEST_P(RegistrationPlugin, NaNPointsAmongRealOnesAreSkipped) {
  PluginHost host(perturbationConfig(GetParam()));
  const auto& frames = loopFrames();
  PointCloud source = frames[1].object_W;
  for (std::size_t i = 0; i < source.size(); i += 5) source.xyz[i] = Eigen::Vector3f::Constant(std::nanf(""));
  const Pose3 truth = trueMotion(frames[0], frames[1]);
  const RegistrationResult r = host.get<Registration>().align(source, frames[0].object_W, perturbed(truth, 3.0, 0.005));
  expectFiniteRigid(r);
  EXPECT_LE(rotationErrorDeg(r.T_target_source, truth), 1.0);
  for (const Correspondence& c : r.correspondences) ASSERT_TRUE(source.xyz[std::size_t(c.source)].allFinite());
}

TEST_P(RegistrationPlugin, AHandfulOfPointsIsFlaggedAndFinite) {
  PluginHost host(configFor(GetParam()));
  PointCloud few;
  for (int i = 0; i < 5; ++i) few.xyz.emplace_back(0.01f * i, 0.02f * (i % 2), 0.03f);
  RegistrationResult r;
  ASSERT_NO_THROW(r = host.get<Registration>().align(few, few, Pose3::Identity()));
  EXPECT_FALSE(r.converged);
  expectFiniteRigid(r);
}

TEST_P(RegistrationPlugin, AnEmptyCloudIsRefusedByTheKindContract) {
  PluginHost host(configFor(GetParam()));
  EXPECT_THROW(host.get<Registration>().align(PointCloud{}, loopFrames()[0].object_W, Pose3::Identity()), InvalidInputError);
}

TEST_P(RegistrationPlugin, TheSameInputGivesTheSameResult) {
  PluginHost first(perturbationConfig(GetParam())), second(perturbationConfig(GetParam()));
  const auto& frames = loopFrames();
  const Pose3 guess = perturbed(trueMotion(frames[5], frames[6]), 4.0, 0.01);
  const RegistrationResult a = first.get<Registration>().align(frames[6].object_W, frames[5].object_W, guess);
  const RegistrationResult b = second.get<Registration>().align(frames[6].object_W, frames[5].object_W, guess);
  const RegistrationResult c = first.get<Registration>().align(frames[6].object_W, frames[5].object_W, guess);
  for (const RegistrationResult* other : {&b, &c}) {
    EXPECT_TRUE(a.T_target_source.matrix() == other->T_target_source.matrix());
    EXPECT_EQ(a.fitness, other->fitness);
    ASSERT_EQ(a.correspondences.size(), other->correspondences.size());
    for (std::size_t i = 0; i < a.correspondences.size(); ++i) {
      EXPECT_EQ(a.correspondences[i].source, other->correspondences[i].source);
      EXPECT_EQ(a.correspondences[i].target, other->correspondences[i].target);
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Plugins, RegistrationPlugin, ::testing::ValuesIn(kPlugins),
                         [](const ::testing::TestParamInfo<std::string>& info) { return info.param; });

}  // namespace
}  // namespace aom::test
