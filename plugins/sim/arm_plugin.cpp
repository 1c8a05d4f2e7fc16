// sim_arm: pushes and support changes carried out by the world's floating
// gripper through physics; reachability and path cost from a Barrett WAM model.
#include <algorithm>
#include <cmath>
#include <random>
#include <sstream>

#include <aom/arm.hpp>
#include <aom/world.hpp>

#include "manipulation_plans.hpp"
#include "outcome/arm_sensors.hpp"
#include "sim_world.hpp"
#include "support_change.hpp"
#include "wam_kinematics.hpp"

namespace aom::sim {

namespace {

Eigen::Vector3d vector3(const std::vector<double>& v) { return {v[0], v[1], v[2]}; }

/// The floating gripper's finger encoders and its load, as a wrist sensor reads them.
class GripperSensors final : public ArmSensors {
 public:
  explicit GripperSensors(const Physics& physics) : physics_(physics) {}
  double fingerOpening() const override { return physics_.fingerOpening(); }
  double heldLoad() const override { return physics_.heldLoad(); }

 private:
  const Physics& physics_;
};

class SimArm final : public Arm, private MotionCostModel {
 public:
  static constexpr const char* kSummary = "world's floating gripper through physics; WAM 7-DoF reach and path cost";

  static ParamSchema parameters() {
    ParamSchema s;
    s.instance("world", "world", "world", "the mujoco_world whose gripper this arm drives");
    // Default: at the far table edge, opposite the camera, facing it. From there
    // the WAM reaches every push around the milk box and the 9 of its 17 support
    // changes that fit the gripper; from the near long side it reached none,
    // since it cannot point the hand away from itself at table height.
    s.reals("base_position", {0.6, 0.0, 0.3}, "m", "WAM shoulder (DH base frame) in the table frame").elements(3);
    s.real("base_yaw_deg", 180.0, "deg", "WAM base rotation about the table normal (180: facing -x)").range(-360, 360);
    s.real("tool_length", 0.18, "m", "WAM flange to the finger tips").range(0.0, 0.5);
    s.flag("check_reach", true, "refuse actions the WAM cannot reach (IK at every waypoint)");
    s.real("speed", 0.15, "m/s", "gripper speed in free space").range(0.01, 1.0);
    s.real("push_speed", 0.05, "m/s", "gripper speed while pushing or placing").range(0.005, 0.5);
    s.real("angular_speed", 1.2, "rad/s", "gripper rotation speed").range(0.05, 6.0);
    s.real("clearance", 0.03, "m", "distance kept before contact and after release").range(0.005, 0.2);
    s.real("safe_height", 0.2, "m", "lowest height of free-space moves above the table").range(0.05, 1.0);
    s.real("push_noise", 0.0, "m", "std of a random offset of every push contact (robustness runs)").range(0, 0.05);
    s.real("push_tilt_deg", 20.0, "deg", "pushing, the closed fingers lean this far from vertical with their tips "
                                         "leading, so that the palm stays behind the face they push").range(0, 45);
    return s;
  }

 protected:
  void onConfigure(const Params& params, Context& context) override {
    world_ = &simWorldOf(context.instance<World>(params.text("world")), "world", params.text("world"));
    disturbance_.attach(*world_);
    Pose3 base(Eigen::AngleAxisd(params.real("base_yaw_deg") * M_PI / 180, Eigen::Vector3d::UnitZ()));
    base.translation() = vector3(params.reals("base_position"));
    wam_ = std::make_unique<WamKinematics>(base, params.real("tool_length"));
    check_reach_ = params.flag("check_reach");
    speed_ = params.real("speed");
    push_speed_ = params.real("push_speed");
    angular_speed_ = params.real("angular_speed");
    clearance_ = params.real("clearance");
    safe_height_ = params.real("safe_height");
    push_noise_ = params.real("push_noise");
    push_tilt_ = params.real("push_tilt_deg") * M_PI / 180;
    rng_.seed(context.seed());
    if (check_reach_ && !reachableAnywhere())
      throw ConfigError("base_position", "from this base the WAM reaches no point above the table centre; move the base "
                                         "within ~0.9 m of the object");
  }

