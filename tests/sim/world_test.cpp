// The simulated world's own correctness: exact and noisy depth, texture,
// pushes and support changes checked against ground truth, determinism.
// Ground truth chooses actions here only; the pipeline never sees it.
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <regex>

#include <gtest/gtest.h>

#include "kinect_model.hpp"
#include "manipulation_plans.hpp"
#include "physics.hpp"
#include "sim_host.hpp"

namespace fs = std::filesystem;
using namespace aom;
using aom::test::SimHost;

namespace {

const std::string kWorld = "world: {plugin: mujoco_world, paper_sheets: 0}\n";
const std::string kArm = "arm: {plugin: sim_arm}\n";
// The floating gripper without the WAM's reach limits: the physics of a manoeuvre alone.
const std::string kFreeArm = "arm: {plugin: sim_arm, check_reach: false}\n";

/// The camera pixels that see the milk box face x = -0.064 (object frame), with their exact depth.
struct FacePixel {
  std::size_t index;
  double depth;
};
std::vector<FacePixel> boxFacePixels(const RgbdFrame& frame, const Pose3& T_W_O) {
  std::vector<FacePixel> pixels;
  const Pose3 T_O_C = T_W_O.inverse() * frame.T_W_C;
  const Eigen::Vector3d origin = T_O_C.translation();
  const Intrinsics& K = frame.intrinsics;
  for (int v = 0; v < K.height; ++v)
    for (int u = 0; u < K.width; ++u) {
      const Eigen::Vector3d ray_C = K.backProject(u, v, 1.0);  // z = 1: t along it is the depth
      const Eigen::Vector3d ray_O = T_O_C.linear() * ray_C;
      if (std::abs(ray_O.x()) < 1e-9) continue;
      const double t = (-0.064 - origin.x()) / ray_O.x();
      const Eigen::Vector3d p = origin + t * ray_O;
      if (t > 0 && std::abs(p.y()) < 0.1285 - 0.005 && std::abs(p.z()) < 0.0595 - 0.005)
        pixels.push_back({std::size_t(v) * K.width + u, t});
    }
  return pixels;
}

TEST(SimKinect, ExactDepthOnABoxFaceEqualsTheAnalyticPlane) {
  SimHost sim(kWorld + "camera: {plugin: sim_kinect_v1, noise: none}\n");
  const RgbdFrame frame = sim.camera().capture();
  const auto pixels = boxFacePixels(frame, sim.truth().objectPose());
  ASSERT_GT(pixels.size(), 5000u);
  double worst = 0.0;
  for (const auto& p : pixels) worst = std::max(worst, std::abs(frame.depth[p.index] - p.depth));
  EXPECT_LT(worst, 1e-4) << "worst depth error on the face, m";
}

/// Depth error statistics of a camera looking straight down at the bare table.
struct PlaneStats {
  double sigma = 0.0;
  double expected_sigma = 0.0;
  std::size_t off_step = 0, valid = 0;
};
PlaneStats fronto_parallel(double distance) {
  SimHost sim("world: {plugin: mujoco_world, paper_sheets: 0, object_start: [0.45, 0.25, 0]}\n"
              "camera: {plugin: sim_kinect_v1, look_at: [-0.2, -0.15, 0], elevation_deg: 89.99, distance: " +
              std::to_string(distance) + "}\n");
  const RgbdFrame frame = sim.camera().capture();
  sim::KinectNoise model;
  const double fb = model.disparity_focal_px * model.baseline_m;
  PlaneStats stats;
  double sum = 0, sum2 = 0;
  const Intrinsics& K = frame.intrinsics;
  for (int v = K.height / 2 - 60; v < K.height / 2 + 60; ++v)
    for (int u = K.width / 2 - 80; u < K.width / 2 + 80; ++u) {
      const float z = frame.depthAt(u, v);
      if (!std::isfinite(z)) continue;
      const double error = z - distance * std::sin(89.99 * M_PI / 180);
      sum += error, sum2 += error * error, ++stats.valid;
      const double steps = fb / z / model.disparity_step_px;
      if (std::abs(steps - std::round(steps)) > 1e-3) ++stats.off_step;
    }
  const double mean = sum / double(stats.valid);
  stats.sigma = std::sqrt(sum2 / double(stats.valid) - mean * mean);
  const double step = sim::quantisationStep(distance, model);
  stats.expected_sigma = std::sqrt(std::pow(sim::axialSigma(distance, 0.0), 2) + step * step / 12.0);
  return stats;
}

TEST(SimKinect, NoiseOnAFrontoParallelPlaneMatchesTheModelAndIsQuantised) {
  for (const double distance : {0.8, 1.5}) {
    const PlaneStats stats = fronto_parallel(distance);
    ASSERT_GT(stats.valid, 15000u) << distance;
    EXPECT_NEAR(stats.sigma, stats.expected_sigma, 0.15 * stats.expected_sigma) << "at " << distance << " m";
    EXPECT_EQ(stats.off_step, 0u) << "depths off the disparity steps at " << distance << " m";
    std::cout << "depth sigma at " << distance << " m: " << stats.sigma * 1000 << " mm (model "
              << stats.expected_sigma * 1000 << " mm)\n";
  }
}

TEST(SimKinect, TheMilkBoxIsTexturedAndThePaperSheetsAreVisible) {
  SimHost bare(kWorld + "camera: {plugin: sim_kinect_v1, noise: none}\n");
  const RgbdFrame frame = bare.camera().capture();
  const auto pixels = boxFacePixels(frame, bare.truth().objectPose());
  double mean[3] = {0, 0, 0}, var[3] = {0, 0, 0};
  for (const auto& p : pixels)
    for (int c = 0; c < 3; ++c) mean[c] += frame.rgb[3 * p.index + c] / double(pixels.size());
  for (const auto& p : pixels)
    for (int c = 0; c < 3; ++c) var[c] += std::pow(frame.rgb[3 * p.index + c] - mean[c], 2) / double(pixels.size());
  EXPECT_GT(mean[2], mean[0] + 20) << "the box is blue";
  EXPECT_GT(std::sqrt(var[0] + var[1] + var[2]), 25.0) << "the box face is textured, not flat";

  SimHost papered("world: {plugin: mujoco_world, paper_sheets: 6}\ncamera: {plugin: sim_kinect_v1, noise: none}\n");
  const RgbdFrame with_sheets = papered.camera().capture();
  std::size_t changed = 0;
  for (std::size_t i = 0; i < frame.rgb.size(); i += 3)
    if (std::abs(int(frame.rgb[i]) - int(with_sheets.rgb[i])) + std::abs(int(frame.rgb[i + 2]) - int(with_sheets.rgb[i + 2])) > 60)
      ++changed;
  EXPECT_GT(changed, frame.intrinsics.pixelCount() / 50) << "sheets cover > 2 % of the image";
}

/// A push on the long side face near one end, along the face's inward normal:
/// it turns the box about the table normal. Chosen from ground truth.
PushAction turningPush(const Pose3& T_W_O, int parity) {
  const double side = parity % 2 == 0 ? 1.0 : -1.0;
  const Eigen::Vector3d contact_O(-side * 0.064, side * 0.105, 0.0);
  PushAction push;
  push.contact_W = T_W_O * contact_O;
  push.contact_W.z() = 0.06;
  push.direction_W = T_W_O.linear() * Eigen::Vector3d(side, 0, 0);
  push.direction_W.z() = 0;
  push.direction_W.normalize();
  push.distance = 0.05;
  return push;
}

bool inImage(const RgbdFrame& frame, const Pose3& T_W_O) {
  for (int i = 0; i < 8; ++i) {
    const Eigen::Vector3d corner(i & 1 ? 0.064 : -0.064, i & 2 ? 0.1285 : -0.1285, i & 4 ? 0.0595 : -0.0595);
    const Eigen::Vector3d p_C = frame.T_W_C.inverse() * (T_W_O * corner);
    const Eigen::Vector2d uv = frame.intrinsics.project(p_C);
    if (p_C.z() <= 0 || uv.x() < 0 || uv.y() < 0 || uv.x() >= frame.intrinsics.width || uv.y() >= frame.intrinsics.height)
      return false;
  }
  return true;
}

TEST(SimArm, AnOffCentrePushTurnsTheBoxAndItStaysUpright) {
  SimHost sim(kWorld + kArm + "camera: {plugin: sim_kinect_v1, noise: none}\n");
  const Pose3 before = sim.truth().objectPose();
  const ActionResult result = sim.arm().push(turningPush(before, 0));
  ASSERT_TRUE(result.success) << result.message;
  const Pose3 after = sim.truth().objectPose();
  const double turned = std::remainder(aom::test::yawOf(after) - aom::test::yawOf(before), 2 * M_PI);
  EXPECT_GT(std::abs(turned), 2.0 * M_PI / 180) << "turned " << turned * 180 / M_PI << " deg";
  EXPECT_LT(aom::test::tiltOf(after), 3.0 * M_PI / 180);
}

TEST(SimArm, PushesTurnTheBoxThroughAFullTurnWithoutTippingOrLeavingTheImage) {
  SimHost sim(kWorld + kArm + "camera: {plugin: sim_kinect_v1, noise: none, width: 160, height: 120, fx: 131.25, fy: 131.25, cx: 79.5, cy: 59.5}\n");
  const RgbdFrame frame = sim.camera().capture();  // for the camera pose and intrinsics
  double total = 0.0, previous = aom::test::yawOf(sim.truth().objectPose());
  int pushes = 0;
  while (std::abs(total) < 2 * M_PI && pushes < 40) {
    const ActionResult result = sim.arm().push(turningPush(sim.truth().objectPose(), pushes));
    ++pushes;
    ASSERT_TRUE(result.success) << "push " << pushes << ": " << result.message;
    const Pose3 pose = sim.truth().objectPose();
    const double yaw = aom::test::yawOf(pose);
    total += std::remainder(yaw - previous, 2 * M_PI);
    previous = yaw;
    ASSERT_LT(aom::test::tiltOf(pose), 5.0 * M_PI / 180) << "tipped at push " << pushes;
    ASSERT_TRUE(inImage(frame, pose)) << "left the image at push " << pushes;
  }
  std::cout << "pushes for a full turn: " << pushes << " (turned " << total * 180 / M_PI << " deg)\n";
  EXPECT_GE(std::abs(total), 2 * M_PI);
  EXPECT_LE(pushes, 40);
}

Obb trueObb(const GroundTruth& truth) {
  Obb obb;
  obb.T_W_B = truth.objectPose();
  obb.extents = {0.128, 0.257, 0.119};
  return obb;
}

void expectSideDown(SimHost& sim, ObbSide approach, ObbSide support) {
  const Pose3 before = sim.truth().objectPose();
  const ActionResult result = sim.arm().changeSupport({{approach, support}, trueObb(sim.truth())});
  ASSERT_TRUE(result.success) << result.message;
  const Eigen::Vector3d down_W = sim.truth().objectPose().linear() * sideNormal(support);
  EXPECT_LT(std::acos(std::clamp(-down_W.z(), -1.0, 1.0)), 10.0 * M_PI / 180)
      << toString(support) << " does not face the table";
  EXPECT_TRUE(isRigid(result.intended_motion_W));
  (void)before;
}

TEST(SimArm, ChangeSupportPutsTheBoxOnItsFormerTop) {
  SimHost sim(kWorld + kFreeArm);
  expectSideDown(sim, ObbSide::PosZ, ObbSide::PosZ);
}

TEST(SimArm, ChangeSupportPutsTheBoxOnAnEnd) {
  SimHost sim(kWorld + kFreeArm);
  expectSideDown(sim, ObbSide::PosY, ObbSide::NegY);
}

TEST(SimArm, AnUnreachableActionFailsWithItsReasonAndLeavesTheWorldConsistent) {
  SimHost sim(kWorld + kArm);
  const Pose3 before = sim.truth().objectPose();
  PushAction far;
  far.contact_W = {0.0, 2.5, 0.05};
  far.direction_W = Eigen::Vector3d::UnitX();
  const ActionResult result = sim.arm().push(far);
  EXPECT_FALSE(result.success);
  EXPECT_EQ(result.message.rfind("unreachable: ", 0), 0u) << result.message;
  EXPECT_LT((sim.truth().objectPose().translation() - before.translation()).norm(), 1e-4) << "nothing moved";

  const ActionResult wide = sim.arm().changeSupport({{ObbSide::PosX, ObbSide::NegX}, trueObb(sim.truth())});
  EXPECT_FALSE(wide.success);
  EXPECT_NE(wide.message.find("wide across the fingers"), std::string::npos) << wide.message;
}

TEST(SimWorld, SameSeedGivesTheSameTrajectoryBitForBit) {
  const std::string yaml = "seed: 3\n" + kWorld + kArm + "camera: {plugin: sim_kinect_v1, width: 64, height: 48, fx: 52.5, fy: 52.5, cx: 31.5, cy: 23.5}\n";
  std::vector<Eigen::Matrix4d> trajectories[2];
  std::vector<float> depths[2];
  for (int run = 0; run < 2; ++run) {
    SimHost sim(yaml);
    for (int i = 0; i < 2; ++i) {
      sim.arm().push(turningPush(sim.truth().objectPose(), i));
      trajectories[run].push_back(sim.truth().objectPose().matrix());
    }
    depths[run] = sim.camera().capture().depth;
  }
  for (std::size_t i = 0; i < trajectories[0].size(); ++i)
    EXPECT_EQ(std::memcmp(trajectories[0][i].data(), trajectories[1][i].data(), sizeof(Eigen::Matrix4d)), 0) << i;
  EXPECT_EQ(std::memcmp(depths[0].data(), depths[1].data(), depths[0].size() * sizeof(float)), 0);
}

std::string sharedData() {
  if (const char* env = std::getenv("AOM_SHARED_DATA")) return env;
  return std::string(AOM_SOURCE_DIR) + "/../shared/data";
}

class YcbModel : public ::testing::TestWithParam<std::string> {};

TEST_P(YcbModel, LoadsSettlesAndStandsStill) {
  const std::string mesh = sharedData() + "/ycb/" + GetParam() + "/textured.obj";
  if (!fs::exists(mesh)) GTEST_SKIP() << "../shared/data absent (" << mesh << "): set AOM_SHARED_DATA to run this test";
  SimHost sim("world: {plugin: mujoco_world, object: 'mesh:" + mesh + "'}\ncamera: {plugin: sim_kinect_v1, noise: none}\n");
  const Pose3 pose = sim.truth().objectPose();
  // On the table, not in it: its lowest point within MuJoCo's soft-contact depth of the top (hulls of
  // scanned vertices rest 1.0-1.6 mm deep, boxes and cylinders 0.1-0.2 mm).
  double lowest = 1.0;
  for (const auto& v : sim.truth().objectMesh().vertices) lowest = std::min(lowest, (pose * v.cast<double>()).z());
  EXPECT_GT(lowest, -0.0025);
  EXPECT_LT(lowest, 0.002);
  sim.world().advance(1.0);
  const Pose3 later = sim.truth().objectPose();
  EXPECT_LT((later.translation() - pose.translation()).norm(), 1e-3) << "still moving after settling";
  EXPECT_LT(Eigen::AngleAxisd(later.linear() * pose.linear().transpose()).angle(), 0.01) << "still turning";
  // Textured in the image: the object's pixels are not one flat colour.
  const RgbdFrame frame = sim.camera().capture();
  double sum = 0, sum2 = 0, n = 0;
  for (std::size_t i = 0; i < frame.depth.size(); ++i) {
    const Eigen::Vector3d p = frame.T_W_C * frame.intrinsics.backProject(double(i % frame.intrinsics.width),
                                                                           double(i / frame.intrinsics.width), frame.depth[i]);
    if (!std::isfinite(frame.depth[i]) || p.z() < 0.01) continue;
    sum += frame.rgb[3 * i], sum2 += double(frame.rgb[3 * i]) * frame.rgb[3 * i], ++n;
  }
  ASSERT_GT(n, 1000) << "the object is in view";
  EXPECT_GT(std::sqrt(sum2 / n - (sum / n) * (sum / n)), 10.0);
}

INSTANTIATE_TEST_SUITE_P(SharedData, YcbModel,
                         ::testing::Values("cracker_box", "sugar_box", "tomato_soup_can", "mustard_bottle"));

/// The object's bounds in its own frame, from the true mesh.
Eigen::AlignedBox3d meshBounds(const GroundTruth& truth) {
  Eigen::AlignedBox3d box;
  for (const auto& v : truth.objectMesh().vertices) box.extend(v.cast<double>());
  return box;
}

/// What the push planner does on a box, from ground truth: into the side (of
/// the object's x and y sides) that faces most against `want`, along its
/// inward normal, `inset` from the end that turns the object positively, at
/// `height`.
PushAction facePush(const GroundTruth& truth, const Eigen::Vector3d& want, double inset, double height) {
  const Pose3 T = truth.objectPose();
  const Eigen::AlignedBox3d box = meshBounds(truth);
  double best = 2.0;
  PushAction push;
  for (int axis = 0; axis < 2; ++axis)
    for (const double sign : {1.0, -1.0}) {
      Eigen::Vector3d n = sign * T.linear().col(axis);
      n.z() = 0;
      n.normalize();
      if (n.dot(want) >= best) continue;
      best = n.dot(want);
      const Eigen::Vector3d centre = T * box.center();
      const Eigen::Vector3d along(n.y(), -n.x(), 0.0);  // turning positively when pushed at +along
      const double depth = box.sizes()[axis] / 2, half = box.sizes()[1 - axis] / 2;
      push.contact_W = centre + n * depth + along * (half - inset);
      push.contact_W.z() = height;
      push.direction_W = -n;
    }
  push.distance = 0.05;
  return push;
}

// The YCB cracker box stands 213 mm tall on its 72 mm side. With the closing
// axis along the push the palm overhung the pushed face by ~8 cm at ~0.13 m and
// tipped it at the first push; untilted, the palm still leads the fingers by
// 1 cm (tipped after a few); and on the 18-vertex YCB convex parts, whose bottom
// bulges 4.7 mm below the scan, it rocked over within three pushes.
TEST(SimArm, FacePushesTurnTheTallCrackerBoxWithoutTippingIt) {
  const std::string mesh = sharedData() + "/ycb/cracker_box/textured.obj";
  if (!fs::exists(mesh)) GTEST_SKIP() << "../shared/data absent (" << mesh << "): set AOM_SHARED_DATA to run this test";
  SimHost sim("world: {plugin: mujoco_world, paper_sheets: 0, mass: 0.411, object: 'mesh:" + mesh + "'}\n" + kFreeArm);
  double total = 0.0;
  for (int k = 0; k < 12; ++k) {
    const Pose3 before = sim.truth().objectPose();
    const Eigen::Vector3d want(k % 2 == 0 ? 1.0 : -1.0, 0.0, 0.0);  // alternate sides: the pushes form a couple
    const ActionResult result = sim.arm().push(facePush(sim.truth(), want, 0.02, 0.06));
    ASSERT_TRUE(result.success) << "push " << k + 1 << ": " << result.message;
    const Pose3 after = sim.truth().objectPose();
    total += std::remainder(aom::test::yawOf(after) - aom::test::yawOf(before), 2 * M_PI);
    const double tilt = std::acos(std::clamp(after.linear().col(2).dot(before.linear().col(2)), -1.0, 1.0));
    ASSERT_LT(tilt, 3.0 * M_PI / 180) << "tilted " << tilt * 180 / M_PI << " deg at push " << k + 1;
  }
  std::cout << "cracker box: 12 face pushes turned it " << total * 180 / M_PI << " deg\n";
  EXPECT_GT(std::abs(total), 45.0 * M_PI / 180);
}

/// A push on the spray bottle's round body from the +y side, 20 mm off the push
/// line through its axis, at 40 mm: the free-space move from the park pose
/// (x 0.15, y -0.55) to above it crosses over the bottle.
PushAction sprayBottlePush(const GroundTruth& truth) {
  // The axis is the centre of the foot (the origin is the bounds' centre, off-axis by the nozzle).
  Eigen::AlignedBox3d foot;
  const Eigen::AlignedBox3d box = meshBounds(truth);
  for (const auto& v : truth.objectMesh().vertices)
    if (v.z() < box.min().z() + 0.002) foot.extend(v.cast<double>());
  const Eigen::Vector3d axis_W = truth.objectPose() * foot.center();
  PushAction push;
  push.contact_W = axis_W + Eigen::Vector3d(-0.02, std::sqrt(0.03 * 0.03 - 0.02 * 0.02), 0.0);
  push.contact_W.z() = 0.04;
  push.direction_W = -Eigen::Vector3d::UnitY();
  push.distance = 0.02;
  return push;
}

// The spray bottle stands 262 mm tall; the free-space moves run down to the
// arm's safe_height (0.2 m) on their way above the push. At the first push of
// every spray_bottle run the fingers swept through its neck and head there
// (tilted 56 deg before the gripper reached the push): the push seemed to tip it.
TEST(SimArm, ATallObjectIsKnockedOverBelowTheSafeHeightAndTheFailureSaysSo) {
  const std::string world = "world: {plugin: mujoco_world, paper_sheets: 0, object: spray_bottle}\n";
  {
    SimHost sim(world + kArm);
    const ActionResult result = sim.arm().push(sprayBottlePush(sim.truth()));
    EXPECT_FALSE(result.success);
    EXPECT_NE(result.message.find("on its way down to 'above the push'"), std::string::npos) << result.message;
    EXPECT_NE(result.message.find("safe_height"), std::string::npos) << result.message;
  }
  {  // The pipeline tells the arm the top the camera saw: the free-space moves pass above it.
    SimHost sim(world + kArm);
    PushAction push = sprayBottlePush(sim.truth());
    push.object_top = 0.262;
    const ActionResult result = sim.arm().push(push);
    ASSERT_TRUE(result.success) << result.message;
    EXPECT_LT(aom::test::tiltOf(sim.truth().objectPose()), 2.0 * M_PI / 180);
  }
  SimHost sim(world + "arm: {plugin: sim_arm, safe_height: 0.32}\n");
  const Pose3 before = sim.truth().objectPose();
  const ActionResult result = sim.arm().push(sprayBottlePush(sim.truth()));
  ASSERT_TRUE(result.success) << result.message;
  const Pose3 after = sim.truth().objectPose();
  EXPECT_LT(aom::test::tiltOf(after), 2.0 * M_PI / 180) << "tilted " << aom::test::tiltOf(after) * 180 / M_PI << " deg";
  EXPECT_GT((after.translation() - before.translation()).norm(), 0.01) << "the push moved it";
}

/// The highest contact between gripper and spray bottle from 'before contact'
/// to 'back off' of a push with the fingers tilted `tilt_deg`; -1 without one.
double highestContactOfPush(double tilt_deg) {
  sim::PhysicsConfig config;
  config.object_mass = 0.4;
  config.gripper_park = Pose3(Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()));
  config.gripper_park.translation() = Eigen::Vector3d(0.15, -0.55, 0.45);
  const sim::ObjectModel bottle = sim::generateObject("spray_bottle");
  sim::Physics physics(config, bottle);
  physics.settle(1.0);
  Eigen::Vector3d foot_O = Eigen::Vector3d::Zero();  // the body's axis: the centre of the foot
  int n = 0;
  const float bottom = bottle.bounds().min().z();
  for (const auto& p : bottle.mesh.positions)
    if (p.z() < bottom + 0.002f) foot_O += p.cast<double>(), ++n;
  const Eigen::Vector3d axis_W = physics.objectPose() * (foot_O / n);
  // From -y towards +y at 40 mm (the push the spray bottle's own config once set), grazing the body 28 mm off the push line through its
  // axis and 40 mm on: this reproduces the 0.128 m contact of the spray_bottle runs' rocking pushes.
  constexpr double offset = 0.028;
  PushAction push;
  push.contact_W = axis_W + Eigen::Vector3d(offset, -std::sqrt(0.03 * 0.03 - offset * offset), 0.0);
  push.contact_W.z() = 0.04;
  push.direction_W = Eigen::Vector3d::UnitY();
  push.distance = 0.04;
  sim::PlanSettings settings;
  settings.safe_height = 0.32;
  settings.park = config.gripper_park;
  const std::vector<sim::Waypoint> plan = sim::pushWaypoints(push, tilt_deg * M_PI / 180, settings);
  double highest = -1.0;
  for (std::size_t i = 0; i < 4; ++i) {
    const sim::MotionReport report = physics.moveGripper(plan[i].T_W_G, 0.15 * plan[i].speed_scale, 1.2);
    if (i >= 1) highest = std::max(highest, report.highest_contact);
  }
  return highest;
}

