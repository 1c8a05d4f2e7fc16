// mjcf_arm: a robot arm from its MuJoCo model (MJCF) in the simulated world,
// in place of the floating gripper. Pushes and support changes follow the
// same Cartesian plans as sim_arm (manipulation_plans.cpp), turned into joint
// trajectories by IK on the model and run through its position actuators;
// reachability and path cost come from the same model.
#include <algorithm>
#include <cmath>
#include <iomanip>
#include <sstream>

#include <aom/arm.hpp>
#include <aom/world.hpp>

#include "manipulation_plans.hpp"
#include "mjcf_compose.hpp"
#include "outcome/arm_sensors.hpp"
#include "robot_controller.hpp"
#include "sim_world.hpp"
#include "support_change.hpp"

namespace aom::sim {

namespace {

constexpr const char* kNoTip = "unreachable: mjcf_arm changes the support by grasping only (tips are sim_arm's)";

/// The robot hand's finger encoders and its load, as a wrist sensor reads them.
class HandSensors final : public ArmSensors {
 public:
  HandSensors(const RobotController& controller, const Physics& physics) : controller_(controller), physics_(physics) {}
  double fingerOpening() const override { return controller_.opening(); }
  double heldLoad() const override { return physics_.heldLoad(); }

 private:
  const RobotController& controller_;
  const Physics& physics_;
};

constexpr double kDeg = M_PI / 180.0;

class MjcfArm final : public Arm, private MotionCostModel {
 public:
  static constexpr const char* kSummary = "a robot arm from its MJCF model, moved by IK through physics (replaces the "
                                          "floating gripper)";

  static ParamSchema parameters() {
    ParamSchema s;
    s.instance("world", "world", "world", "the mujoco_world the robot is put into");
    s.path("model", "", "the robot's MJCF file, e.g. ${AOM_SHARED_DATA}/robots/franka_sim/franka_panda.xml").mustExist();
    s.reals("base_pose", {0.55, 0.0, 0.0, 180.0}, "m, m, m, deg",
            "the model's world frame on the table: x, y, z and yaw about the table normal")
        .range(-360, 360).elements(4);
    s.texts("joints", {}, "the arm's joints, base to wrist; empty: every hinge joint starting with joint_prefix "
                          "that no gripper actuator drives");
    s.text("joint_prefix", "", "common prefix of the arm's joints when `joints` is empty");
    s.text("tool_site", "end_effector", "the end-effector site; empty: use tool_body");
    s.text("tool_body", "", "the end-effector body, when the model has no site for it");
    s.reals("tool_offset", {0.0, 0.0, 0.05}, "m", "the tool point (between the finger tips) in the site/body frame")
        .range(-1.0, 1.0).elements(3);
    s.reals("tool_rpy_deg", {0.0, 0.0, 0.0}, "deg", "tool frame (z along the fingers, y the closing axis) in the "
                                                    "site/body frame, roll-pitch-yaw").range(-360, 360).elements(3);
    s.texts("gripper_actuators", {"r_gripper_finger_joint", "l_gripper_finger_joint"},
            "the gripper's actuators; the top of their control range is open; empty: the arm only pushes");
    s.real("max_opening", 0.08, "m", "widest finger opening").range(0.01, 0.5);
    s.real("finger_length", 0.055, "m", "finger pad length along the approach axis").range(0.005, 0.3);
    s.real("finger_width", 0.02, "m", "finger width across the approach and closing axes").range(0.002, 0.2);
    s.flag("add_actuators", true, "joints without a position actuator in the model get one (gain actuator_kp)");
    s.real("actuator_kp", 2000.0, "N m/rad", "gain of the added position actuators").range(1.0, 1e6);
    s.reals("park", {0.3, -0.3, 0.4}, "m", "where the tool waits between actions, pointing down").range(-3, 3).elements(3);
    s.real("position_tolerance", 0.001, "m", "IK accepts a tool position this close").range(1e-5, 0.05);
    s.real("angle_tolerance_deg", 0.6, "deg", "IK accepts a tool orientation this close").range(0.01, 10.0);
    s.integer("ik_iterations", 200, "", "damped least-squares iterations per attempt").range(10, 5000);
    s.integer("ik_restarts", 6, "", "IK restarts from deterministic seeds when the first attempt fails").range(0, 100);
    s.real("table_penetration", 0.0, "m", "a robot link this deep in the table top counts as hitting it").range(0.0, 0.02);
    s.reals("joint_weights", {}, "", "path-cost weight per joint; empty: 2.0 at the base down to 0.5 at the wrist")
        .range(0.0, 100.0);
    s.real("speed", 0.15, "m/s", "tool speed in free space").range(0.01, 1.0);
    s.real("push_speed", 0.05, "m/s", "tool speed while pushing or placing").range(0.005, 0.5);
    s.real("angular_speed", 1.2, "rad/s", "tool rotation speed").range(0.05, 6.0);
    s.real("joint_speed", 1.0, "rad/s", "fastest joint speed").range(0.05, 10.0);
    s.real("clearance", 0.03, "m", "distance kept before contact and after release").range(0.005, 0.2);
    s.real("safe_height", 0.2, "m", "lowest height of free-space moves above the table").range(0.05, 1.0);
    s.real("push_tilt_deg", 20.0, "deg", "pushing, the closed fingers lean this far from vertical, tips leading")
        .range(0, 45);
    return s;
  }