  const MotionCostModel* doMotionCost() const override { return this; }
  ObjectDisturbance* doDisturbance() override { return &disturbance_; }
  // The push-noise generator is the arm's own state; the gripper is in the physics.
  void onSaveState(StateWriter& out) const override {
    std::ostringstream text;
    text << rng_;
    out.put(text.str());
  }
  void onRestoreState(StateReader& in) override { std::istringstream(in.read<std::string>()) >> rng_; }

  ActionResult doPush(const PushAction& requested) override {
    PushAction action = requested;
    if (push_noise_ > 0.0) {
      std::normal_distribution<double> offset(0.0, push_noise_);
      action.contact_W += Eigen::Vector3d(offset(rng_), offset(rng_), 0.0);
    }
    if (std::string problem = executePush(pushPlan(action), 1.0, false); !problem.empty()) return failure(problem);
    return {true, "pushed", world_->physics().time(), Pose3::Identity()};
  }

  /// Runs a push plan and lets the scene settle; "" or the named failure.
  std::string executePush(const std::vector<Waypoint>& plan, double settle_s, bool support_change) {
    if (const MotionEstimate reach = estimatePath(plan); !reach.reachable) return reach.reason;
    {  // which of the tilts pushPlan() chose (debug log); plan[1] is 'before contact'
      const double tilt = std::acos(std::clamp(-plan[1].T_W_G.linear()(2, 2), -1.0, 1.0)) * 180 / M_PI;
      std::ostringstream line;
      line.precision(3);
      line << "push plan: fingers tilted " << tilt << " deg";
      log().debug(line.str());
    }
    Physics& physics = world_->physics();
    physics.setOpening(0.0, 0.3);
    FeltMotion during_push;
    for (const Waypoint& w : plan) {
      const MotionReport report = physics.moveGripper(w.T_W_G, speed_ * w.speed_scale, angular_speed_);
      if (report.unstable) return "physics unstable during '" + std::string(w.name) + "'";
      trace(w.name, report);
      if (&w == &plan.front()) {
        if (std::string problem = descentProblem({report.touched_object, false}, w.name, w.T_W_G.translation().z());
            !problem.empty())
          return problem;
      } else {
        during_push.contact |= report.touched_object;
      }
    }
    physics.settle(settle_s);
    trace("settled");
    world_->afterArmAction(support_change);
    // Whether the object turned, slid, tipped or left the table is the camera's call.
    return pushProblem(during_push.contact, "the gripper");
  }

  /// A tip: the push near the top of S1; which side ended down is the camera's call.
  ActionResult tipOver(const SupportChangeAction& action) {
    const TipPlan tip = tipPlan(action);
    if (!tip.problem.empty()) return failure(tip.problem);
    if (std::string problem = executePush(pushPlan(tip.push), 2.0, true); !problem.empty()) return failure(problem);
    return {true, "support changed: " + action.task.name(), world_->physics().time(), tip.intended};
  }

  ActionResult doChangeSupport(const SupportChangeAction& action) override {
    if (action.task.tip) return tipOver(action);
    const std::vector<GraspPlan> steps = supportChangeSteps(action);
    if (!steps.front().problem.empty()) return failure(steps.front().problem);
    for (const GraspPlan& step : steps)
      if (const MotionEstimate reach = estimatePath(allWaypoints(step)); !reach.reachable) return failure(reach.reason);
    return carryOutSupportChange(
        action, steps, *world_, [this](const GraspPlan& step) { return executeStep(step); },
        [this](const std::string& problem) { return failure(problem); });
  }

 private:
  // --- support changes -----------------------------------------------------

