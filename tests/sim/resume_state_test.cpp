// Resume support of the simulated devices: the state saved from one world,
// camera and arm, restored into freshly built ones, makes them go on bit for
// bit as the originals do (physics, sensor noise, push noise, frame numbers).
#include <cstring>

#include <gtest/gtest.h>

#include "sim_host.hpp"

using namespace aom;
using aom::test::SimHost;

namespace {

const std::string kYaml =
    "seed: 5\n"
    "world: {plugin: mujoco_world, paper_sheets: 0}\n"
    "arm: {plugin: sim_arm, check_reach: false, push_noise: 0.004}\n"
    "camera: {plugin: sim_kinect_v1, width: 64, height: 48, fx: 52.5, fy: 52.5, cx: 31.5, cy: 23.5}\n";

/// A push against the box's -x face, off centre so that it turns.
PushAction push(const Pose3& T_W_O) {
  PushAction action;
  action.contact_W = T_W_O * Eigen::Vector3d(-0.064, 0.105, 0.0);
  action.contact_W.z() = 0.06;
  action.direction_W = T_W_O.linear() * Eigen::Vector3d::UnitX();
  action.direction_W.z() = 0;
  action.direction_W.normalize();
  action.distance = 0.04;
  return action;
}

bool sameBits(const Eigen::Matrix4d& a, const Eigen::Matrix4d& b) {
  return std::memcmp(a.data(), b.data(), sizeof(Eigen::Matrix4d)) == 0;
}

TEST(SimResume, RestoredDevicesContinueBitForBitAsTheOriginals) {
  SimHost original(kYaml);
  original.arm().push(push(original.truth().objectPose()));
  original.camera().capture();
  const std::string state = original.instances().saveStates();

  SimHost restored(kYaml);
  restored.instances().restoreStates(state);
  EXPECT_TRUE(sameBits(original.truth().objectPose().matrix(), restored.truth().objectPose().matrix()));

  const PushAction next = push(original.truth().objectPose());
  for (SimHost* sim : {&original, &restored}) sim->arm().push(next);
  EXPECT_TRUE(sameBits(original.truth().objectPose().matrix(), restored.truth().objectPose().matrix()))
      << "the push after the restore moved the box differently";
  const RgbdFrame a = original.camera().capture(), b = restored.camera().capture();
  EXPECT_EQ(a.index, b.index) << "frame numbers go on";
  EXPECT_EQ(a.stamp, b.stamp);
  EXPECT_EQ(std::memcmp(a.depth.data(), b.depth.data(), a.depth.size() * sizeof(float)), 0) << "depth noise differs";
  EXPECT_EQ(a.rgb, b.rgb);
}

TEST(SimResume, AStateThatDoesNotFitIsRefusedByName) {
  SimHost sim(kYaml);
  std::string state = sim.instances().saveStates();
  state.resize(state.size() / 2);
  SimHost other(kYaml);
  try {
    other.instances().restoreStates(state);
    FAIL() << "a truncated state was accepted";
  } catch (const Error& error) {
    EXPECT_NE(std::string(error.what()).find("ends early"), std::string::npos) << error.what();
  }
}

}  // namespace