 protected:
  void onConfigure(const Params& params, Context& context) override {
    world_ = &simWorldOf(context.instance<World>(params.text("world")), "world", params.text("world"));
    disturbance_.attach(*world_);
    const std::string model = params.text("model");
    if (model.empty())
      throw ConfigError("model", "no robot model given: set model to the robot's MJCF file, e.g. "
                                 "${AOM_SHARED_DATA}/robots/franka_sim/franka_panda.xml");
    readSettings(params);
    const RobotMjcf mjcf = flattenRobotMjcf(model);
    for (const auto& note : mjcf.notes) log().debug(model + ": " + note);
    controller_config_.joints = armJoints(params, mjcf);
    for (const auto& joint : controller_config_.joints)
      if (std::find(mjcf.joint_names.begin(), mjcf.joint_names.end(), joint) == mjcf.joint_names.end())
        throw ConfigError("joints", "'" + joint + "' is not a hinge or slide joint of " + model + "; name joints of: " +
                                        joinNames(mjcf.joint_names));

    RobotConfig robot;
    robot.mjcf_path = model;
    const auto& base = params.reals("base_pose");
    if (const double away = std::hypot(base[0], base[1], base[2]); away > 3.0)
      throw ConfigError("base_pose", "the base stands " + std::to_string(away) + " m from the table centre; the rule is "
                                     "at most 3 m (x, y, z in metres, then the yaw in degrees): put it by the table");
    robot.T_W_base = Pose3(Eigen::AngleAxisd(base[3] * kDeg, Eigen::Vector3d::UnitZ()));
    robot.T_W_base.translation() = Eigen::Vector3d(base[0], base[1], base[2]);
    if (params.flag("add_actuators")) robot.actuated_joints = controller_config_.joints;
    robot.actuator_kp = params.real("actuator_kp");
    try {
      world_->attachRobot(robot, [this](Physics& physics) { prepare(physics); });
    } catch (const ConfigError&) {
      throw;
    } catch (const Error& e) {
      throw ConfigError("model", std::string(e.what()) + "; check the model loads in MuJoCo 2.2 (simulate " + model + ")");
    }
    log().info("robot '" + model + "' with " + std::to_string(controller_->jointCount()) + " arm joints at (" +
               std::to_string(base[0]) + ", " + std::to_string(base[1]) + ", " + std::to_string(base[2]) + ")");
  }