// Pushed near the edge of its round body the spray bottle slides sideways off
// the finger tips, and the palm (184 mm wide across the push) comes on; at 20 deg
// its lower front edge, 21 mm behind the tips and 90 mm above them, reached the
// body at 128 mm (in the runs too: it rocked 4-8 deg and was dragged back 30 mm
// with the gripper). At 30 deg (sim_arm's push_tilt_deg) it stays clear.
TEST(SimArm, PushingTheTallRoundSprayBottleOffCentreOnlyTheFingerTipsTouchItAtThirtyDegrees) {
  const double at20 = highestContactOfPush(20.0), at30 = highestContactOfPush(30.0);
  std::cout << "highest contact: " << at20 << " m at 20 deg, " << at30 << " m at 30 deg\n";
  EXPECT_GT(at20, 0.1) << "at 20 deg the palm touches the body";
  EXPECT_GT(at30, 0.0) << "the push touched it";
  EXPECT_LT(at30, 0.06) << "at 30 deg only the finger tips (pushing at 40 mm) touch it";
}

// Closing the fingers in one step slammed them into a mesh's hull so deep that
// they came out on the far side: "grasp slipped: nothing between the fingers".
TEST(SimArm, ChangeSupportGraspsScannedMeshesAndPutsTheRequestedSideDown) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"cracker_box", "+Z+Y"}, {"cracker_box", "+Y+Z"}, {"tomato_soup_can", "+Y+Z"}};
  for (const auto& [name, task_name] : cases) {
    const std::string mesh = sharedData() + "/ycb/" + name + "/textured.obj";
    if (!fs::exists(mesh)) GTEST_SKIP() << "../shared/data absent (" << mesh << "): set AOM_SHARED_DATA to run this test";
    SimHost sim("world: {plugin: mujoco_world, paper_sheets: 0, object: 'mesh:" + mesh + "'}\n" + kFreeArm);
    const Pose3 T = sim.truth().objectPose();
    const Eigen::AlignedBox3d box = meshBounds(sim.truth());
    Obb obb;
    obb.T_W_B = T;
    obb.T_W_B.translation() = T * box.center();
    obb.extents = box.sizes();
    if (obb.extents.x() > obb.extents.y()) {  // x the shorter footprint side, as computeObb makes it
      obb.T_W_B.linear() = T.linear() * Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ()).toRotationMatrix();
      std::swap(obb.extents.x(), obb.extents.y());
    }
    const SupportTask task{*parseObbSide(task_name.substr(0, 2)), *parseObbSide(task_name.substr(2, 2))};
    const ActionResult result = sim.arm().changeSupport({task, obb});
    ASSERT_TRUE(result.success) << name << " " << task_name << ": " << result.message;
    const Eigen::Vector3d down_W =
        sim.truth().objectPose().linear() * T.linear().transpose() * obb.T_W_B.linear() * sideNormal(task.support);
    EXPECT_LT(std::acos(std::clamp(-down_W.z(), -1.0, 1.0)), 10.0 * M_PI / 180)
        << name << " " << task_name << ": " << toString(task.support) << " does not face the table";
  }
}

