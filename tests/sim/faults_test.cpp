// The fault-injection decorators (plugins/faults) on the simulated devices:
// each fault's effect in ground-truth terms, the log they write for
// evaluation, and that with every rate 0 they change nothing, byte for byte.
#include <chrono>
#include <cmath>
#include <cstring>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>

#include "sim_host.hpp"

using namespace aom;
using aom::test::SimHost;

namespace {

const std::string kWorld = "seed: 5\nworld: {plugin: mujoco_world, paper_sheets: 0}\n";
const std::string kSensor =
    "sensor: {plugin: sim_kinect_v1, width: 160, height: 120, fx: 131.25, fy: 131.25, cx: 79.5, cy: 59.5}\n";
const std::string kHand = "hand: {plugin: sim_arm, check_reach: false}\n";

std::string faultyCamera(const std::string& params) {
  return kWorld + kSensor + "camera: {plugin: faulty_camera, camera: sensor" + (params.empty() ? "" : ", " + params) + "}\n";
}
std::string faultyArm(const std::string& params) {
  return kWorld + kHand + "arm: {plugin: faulty_arm, arm: hand" + (params.empty() ? "" : ", " + params) + "}\n";
}

std::string faultsLog(const SimHost& sim) {
  std::ifstream in(sim.runDirectory() + "/faults.jsonl");
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

int count(const std::string& text, const std::string& what) {
  int n = 0;
  for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

std::size_t validPixels(const RgbdFrame& frame) {
  std::size_t n = 0;
  for (const float d : frame.depth) n += std::isfinite(d) ? 1 : 0;
  return n;
}

bool sameBits(const Eigen::Matrix4d& a, const Eigen::Matrix4d& b) {
  return std::memcmp(a.data(), b.data(), sizeof(Eigen::Matrix4d)) == 0;
}

bool sameFrame(const RgbdFrame& a, const RgbdFrame& b) {
  return a.rgb == b.rgb && a.depth.size() == b.depth.size() &&
         std::memcmp(a.depth.data(), b.depth.data(), a.depth.size() * sizeof(float)) == 0 && a.stamp == b.stamp;
}

/// A push against the box's -x face, off centre so that it turns.
PushAction push(const Pose3& T_W_O, double distance = 0.03) {
  PushAction action;
  action.contact_W = T_W_O * Eigen::Vector3d(-0.064, 0.105, 0.0);
  action.contact_W.z() = 0.06;
  action.direction_W = T_W_O.linear() * Eigen::Vector3d::UnitX();
  action.direction_W.z() = 0;
  action.direction_W.normalize();
  action.distance = distance;
  return action;
}

Eigen::Vector3d centreOf(const SimHost& sim) { return sim.truth().objectPose().translation(); }

}  // namespace

TEST(FaultyCamera, WithEveryRateZeroItsFramesAreByteIdenticalToTheCameraItWraps) {
  SimHost plain(kWorld + kSensor);
  SimHost decorated(faultyCamera(""));
  Camera& a = *plain.instances().get<Camera>("sensor");
  for (int i = 0; i < 3; ++i) {
    const RgbdFrame x = a.capture(), y = decorated.camera().capture();
    EXPECT_TRUE(sameFrame(x, y)) << "frame " << i;
    EXPECT_EQ(x.index, y.index);
    plain.world().advance(0.1), decorated.world().advance(0.1);
  }
  EXPECT_EQ(faultsLog(decorated), "");
}

TEST(FaultyCamera, ADropRateOfOneDropsEveryFrame) {
  SimHost sim(faultyCamera("drop_rate: 1"));
  for (int i = 0; i < 5; ++i) EXPECT_THROW(sim.camera().capture(), DeviceError);
  EXPECT_EQ(count(faultsLog(sim), "\"fault\":\"dropped_frame\""), 5);
}

TEST(FaultyCamera, ADropRateOfATenthDropsAboutATenthOfTheCaptures) {
  SimHost sim(faultyCamera("drop_rate: 0.1, depth_hole_rate: 0"));
  int dropped = 0;
  for (int i = 0; i < 200; ++i) try {
      sim.camera().capture();
    } catch (const DeviceError&) {
      ++dropped;
    }
  EXPECT_GE(dropped, 8);
  EXPECT_LE(dropped, 35);
}

TEST(FaultyCamera, DepthHolesRemoveThirtyPercentOfTheValidPixelsAndTouchNoOther) {
  SimHost plain(faultyCamera(""));
  SimHost holed(faultyCamera("depth_hole_rate: 1"));
  const RgbdFrame a = plain.camera().capture(), b = holed.camera().capture();
  const double removed = 1.0 - double(validPixels(b)) / double(validPixels(a));
  EXPECT_NEAR(removed, 0.30, 0.01);
  EXPECT_EQ(a.rgb, b.rgb);
  for (std::size_t i = 0; i < a.depth.size(); ++i)
    if (std::isfinite(b.depth[i])) {
      ASSERT_EQ(a.depth[i], b.depth[i]) << "pixel " << i;
    }
  EXPECT_EQ(count(faultsLog(holed), "\"fault\":\"depth_holes\""), 1);
}

TEST(FaultyCamera, AStaleFrameIsThePreviousFrameAgain) {
  SimHost sim(faultyCamera("stale_rate: 1"));
  const RgbdFrame first = sim.camera().capture();
  sim.world().advance(0.5);
  const RgbdFrame second = sim.camera().capture();
  EXPECT_TRUE(sameFrame(first, second));
  EXPECT_EQ(second.index, first.index + 1) << "the frame number still counts on";
  EXPECT_EQ(count(faultsLog(sim), "\"fault\":\"stale_frame\""), 1) << "the first capture has nothing to repeat";
}

TEST(FaultyCamera, AnExposureShiftScalesEveryChannelByTheGain) {
  SimHost plain(faultyCamera(""));
  SimHost shifted(faultyCamera("exposure_rate: 1, exposure_gain: [1.25, 1.25], colour_tint: 0"));
  const RgbdFrame a = plain.camera().capture(), b = shifted.camera().capture();
  ASSERT_EQ(a.rgb.size(), b.rgb.size());
  for (std::size_t i = 0; i < a.rgb.size(); ++i)
    ASSERT_EQ(int(b.rgb[i]), std::min(255, int(std::lround(a.rgb[i] * 1.25)))) << "byte " << i;
  EXPECT_TRUE(a.depth.size() == b.depth.size() &&
              std::memcmp(a.depth.data(), b.depth.data(), a.depth.size() * sizeof(float)) == 0)
      << "depth is untouched";
}

TEST(FaultyCamera, RatesThatContradictAreRefusedNamingKeyValueAndFix) {
  try {
    SimHost sim(faultyCamera("exposure_gain: [1.5, 0.5]"));
    FAIL() << "accepted";
  } catch (const Error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("exposure_gain"), std::string::npos) << what;
    EXPECT_NE(what.find("swap"), std::string::npos) << what;
  }
}

TEST(FaultyArm, WithEveryRateZeroItMovesTheObjectBitForBitAsTheArmItWraps) {
  SimHost plain(kWorld + kHand);
  SimHost decorated(faultyArm(""));
  Arm& hand = *plain.instances().get<Arm>("hand");
  const ActionResult a = hand.push(push(plain.truth().objectPose()));
  const ActionResult b = decorated.arm().push(push(decorated.truth().objectPose()));
  EXPECT_EQ(a.success, b.success);
  EXPECT_EQ(a.message, b.message);
  EXPECT_TRUE(sameBits(plain.truth().objectPose().matrix(), decorated.truth().objectPose().matrix()));
  EXPECT_EQ(faultsLog(decorated), "");
}

TEST(FaultyArm, ASlippedPushLeavesTheObjectsPoseUnchangedAndIsReportedDone) {
  SimHost sim(faultyArm("slip_rate: 1"));
  const Pose3 before = sim.truth().objectPose();
  const ActionResult result = sim.arm().push(push(before));
  EXPECT_TRUE(result.success) << "the arm does not know its finger slid off";
  EXPECT_TRUE(sameBits(before.matrix(), sim.truth().objectPose().matrix()));
  EXPECT_EQ(count(faultsLog(sim), "\"fault\":\"push_slip\""), 1);
}

TEST(FaultyArm, AnOvershootIsThePushOfTwiceTheDistance) {
  SimHost twice(kWorld + kHand);
  SimHost overshoot(faultyArm("overshoot_rate: 1"));
  twice.instances().get<Arm>("hand")->push(push(twice.truth().objectPose(), 0.06));
  overshoot.arm().push(push(overshoot.truth().objectPose(), 0.03));
  EXPECT_TRUE(sameBits(twice.truth().objectPose().matrix(), overshoot.truth().objectPose().matrix()));
  const double moved = (centreOf(overshoot) - Eigen::Vector3d::Zero()).head<2>().norm();
  EXPECT_GT(moved, 0.02) << "the box moved " << moved << " m";
}

TEST(FaultyArm, ANudgeSlidesTheObjectTwoToFiveCentimetresAndTurnsItTenToThirtyDegrees) {
  for (const int seed : {1, 2, 3}) {
    SimHost sim(faultyArm("slip_rate: 1, nudge_rate: 1, seed: " + std::to_string(seed)));
    const Pose3 before = sim.truth().objectPose();
    sim.arm().push(push(before));
    const Pose3 after = sim.truth().objectPose();
    const Eigen::Vector3d c0 = before * Eigen::Vector3d::Zero(), c1 = after * Eigen::Vector3d::Zero();
    const double shift = (c1 - c0).head<2>().norm();
    const double turn = std::abs(std::remainder(test::yawOf(after) - test::yawOf(before), 2 * M_PI)) * 180 / M_PI;
    EXPECT_GE(shift, 0.02 - 0.003) << "seed " << seed;
    EXPECT_LE(shift, 0.05 + 0.003) << "seed " << seed;
    EXPECT_GE(turn, 10.0 - 1.0) << "seed " << seed;
    EXPECT_LE(turn, 30.0 + 1.0) << "seed " << seed;
    EXPECT_LT(test::tiltOf(after), 2.0 * M_PI / 180) << "it still stands on the same side";
    EXPECT_EQ(count(faultsLog(sim), "\"fault\":\"nudge\""), 1);
  }
}

TEST(FaultyArm, ADroppedGraspIsReportedAsASlippedGraspAndTheObjectFell) {
  SimHost sim(faultyArm("drop_rate: 1, drop_height: [0.1, 0.1], seed: 4"));
  const Pose3 before = sim.truth().objectPose();
  SupportChangeAction action;
  action.task.approach = ObbSide::PosX;
  action.task.support = ObbSide::PosZ;
  action.obb.T_W_B = before;
  action.obb.extents = Eigen::Vector3d(0.128, 0.257, 0.119);
  const ActionResult result = sim.arm().changeSupport(action);
  EXPECT_FALSE(result.success);
  EXPECT_NE(result.message.find("grasp slipped"), std::string::npos) << result.message;
  const Pose3 after = sim.truth().objectPose();
  EXPECT_FALSE(after.isApprox(before, 1e-3)) << "the object fell from the grasp";
  EXPECT_LT(after.translation().z(), 0.2) << "it lies on the table again";
  EXPECT_GT(after.translation().z(), -0.01);
  EXPECT_EQ(count(faultsLog(sim), "\"fault\":\"grasp_drop\""), 1);
}

TEST(FaultyArm, ATipIsAPushAndDropsNothing) {
  SimHost sim(faultyArm("drop_rate: 1"));
  SupportChangeAction action;
  action.task.approach = ObbSide::PosX;
  action.task.support = ObbSide::NegX;
  action.task.tip = true;
  action.obb.T_W_B = sim.truth().objectPose();
  action.obb.extents = Eigen::Vector3d(0.128, 0.257, 0.119);
  const ActionResult result = sim.arm().changeSupport(action);
  EXPECT_EQ(result.message.find("grasp slipped"), std::string::npos) << result.message;
  EXPECT_EQ(count(faultsLog(sim), "grasp_drop"), 0);
}

TEST(FaultyArm, TheDisturbanceItUsesForAWrongSideTurnsTheObjectOntoANeighbouringSide) {
  SimHost sim(faultyArm(""));
  ObjectDisturbance* world = sim.arm().disturbance();
  ASSERT_NE(world, nullptr) << "faulty_arm passes on the sim arm's ObjectDisturbance";
  world->tipObject(0.0, 1.0);
  EXPECT_NEAR(test::tiltOf(sim.truth().objectPose()) * 180 / M_PI, 90.0, 3.0);
}

TEST(FaultyArm, AThrowRateOfOneMakesEveryCallADeviceError) {
  SimHost sim(faultyArm("throw_rate: 1, slip_rate: 1"));
  for (int i = 0; i < 4; ++i) EXPECT_THROW(sim.arm().push(push(sim.truth().objectPose())), DeviceError);
  EXPECT_EQ(count(faultsLog(sim), "\"fault\":\"arm_error\""), 4);
}

TEST(FaultyArm, AHangBlocksForItsSecondsOnceInARunFolder) {
  SimHost sim(faultyArm("hang_rate: 1, hang_seconds: 0.3, slip_rate: 1"));
  const auto start = std::chrono::steady_clock::now();
  EXPECT_THROW(sim.arm().push(push(sim.truth().objectPose())), DeviceError);
  EXPECT_GE(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), 0.3);
  EXPECT_TRUE(sim.arm().push(push(sim.truth().objectPose())).success) << "a run folder hangs once";
  EXPECT_EQ(count(faultsLog(sim), "\"fault\":\"hang\""), 1);
}

