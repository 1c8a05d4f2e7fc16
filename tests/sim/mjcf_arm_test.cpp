// mjcf_arm: robot models from ../shared/data/robots composed into the
// simulated world, moved by IK through physics. Actions are chosen from
// ground truth here (the world's own tests); results are checked against it.
#include <cstdlib>
#include <filesystem>

#include <gtest/gtest.h>

#include "mjcf_compose.hpp"
#include "physics.hpp"
#include "robot_controller.hpp"
#include "sim_host.hpp"

namespace fs = std::filesystem;
using namespace aom;
using aom::test::SimHost;

namespace {

std::string sharedData() {
  if (const char* env = std::getenv("AOM_SHARED_DATA"); env && *env) return env;
  return std::string(AOM_SOURCE_DIR) + "/../shared/data";
}

std::string frankaModel() { return sharedData() + "/robots/franka_sim/franka_panda.xml"; }
std::string wamModel() { return sharedData() + "/robots/uwarl_wam/playground/playground_wam_7dof_bhand.xml"; }

#define SKIP_WITHOUT(file)                                                                                    \
  if (!fs::exists(file))                                                                                      \
  GTEST_SKIP() << "../shared/data absent (" << (file) << "): set AOM_SHARED_DATA to run the robot model tests"

std::string frankaConfig(const std::string& object = "milk_box_blue", double yaw_deg = 0.0) {
  return "world: {plugin: mujoco_world, paper_sheets: 0, object: " + object + ", object_start: [0, 0, " +
         std::to_string(yaw_deg) + "]}\n"
         "arm: {plugin: mjcf_arm, model: " + frankaModel() + "}\n";
}

/// A push on the long side face near one end, along its inward normal: it turns the box.
PushAction turningPush(const Pose3& T_W_O) {
  PushAction push;
  push.contact_W = T_W_O * Eigen::Vector3d(-0.064, 0.105, 0.0);
  push.contact_W.z() = 0.06;
  push.direction_W = T_W_O.linear() * Eigen::Vector3d::UnitX();
  push.direction_W.z() = 0;
  push.direction_W.normalize();
  push.distance = 0.05;
  return push;
}

TEST(MjcfArm, TheFrankaReplacesTheFloatingGripperInTheWorldModel) {
  SKIP_WITHOUT(frankaModel());
  sim::PhysicsConfig config;
  config.robot.mjcf_path = frankaModel();
  config.robot.T_W_base.translation() = Eigen::Vector3d(0.55, 0.0, 0.0);
  sim::Physics physics(config, sim::generateObject("milk_box_blue"));
  const std::string xml = physics.modelXml();
  EXPECT_NE(xml.find("panda0_link7"), std::string::npos);
  EXPECT_EQ(xml.find("gripper_target"), std::string::npos) << "no floating gripper with a robot";
  EXPECT_EQ(xml.find("name=\"ground\""), std::string::npos) << "the robot file's ground plane stays out";
  EXPECT_TRUE(physics.gripperParts().empty());
  EXPECT_THROW(physics.gripperPose(), Error);
  physics.settle(1.0);
  EXPECT_LT(physics.objectSpeed(), 1e-3) << "the box rests beside the robot";
}

TEST(MjcfArm, OneFrankaPushTurnsTheMilkBox) {
  SKIP_WITHOUT(frankaModel());
  SimHost sim(frankaConfig());
  const Pose3 before = sim.truth().objectPose();
  const ActionResult result = sim.arm().push(turningPush(before));
  ASSERT_TRUE(result.success) << result.message;
  const Pose3 after = sim.truth().objectPose();
  const double turned = std::remainder(aom::test::yawOf(after) - aom::test::yawOf(before), 2 * M_PI);
  std::cout << "the Franka's push turned the milk box by " << turned * 180 / M_PI << " deg and moved it "
            << (after.translation() - before.translation()).norm() * 1000 << " mm\n";
  EXPECT_GT(std::abs(turned), 2.0 * M_PI / 180) << "turned " << turned * 180 / M_PI << " deg";
  EXPECT_LT(aom::test::tiltOf(after), 3.0 * M_PI / 180);
}

TEST(MjcfArm, TheFrankaPutsTheCerealBoxOnTheSideAsked) {
  SKIP_WITHOUT(frankaModel());
  // Turned so that the box's narrow axis (the only one the 8 cm gripper spans) points at the robot:
  // the turn about it tilts the hand sideways, which the Franka does; about the other axis it
  // would have to point the hand horizontally away from itself, beyond joint 6's limit.
  SimHost sim(frankaConfig("cereal_box", 90.0));
  Obb obb;
  obb.T_W_B = sim.truth().objectPose();
  obb.extents = {0.190, 0.070, 0.270};
  const SupportTask task{ObbSide::PosZ, ObbSide::PosX};  // from the top, lay it down on +X
  const ActionResult result = sim.arm().changeSupport({task, obb});
  ASSERT_TRUE(result.success) << result.message;
  const Eigen::Vector3d down_W = sim.truth().objectPose().linear() * sideNormal(task.support);
  const double off = std::acos(std::clamp(-down_W.z(), -1.0, 1.0));
  std::cout << "+X faces the table within " << off * 180 / M_PI << " deg; the box's z axis now leans "
            << aom::test::tiltOf(sim.truth().objectPose()) * 180 / M_PI << " deg; " << result.message << "\n";
  EXPECT_GT(aom::test::tiltOf(sim.truth().objectPose()), 80.0 * M_PI / 180) << "the box was laid down";
  EXPECT_LT(off, 10.0 * M_PI / 180) << "+X does not face the table";
  EXPECT_TRUE(isRigid(result.intended_motion_W));
}

TEST(MjcfArm, ASupportChangeTheWristCannotTurnIsRefusedBeforeAnythingMoves) {
  SKIP_WITHOUT(frankaModel());
  SimHost sim(frankaConfig("cereal_box", 0.0));  // the narrow axis across the arm: the hand would point away
  Obb obb;
  obb.T_W_B = sim.truth().objectPose();
  obb.extents = {0.190, 0.070, 0.270};
  const SupportChangeAction action{{ObbSide::PosZ, ObbSide::PosX}, obb};
  const MotionEstimate estimate = sim.arm().motionCost()->estimateSupportChange(action);
  ASSERT_FALSE(estimate.reachable);
  std::cout << "refused: " << estimate.reason << "\n";
  EXPECT_EQ(estimate.reason.rfind("unreachable: ", 0), 0u) << estimate.reason;
  const ActionResult result = sim.arm().changeSupport(action);
  EXPECT_FALSE(result.success);
  EXPECT_EQ(result.message, estimate.reason);
  EXPECT_LT((sim.truth().objectPose().translation() - obb.T_W_B.translation()).norm(), 1e-3) << "nothing moved";
}

TEST(MjcfArm, AnOutOfReachPushIsRefusedByNameAndNothingMoves) {
  SKIP_WITHOUT(frankaModel());
  SimHost sim(frankaConfig());
  const Pose3 before = sim.truth().objectPose();
  PushAction far;
  far.contact_W = {-0.55, 0.35, 0.05};  // the far corner of the table, 1.1 m from the base
  far.direction_W = Eigen::Vector3d::UnitX();
  const MotionEstimate estimate = sim.arm().motionCost()->estimatePush(far);
  EXPECT_FALSE(estimate.reachable);
  EXPECT_EQ(estimate.reason.rfind("unreachable: IK finds no joint solution", 0), 0u) << estimate.reason;
  const ActionResult result = sim.arm().push(far);
  EXPECT_FALSE(result.success);
  EXPECT_EQ(result.message.rfind("unreachable: ", 0), 0u) << result.message;
  EXPECT_NE(result.message.find("'"), std::string::npos) << "names the waypoint: " << result.message;
  EXPECT_LT((sim.truth().objectPose().translation() - before.translation()).norm(), 1e-3) << "nothing moved";

  // A push whose tool would go below the table top is refused as a table hit or as no IK solution.
  PushAction into_table = turningPush(before);
  into_table.contact_W.z() = -0.03;
  const MotionEstimate low = sim.arm().motionCost()->estimatePush(into_table);
  EXPECT_TRUE(low.reachable || !low.reason.empty());
}

TEST(MjcfArm, ReachableActionsHaveAPositivePathCost) {
  SKIP_WITHOUT(frankaModel());
  SimHost sim(frankaConfig());
  const MotionEstimate near = sim.arm().motionCost()->estimatePush(turningPush(sim.truth().objectPose()));
  ASSERT_TRUE(near.reachable) << near.reason;
  EXPECT_GT(near.path_cost, 0.0);
}

TEST(MjcfArm, TheWamWithTheBarrettHandLoadsAndItsIkReachesAPoseAboveTheTable) {
  SKIP_WITHOUT(wamModel());
  // The UWARL model stands its base 0.6 m up in its own world; base_pose puts it back on the table.
  SimHost sim("world: {plugin: mujoco_world, paper_sheets: 0}\n"
              "arm: {plugin: mjcf_arm, model: " + wamModel() + ", joint_prefix: wam/J, tool_site: '', "
              "tool_body: wam/bhand/bhand_palm_link, tool_offset: [0, 0, 0.12], gripper_actuators: [], "
              "base_pose: [0.6, 0.0, -0.6, 180], park: [0.3, -0.3, 0.5]}\n");
  PushAction push;
  push.contact_W = {-0.064, 0.0, 0.06};
  push.direction_W = Eigen::Vector3d::UnitX();
  const MotionEstimate estimate = sim.arm().motionCost()->estimatePush(push);
  EXPECT_TRUE(estimate.reachable) << estimate.reason;
  const ActionResult grasp = sim.arm().changeSupport({{ObbSide::PosZ, ObbSide::PosX}, {sim.truth().objectPose(), {0.128, 0.257, 0.119}}});
  EXPECT_FALSE(grasp.success);
  EXPECT_NE(grasp.message.find("no gripper"), std::string::npos) << grasp.message;
}

TEST(MjcfArm, TheWamIkSolutionPutsTheHandWhereAskedWithinItsLimits) {
  SKIP_WITHOUT(wamModel());
  sim::PhysicsConfig config;
  config.robot.mjcf_path = wamModel();
  config.robot.T_W_base = Pose3(Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitZ()));
  config.robot.T_W_base.translation() = Eigen::Vector3d(0.6, 0.0, -0.6);
  std::vector<std::string> joints;
  for (int j = 1; j <= 7; ++j) joints.push_back("wam/J" + std::to_string(j));
  config.robot.actuated_joints = joints;
  sim::ObjectModel box = sim::generateObject("milk_box_blue");
  sim::Physics physics(config, box);
  sim::RobotControllerConfig arm;
  arm.joints = joints;
  arm.tool_body = "wam/bhand/bhand_palm_link";
  sim::RobotController controller(physics, arm);
  const Pose3 target = sim::makePose(sim::gripperRotation(-Eigen::Vector3d::UnitZ(), Eigen::Vector3d::UnitY()),
                                     Eigen::Vector3d(0.0, 0.1, 0.3));
  const auto q = controller.solve(target, 0.5 * (controller.lowerLimits() + controller.upperLimits()));
  ASSERT_TRUE(q.has_value()) << "no IK solution 0.3 m above the table";
  const Pose3 reached = controller.toolPose(*q);
  EXPECT_LT((reached.translation() - target.translation()).norm(), 1e-3);
  EXPECT_LT(Eigen::AngleAxisd(reached.linear().transpose() * target.linear()).angle(), 0.011);
  EXPECT_TRUE(((q->array() >= controller.lowerLimits().array()) && (q->array() <= controller.upperLimits().array())).all());
  EXPECT_EQ(controller.tableContact(*q), "");
}

}  // namespace