  const MotionCostModel* doMotionCost() const override { return this; }
  ObjectDisturbance* doDisturbance() override { return &disturbance_; }

  ActionResult doPush(const PushAction& action) override {
    JointPlan motion;
    for (const double share : {1.0, 0.75, 0.5, 0.0}) {  // the largest tilt the arm can do
      motion = controller_->plan(pushWaypoints(action, share * push_tilt_, settings_), controller_->current(), speed_,
                                 angular_speed_, true);
      if (motion.reachable) break;
    }
    if (!motion.reachable) return failure(motion.reason);
    Physics& physics = world_->physics();
    if (controller_->hasGripper()) controller_->setOpening(0.0, 0.3);
    FeltMotion during_push;
    for (const JointSegment& segment : motion.segments) {
      const MotionReport report = controller_->execute(segment);
      during_push.contact |= report.touched_object;
      if (report.unstable) return failure("physics unstable during '" + std::string(segment.name) + "'");
    }
    physics.settle(1.0);
    world_->afterArmAction(false);
    // Whether the object turned, slid, tipped or left the table is the camera's call.
    if (std::string problem = pushProblem(during_push.contact, "the robot"); !problem.empty()) return failure(problem);
    return {true, "pushed", physics.time(), Pose3::Identity()};
  }

  ActionResult doChangeSupport(const SupportChangeAction& action) override {
    if (action.task.tip) return failure(kNoTip);
    if (!controller_->hasGripper()) return failure("unreachable: this arm has no gripper (gripper_actuators is empty)");
    const std::vector<GraspPlan> steps = supportChangeSteps(action, settings_);
    if (!steps.front().problem.empty()) return failure(steps.front().problem);
    if (const MotionEstimate reach = estimateSupportChange(action); !reach.reachable) return failure(reach.reason);
    return carryOutSupportChange(
        action, steps, *world_, [this](const GraspPlan& step) { return executeStep(step); },
        [this](const std::string& problem) { return failure(problem); });
  }

 private:
  void readSettings(const Params& params) {
    RobotControllerConfig& c = controller_config_;
    c.tool_site = params.text("tool_site");
    c.tool_body = params.text("tool_body");
    if (c.tool_site.empty() && c.tool_body.empty())
      throw ConfigError("tool_site", "neither tool_site nor tool_body is set; name the end-effector site or body");
    const auto& offset = params.reals("tool_offset");
    const auto& rpy = params.reals("tool_rpy_deg");
    c.T_frame_tool = Pose3(Eigen::AngleAxisd(rpy[2] * kDeg, Eigen::Vector3d::UnitZ()) *
                           Eigen::AngleAxisd(rpy[1] * kDeg, Eigen::Vector3d::UnitY()) *
                           Eigen::AngleAxisd(rpy[0] * kDeg, Eigen::Vector3d::UnitX()));
    c.T_frame_tool.translation() = Eigen::Vector3d(offset[0], offset[1], offset[2]);
    c.gripper_actuators = params.texts("gripper_actuators");
    c.max_opening = params.real("max_opening");
    c.position_tolerance = params.real("position_tolerance");
    c.angle_tolerance = params.real("angle_tolerance_deg") * kDeg;
    c.ik_iterations = int(params.integer("ik_iterations"));
    c.ik_restarts = int(params.integer("ik_restarts"));
    c.joint_speed = params.real("joint_speed");
    c.table_penetration = params.real("table_penetration");
    c.joint_weights = params.reals("joint_weights");
    speed_ = params.real("speed");
    push_speed_ = params.real("push_speed");
    angular_speed_ = params.real("angular_speed");
    push_tilt_ = params.real("push_tilt_deg") * kDeg;
    settings_.max_opening = c.max_opening;
    settings_.finger_length = params.real("finger_length");
    settings_.finger_width = params.real("finger_width");
    settings_.clearance = params.real("clearance");
    settings_.safe_height = params.real("safe_height");
    settings_.slow_scale = push_speed_ / speed_;
    const auto& park = params.reals("park");
    settings_.park = makePose(toolDown(), Eigen::Vector3d(park[0], park[1], park[2]));
  }