TEST(FaultyArmDeathTest, AKillEndsTheProcessWithItsExitStatus) {
  EXPECT_EXIT(
      {
        SimHost sim(faultyArm("kill_rate: 1, kill_exit_status: 86, slip_rate: 1"));
        sim.arm().push(push(sim.truth().objectPose()));
      },
      ::testing::ExitedWithCode(86), "");
}

TEST(FaultyArm, TheSameSeedGivesTheSameFaultsAndTheStateResumesThem) {
  const std::string yaml = faultyArm("slip_rate: 0.5, seed: 9");
  SimHost a(yaml), b(yaml);
  for (int i = 0; i < 6; ++i) {
    a.arm().push(push(a.truth().objectPose()));
    b.arm().push(push(b.truth().objectPose()));
  }
  EXPECT_EQ(faultsLog(a), faultsLog(b));
  EXPECT_GT(count(faultsLog(a), "push_slip"), 0);
  EXPECT_TRUE(sameBits(a.truth().objectPose().matrix(), b.truth().objectPose().matrix()));
}

TEST(FaultyArm, RatesThatContradictAreRefusedNamingKeyValueAndFix) {
  try {
    SimHost sim(faultyArm("slip_rate: 0.7, overshoot_rate: 0.6"));
    FAIL() << "accepted";
  } catch (const Error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("overshoot_rate"), std::string::npos) << what;
    EXPECT_NE(what.find("0.6"), std::string::npos) << what;
    EXPECT_NE(what.find("at most 1"), std::string::npos) << what;
  }
}