  /// The steps with the hand as planned, or turned half a turn about its
  /// approach when the WAM reaches only that.
  std::vector<GraspPlan> supportChangeSteps(const SupportChangeAction& action) const {
    PlanSettings settings = planSettings();
    std::vector<GraspPlan> steps = sim::supportChangeSteps(action, settings);
    if (!steps.front().problem.empty() || reachable(steps)) return steps;
    settings.flip_hand = true;
    std::vector<GraspPlan> flipped = sim::supportChangeSteps(action, settings);
    return flipped.front().problem.empty() && reachable(flipped) ? flipped : steps;
  }

  bool reachable(const std::vector<GraspPlan>& steps) const {
    for (const GraspPlan& step : steps)
      if (!estimatePath(allWaypoints(step)).reachable) return false;
    return true;
  }

  /// Carries out one grasp-turn-place; "" on success, else the named failure.
  std::string executeStep(const GraspPlan& plan) {
    Physics& physics = world_->physics();
    const GripperSensors sensors(physics);
    physics.setOpening(plan.open_width, 0.4);
    for (const Waypoint& w : plan.reach) {
      if (physics.moveGripper(w.T_W_G, speed_ * w.speed_scale, angular_speed_).unstable) return "physics unstable";
      trace(w.name);
    }
    // Close by ramping the fingers' target over 0.5 s, then hold. A step to 0
    // slammed the 50 g fingers at metres a second into the object: into a
    // mesh's hull (MuJoCo's MPR) so deep that they came out on the far side
    // (YCB cracker box and tomato can: opening -0.02, nothing grasped).
    constexpr int kCloseSteps = 25;
    for (int k = 1; k <= kCloseSteps; ++k) physics.setOpening(plan.open_width * (1.0 - double(k) / kCloseSteps), 0.02);
    physics.setOpening(0.0, 0.3);
    trace("closed");
    if (std::string problem = closedGraspProblem(sensors); !problem.empty()) return problem;
    physics.moveGripper(plan.lifted, push_speed_, angular_speed_);
    trace("lifted");
    if (std::string problem = liftedGraspProblem(sensors); !problem.empty()) return problem;
    physics.moveGripper(plan.rotated, speed_, angular_speed_ * 0.5);
    trace("turned");
    physics.moveGripper(plan.placed, push_speed_, angular_speed_);
    trace("placed");
    physics.setOpening(plan.open_width, 0.6);
    trace("released");
    physics.moveGripper(plan.retreat, push_speed_, angular_speed_);
    park(plan.clear_height);
    physics.settle(2.0);
    return "";
  }

  // --- plans -------------------------------------------------------------

  /// The push plan (below) with the largest tilt the WAM reaches: push_tilt,
  /// else 3/4 or 1/2 of it. Tips leaning towards the WAM's base are what it
  /// reaches least (at 20 deg it missed 8 of 37 pushes straight towards it, at
  /// 0 deg none); at 10 deg the palm still stays 6 mm behind the tips' edge.
  std::vector<Waypoint> pushPlan(const PushAction& a) const {
    std::vector<Waypoint> plan = pushPlan(a, push_tilt_);
    if (!check_reach_ || estimatePath(plan).reachable) return plan;
    for (const double share : {0.75, 0.5}) {
      std::vector<Waypoint> less = pushPlan(a, share * push_tilt_);
      if (estimatePath(less).reachable) return less;
    }
    return plan;
  }

  std::vector<Waypoint> pushPlan(const PushAction& a, double tilt) const { return pushWaypoints(a, tilt, planSettings()); }

  /// The shared plans' view of the floating gripper and this arm's settings.
  PlanSettings planSettings() const {
    const GripperConfig& gripper = world_->physics().config().gripper;
    PlanSettings s;
    s.max_opening = gripper.max_opening;
    s.finger_length = gripper.finger_length;
    s.finger_width = gripper.finger_width;
    s.clearance = clearance_;
    s.safe_height = safe_height_;
    s.slow_scale = push_speed_ / speed_;
    s.park = world_->physics().config().gripper_park;
    return s;
  }