  /// The configured joints, or those the prefix picks minus the gripper's.
  static std::vector<std::string> armJoints(const Params& params, const RobotMjcf& mjcf) {
    if (!params.texts("joints").empty()) return params.texts("joints");
    const auto& gripper = params.texts("gripper_actuators");
    std::vector<std::string> gripper_joints;
    for (std::size_t i = 0; i < mjcf.actuator_names.size(); ++i)
      if (std::find(gripper.begin(), gripper.end(), mjcf.actuator_names[i]) != gripper.end())
        gripper_joints.push_back(mjcf.actuated_joints[i]);
    std::vector<std::string> joints;
    const std::string prefix = params.text("joint_prefix");
    for (const auto& joint : mjcf.joint_names)
      if (joint.rfind(prefix, 0) == 0 && std::find(gripper_joints.begin(), gripper_joints.end(), joint) == gripper_joints.end())
        joints.push_back(joint);
    return joints;
  }

  static std::string vectorText(const Eigen::Vector3d& v) {
    std::ostringstream out;
    out << std::setprecision(3) << v.x() << ", " << v.y() << ", " << v.z();
    return out.str();
  }

  static std::string joinNames(const std::vector<std::string>& names) {
    std::string text;
    for (const auto& name : names) text += (text.empty() ? "" : ", ") + name;
    return text.empty() ? "(none)" : text;
  }

  static Eigen::Matrix3d toolDown() { return gripperRotation(-Eigen::Vector3d::UnitZ(), Eigen::Vector3d::UnitY()); }

  /// On the freshly composed physics, before it settles: the arm waits at its park pose.
  void prepare(Physics& physics) {
    controller_ = std::make_unique<RobotController>(physics, controller_config_);
    const Joints seed = 0.5 * (controller_->lowerLimits() + controller_->upperLimits());
    const std::optional<Joints> home = controller_->solve(settings_.park, seed);
    if (!home)
      throw ConfigError("park", "the arm cannot put its tool at (" + vectorText(settings_.park.translation()) +
                                ") m pointing down (the rule: IK within the tolerances, inside the joint limits); "
                                "choose a park position within its reach from base_pose");
    controller_->setConfiguration(*home);
    const Pose3 above_centre = makePose(toolDown(), Eigen::Vector3d(0, 0, settings_.safe_height));
    if (!controller_->solve(above_centre, *home))
      throw ConfigError("base_pose", "from this base the arm cannot reach " + std::to_string(settings_.safe_height) +
                                         " m above the table centre pointing down; move the base closer to the object");
  }

  /// Moves the tool through `waypoints` from where the arm is; "" or the named failure.
  std::string move(const std::vector<Waypoint>& waypoints, double speed, double angular_speed) {
    const JointPlan motion = controller_->plan(waypoints, controller_->current(), speed, angular_speed, true);
    if (!motion.reachable) return motion.reason;
    for (const JointSegment& segment : motion.segments)
      if (controller_->execute(segment).unstable) return "physics unstable during '" + std::string(segment.name) + "'";
    return "";
  }