TEST(SimArm, ReportsWhichOfTheSeventeenTasksTheWamReaches) {
  SimHost sim(kWorld + kArm);
  const char* tasks[] = {"+X-X", "+X+Z", "-X+X", "-X+Z", "+Y-Y", "+Y+Z", "-Y+Y", "-Y+Z", "+Z+X",
                         "+Z-X", "+Z+Y", "+Z-Y", "+X+X", "-X-X", "+Y+Y", "-Y-Y", "+Z+Z"};
  const MotionCostModel* cost = sim.arm().motionCost();
  ASSERT_NE(cost, nullptr);
  int reachable = 0;
  for (const char* name : tasks) {
    const std::string text(name);
    const SupportTask task{*parseObbSide(text.substr(0, 2)), *parseObbSide(text.substr(2, 2))};
    const MotionEstimate estimate = cost->estimateSupportChange({task, trueObb(sim.truth())});
    reachable += estimate.reachable;
    EXPECT_TRUE(estimate.reachable || !estimate.reason.empty()) << name;
    std::cout << name << ": " << (estimate.reachable ? "reachable, path cost " + std::to_string(estimate.path_cost)
                                                     : estimate.reason) << "\n";
  }
  std::cout << reachable << " of 17 tasks reachable for the milk box from the default WAM base\n";
  EXPECT_GT(reachable, 0);
}