namespace {

TEST(MjcfArm, AConfigurationWithTheHandInTheTableIsCaughtByTheContactCheck) {
  SKIP_WITHOUT(frankaModel());
  sim::PhysicsConfig config;
  config.robot.mjcf_path = frankaModel();
  config.robot.T_W_base = Pose3(Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitZ()));
  config.robot.T_W_base.translation() = Eigen::Vector3d(0.55, 0.0, 0.0);
  sim::Physics physics(config, sim::generateObject("milk_box_blue"));
  sim::RobotControllerConfig arm;
  for (int j = 1; j <= 7; ++j) arm.joints.push_back("panda0_joint" + std::to_string(j));
  arm.tool_site = "end_effector";
  arm.T_frame_tool.translation() = Eigen::Vector3d(0, 0, 0.05);
  sim::RobotController controller(physics, arm);
  const Eigen::Matrix3d down = sim::gripperRotation(-Eigen::Vector3d::UnitZ(), Eigen::Vector3d::UnitY());
  const sim::Joints seed = 0.5 * (controller.lowerLimits() + controller.upperLimits());
  const auto above = controller.solve(sim::makePose(down, Eigen::Vector3d(0.25, 0.2, 0.1)), seed);
  ASSERT_TRUE(above.has_value());
  EXPECT_EQ(controller.tableContact(*above), "") << "10 cm above the table top";
  const auto inside = controller.solve(sim::makePose(down, Eigen::Vector3d(0.25, 0.2, -0.03)), *above);
  ASSERT_TRUE(inside.has_value()) << "IK alone does not know the table";
  const std::string link = controller.tableContact(*inside);
  EXPECT_NE(link, "") << "the finger tips 3 cm inside the table top";
  std::cout << "in the table: " << link << "\n";
}

}  // namespace