  /// Carries out one grasp-turn-place; "" on success, else the named failure.
  std::string executeStep(const GraspPlan& plan) {
    Physics& physics = world_->physics();
    const HandSensors sensors(*controller_, physics);
    controller_->setOpening(plan.open_width, 0.6);
    if (std::string problem = move(plan.reach, speed_, angular_speed_); !problem.empty()) return problem;
    // Close by ramping the fingers' target (a step slams them into the object), then hold.
    constexpr int kCloseSteps = 25;
    for (int k = 1; k <= kCloseSteps; ++k) controller_->setOpening(plan.open_width * (1.0 - double(k) / kCloseSteps), 0.02);
    controller_->setOpening(0.0, 0.6);
    if (std::string problem = closedGraspProblem(sensors); !problem.empty()) return problem;
    if (std::string problem = move({{"lift", plan.lifted}}, push_speed_, angular_speed_); !problem.empty()) return problem;
    if (std::string problem = liftedGraspProblem(sensors); !problem.empty()) return problem;
    if (std::string problem = move({{"turn", plan.rotated}}, speed_, angular_speed_ * 0.5); !problem.empty()) return problem;
    if (std::string problem = move({{"place", plan.placed}}, push_speed_, angular_speed_); !problem.empty()) return problem;
    controller_->setOpening(plan.open_width, 0.8);
    if (std::string problem = move({{"retreat", plan.retreat}}, push_speed_, angular_speed_); !problem.empty()) return problem;
    park(plan.clear_height);
    physics.settle(2.0);
    return "";
  }

  // --- reach and cost ------------------------------------------------------

  MotionEstimate estimate(const std::vector<Waypoint>& waypoints, Joints& q) const {
    // Dense, as executed: a waypoint alone can be reachable on another IK branch than the path to it.
    const JointPlan motion = controller_->plan(waypoints, q, speed_, angular_speed_, true);
    if (!motion.reachable) return {false, 0.0, motion.reason};
    q = motion.segments.back().points.back();
    return {true, motion.cost, ""};
  }

  MotionEstimate estimatePush(const PushAction& action) const override {
    MotionEstimate result;
    for (const double share : {1.0, 0.75, 0.5, 0.0}) {
      Joints q = controller_->current();
      result = estimate(pushWaypoints(action, share * push_tilt_, settings_), q);
      if (result.reachable) break;
    }
    return result;
  }

  MotionEstimate estimateSupportChange(const SupportChangeAction& action) const override {
    if (action.task.tip) return {false, 0.0, kNoTip};
    if (!controller_->hasGripper()) return {false, 0.0, "unreachable: this arm has no gripper (gripper_actuators is empty)"};
    const std::vector<GraspPlan> steps = supportChangeSteps(action, settings_);
    if (!steps.front().problem.empty()) return {false, 0.0, steps.front().problem};
    MotionEstimate total{true, 0.0, ""};
    Joints q = controller_->current();
    for (const GraspPlan& step : steps) {
      std::vector<Waypoint> waypoints = allWaypoints(step);
      waypoints.push_back({"park", settings_.park});
      const MotionEstimate part = estimate(waypoints, q);
      if (!part.reachable) return part;
      total.path_cost += part.path_cost;
    }
    return total;
  }

  // --- outcome -----------------------------------------------------------

  ActionResult failure(const std::string& reason) {
    park(0.0);
    world_->physics().settle(1.0);
    log().warn(reason);
    return {false, reason, 0.0, Pose3::Identity()};
  }

  /// Straight up to `height` (at least the safe height), then to the park pose.
  void park(double height) {
    const Pose3 now = controller_->toolPose();
    const double z = std::max({height, settings_.safe_height, now.translation().z()});
    const std::vector<Waypoint> back = {{"up", makePose(now.linear(), Eigen::Vector3d(now.translation().x(), now.translation().y(), z))},
                                        {"park", settings_.park}};
    if (std::string problem = move(back, speed_, angular_speed_); !problem.empty())
      log().warn("could not return to the park pose: " + problem);
  }

  SimWorld* world_ = nullptr;
  WorldDisturbance disturbance_;  ///< ObjectDisturbance through the world (faulty_arm, tests)
  RobotControllerConfig controller_config_;
  std::unique_ptr<RobotController> controller_;
  PlanSettings settings_;
  double speed_ = 0.15, push_speed_ = 0.05, angular_speed_ = 1.2, push_tilt_ = 20.0 * kDeg;
};

}  // namespace

AOM_PLUGIN(arm, MjcfArm, "mjcf_arm")

}  // namespace aom::sim