// The arms report only what a robot's own sensors give. A push whose fingers
// pass beside the box: the arm says so from contact alone, and nothing moved.
TEST(SimArm, APushThatMissesTheObjectIsReportedFromContactAlone) {
  SimHost sim(kWorld + kFreeArm);
  const Pose3 before = sim.truth().objectPose();
  PushAction beside;
  beside.contact_W = before.translation() + Eigen::Vector3d(0.0, -0.25, 0.0);  // 0.12 m clear of the box's end
  beside.contact_W.z() = 0.05;
  beside.direction_W = Eigen::Vector3d::UnitX();
  beside.distance = 0.03;
  const ActionResult result = sim.arm().push(beside);
  EXPECT_FALSE(result.success);
  EXPECT_EQ(result.message.rfind("no contact", 0), 0u) << result.message;
  EXPECT_LT((sim.truth().objectPose().translation() - before.translation()).norm(), 1e-3) << "nothing moved";
}

// A tip after a push is the camera's to find: the arm still reports the push as done.
TEST(SimWorld, TheTipDisturbanceTurnsTheObjectOntoAnotherFaceWhileTheArmReportsAPush) {
  SimHost sim("world: {plugin: mujoco_world, paper_sheets: 0, test_disturbance: tip, test_disturbance_after: 1}\n" +
              kFreeArm);
  const ActionResult result = sim.arm().push(turningPush(sim.truth().objectPose(), 0));
  EXPECT_TRUE(result.success) << result.message;
  EXPECT_NEAR(aom::test::tiltOf(sim.truth().objectPose()) * 180 / M_PI, 90.0, 5.0);
}