  // --- reach and cost ------------------------------------------------------

  MotionEstimate estimatePath(const std::vector<Waypoint>& plan) const {
    if (!check_reach_) return {true, 0.0, ""};
    std::vector<Pose3> poses;
    for (const auto& w : plan)
      if (std::string(w.name) != "park") poses.push_back(w.T_W_G);
    const auto path = wam_->path(poses, WamKinematics::home());
    if (!path.reachable)
      return {false, 0.0, std::string("unreachable: the WAM has no joint solution for '") + plan[path.failed_waypoint].name + "'"};
    return {true, path.cost, ""};
  }

  MotionEstimate estimatePush(const PushAction& action) const override { return estimatePath(pushPlan(action)); }
  MotionEstimate estimateSupportChange(const SupportChangeAction& action) const override {
    if (action.task.tip) {
      const TipPlan tip = tipPlan(action);
      if (!tip.problem.empty()) return {false, 0.0, tip.problem};
      return estimatePath(pushPlan(tip.push));
    }
    const std::vector<GraspPlan> steps = supportChangeSteps(action);
    if (!steps.front().problem.empty()) return {false, 0.0, steps.front().problem};
    MotionEstimate total{true, 0.0, ""};
    for (const GraspPlan& step : steps) {
      const MotionEstimate estimate = estimatePath(allWaypoints(step));
      if (!estimate.reachable) return estimate;
      total.path_cost += estimate.path_cost;
    }
    return total;
  }

  bool reachableAnywhere() const {
    const Eigen::Matrix3d down = gripperRotation(-Eigen::Vector3d::UnitZ(), Eigen::Vector3d::UnitX());
    for (const double z : {0.1, 0.2, 0.3})
      if (wam_->inverse(makePose(down, Eigen::Vector3d(0, 0, z)), WamKinematics::home())) return true;
    return false;
  }

  // --- outcome -----------------------------------------------------------

  /// What the hand senses after a phase: where it is, its opening, the load
  /// it carries and the highest contact of the phase's motion (debug log).
  void trace(const char* phase, const MotionReport& report = {}) const {
    const Physics& physics = world_->physics();
    std::ostringstream line;
    line.precision(3);
    line << phase << ": gripper at " << physics.gripperPose().translation().transpose() << ", opening "
         << physics.fingerOpening() << ", load " << physics.heldLoad() << " N";
    if (report.touched_object) line << ", contact up to " << report.highest_contact << " m";
    log().debug(line.str());
  }

  ActionResult failure(const std::string& reason) {
    park(0.6);
    world_->physics().settle(1.0);
    log().warn(reason);
    return {false, reason, 0.0, Pose3::Identity()};
  }

  /// Straight up to `height` (default: the safe height), then to the park pose.
  void park(double height = 0.0) {
    Physics& physics = world_->physics();
    const Pose3 now = physics.gripperPose();
    const double z = std::max({height, safe_height_, now.translation().z()});
    physics.moveGripper(makePose(now.linear(), Eigen::Vector3d(now.translation().x(), now.translation().y(), z)), speed_,
                        angular_speed_);
    physics.moveGripper(physics.config().gripper_park, speed_, angular_speed_);
  }

  SimWorld* world_ = nullptr;
  WorldDisturbance disturbance_;  ///< ObjectDisturbance through the world (faulty_arm, tests)
  std::unique_ptr<WamKinematics> wam_;
  bool check_reach_ = true;
  double speed_ = 0.15, push_speed_ = 0.05, angular_speed_ = 1.2, clearance_ = 0.03, safe_height_ = 0.2, push_noise_ = 0.0;
  double push_tilt_ = 20.0 * M_PI / 180;
  std::mt19937_64 rng_;
};

}  // namespace

AOM_PLUGIN(arm, SimArm, "sim_arm")

}  // namespace aom::sim