// The arms' verdicts come from outcome/ (compiled without a path to the
// physics); the arms' own sources must not read the object's state either.
TEST(SimArm, ArmOutcomeUsesNoObjectState) {
  const fs::path sim_dir = fs::path(AOM_SOURCE_DIR) / "plugins" / "sim";
  std::vector<fs::path> files = {sim_dir / "arm_plugin.cpp", sim_dir / "mjcf_arm.cpp", sim_dir / "robot_controller.cpp",
                                 sim_dir / "robot_controller.hpp", sim_dir / "manipulation_plans.cpp",
                                 sim_dir / "manipulation_plans.hpp", sim_dir / "support_change.cpp",
                                 sim_dir / "support_change.hpp"};
  for (const auto& entry : fs::directory_iterator(sim_dir / "outcome")) files.push_back(entry.path());
  const std::regex object_state(R"(objectPose|objectSpeed|object_body|placeObject|groundTruth|GroundTruth)");
  const std::regex physics_include(R"(#include\s+"(\.\./)?physics\.hpp")");
  for (const fs::path& file : files) {
    std::ifstream in(file);
    ASSERT_TRUE(in) << file;
    int line_number = 0;
    for (std::string line; std::getline(in, line);) {
      ++line_number;
      EXPECT_FALSE(std::regex_search(line, object_state)) << file.string() << ":" << line_number << ": " << line;
      if (file.parent_path().filename() == "outcome")
        EXPECT_FALSE(std::regex_search(line, physics_include)) << file.string() << ":" << line_number << ": " << line;
    }
  }
}

TEST(SimWorld, BadInputIsAClearError) {
  EXPECT_THROW(SimHost("world: {plugin: mujoco_world, object: 'mesh:/no/such/file.obj'}\n"), Error);
  try {
    SimHost("world: {plugin: mujoco_world, table_size: [0.25, 0.25]}\n");
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("does not fit on the table"), std::string::npos) << e.what();
  }
  try {
    SimHost(kWorld + "camera: {plugin: sim_kinect_v1, look_at: [5, 0, 0], elevation_deg: 2}\n");
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("does not see the table"), std::string::npos) << e.what();
  }
  try {
    SimHost(kWorld + "arm: {plugin: sim_arm, base_position: [3, 3, 0]}\n");
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("reaches no point"), std::string::npos) << e.what();
  }
}

}  // namespace
