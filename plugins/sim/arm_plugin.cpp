// sim_arm: pushes and support changes carried out by the world's floating
// gripper through physics; reachability and path cost from a Barrett WAM model.
#include <random>
#include <sstream>

#include <aom/arm.hpp>
#include <aom/world.hpp>

#include "sim_world.hpp"
#include "wam_kinematics.hpp"

namespace aom::sim {

namespace {

Eigen::Vector3d vector3(const std::vector<double>& v) { return {v[0], v[1], v[2]}; }

/// A gripper pose of a plan, named for messages.
struct Waypoint {
  const char* name;
  Pose3 T_W_G;
  double speed_scale = 1.0;
};

/// Gripper orientation with its fingers along `approach` and its closing axis along `closing`.
Eigen::Matrix3d gripperRotation(const Eigen::Vector3d& approach, const Eigen::Vector3d& closing) {
  const Eigen::Vector3d z = approach.normalized();
  const Eigen::Vector3d y = (closing - closing.dot(z) * z).normalized();
  Eigen::Matrix3d R;
  R << y.cross(z), y, z;
  return R;
}

Pose3 pose(const Eigen::Matrix3d& R, const Eigen::Vector3d& t) {
  Pose3 p = Pose3::Identity();
  p.linear() = R;
  p.translation() = t;
  return p;
}

/// The plan of a support change in the table frame, from the estimated OBB.
struct GraspPlan {
  std::vector<Waypoint> reach;  ///< to the grasp
  Pose3 grasp, lifted, rotated, placed, retreat;
  double open_width = 0.0;
  double clear_height = 0.0;  ///< free-space moves above this, clear of the object in any pose
  Eigen::Vector3d support_normal_W;  ///< the side that must face down, before the change
  std::string problem;               ///< why no plan exists
};

/// The support side is released this far above the table.
constexpr double kPlaceGap = 0.004;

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
    const std::vector<Waypoint> plan = pushPlan(action);
    if (const MotionEstimate reach = estimatePath(plan); !reach.reachable) return failure(reach.reason);
    Physics& physics = world_->physics();
    const Pose3 before = physics.objectPose();
    physics.setOpening(0.0, 0.3);
    bool touched = false;
    for (const Waypoint& w : plan) {
      const MotionReport report = physics.moveGripper(w.T_W_G, speed_ * w.speed_scale, angular_speed_);
      touched |= report.touched_object;
      if (report.unstable) return failure("physics unstable during '" + std::string(w.name) + "'");
    }
    physics.settle(1.0);
    if (!touched) return failure("no contact: the gripper never touched the object");
    if (std::string problem = objectProblem(); !problem.empty()) return failure(problem);
    const Eigen::Vector3d down_O = before.linear().transpose() * -Eigen::Vector3d::UnitZ();
    if ((physics.objectPose().linear() * down_O).dot(-Eigen::Vector3d::UnitZ()) < std::cos(20.0 * M_PI / 180.0))
      return failure("object fell or tipped: it no longer stands on the side it stood on");
    return {true, "pushed", physics.time(), Pose3::Identity()};
  }

  ActionResult doChangeSupport(const SupportChangeAction& action) override {
    const std::vector<GraspPlan> steps = supportChangeSteps(action);
    if (!steps.front().problem.empty()) return failure(steps.front().problem);
    for (const GraspPlan& step : steps)
      if (const MotionEstimate reach = estimatePath(allWaypoints(step)); !reach.reachable) return failure(reach.reason);
    Physics& physics = world_->physics();
    // The side to put down, in the object's own frame (checked against the truth afterwards).
    const Eigen::Vector3d support_O =
        physics.objectPose().linear().transpose() * (action.obb.T_W_B.linear() * sideNormal(action.task.support));
    Pose3 intended = Pose3::Identity();
    for (const GraspPlan& step : steps) {
      if (std::string problem = executeStep(step); !problem.empty()) return failure(problem);
      intended = settledMotion(step) * intended;
    }
    if (std::string problem = onTableProblem(); !problem.empty()) return failure(problem);
    const Eigen::Vector3d down_now = physics.objectPose().linear() * support_O;
    if (down_now.dot(-Eigen::Vector3d::UnitZ()) < std::cos(25.0 * M_PI / 180.0))
      return failure("object fell or tipped: the requested side does not face the table");
    ActionResult result{true, "support changed: " + action.task.name() + (steps.size() > 1 ? " in two steps" : ""),
                        physics.time(), intended};
    return result;
  }

 private:
  // --- support changes -----------------------------------------------------

  /// One grasp-turn-place, or two when one would leave the palm under the
  /// object (a flip such as +Z+Z): first onto an intermediate side, then,
  /// grasped again from the new top, onto the requested one.
  std::vector<GraspPlan> supportChangeSteps(const SupportChangeAction& action) const {
    GraspPlan single = graspPlan(action);
    if (single.problem.rfind("needs two steps", 0) != 0) return {single};
    for (int mid = 0; mid < 6; ++mid) {
      const auto middle = static_cast<ObbSide>(mid);
      const GraspPlan first = graspPlan({{action.task.approach, middle}, action.obb});
      if (!first.problem.empty()) continue;
      SupportChangeAction next{{ObbSide::PosZ, action.task.support}, action.obb};
      next.obb.T_W_B = settledMotion(first) * action.obb.T_W_B;
      next.task.approach = sideFacingUp(next.obb);
      GraspPlan second = graspPlan(next);
      if (!second.problem.empty()) continue;
      second.support_normal_W = single.support_normal_W;  // the requested side, before the change
      return {first, second};
    }
    single.problem = "unreachable: no one- or two-step grasp puts " + std::string(toString(action.task.support)) +
                     " down from " + toString(action.task.approach);
    return {single};
  }

  /// Released kPlaceGap above the table, the object drops onto it: the motion
  /// from before the grasp to where it comes to rest, as far as the OBB tells
  /// (the prior for registering the next loop stood 4 mm too high without the
  /// drop; ICP corrects that on a box, but on a flipped can only its round
  /// side overlaps the last loop and nothing constrains the axis).
  static Pose3 settledMotion(const GraspPlan& step) {
    Pose3 drop = Pose3::Identity();
    drop.translation().z() = -kPlaceGap;
    return drop * step.placed * step.grasp.inverse();
  }

  static ObbSide sideFacingUp(const Obb& obb) {
    ObbSide best = ObbSide::PosZ;
    double best_z = -2.0;
    for (int i = 0; i < 6; ++i) {
      const double z = (obb.T_W_B.linear() * sideNormal(static_cast<ObbSide>(i))).z();
      if (z > best_z) best_z = z, best = static_cast<ObbSide>(i);
    }
    return best;
  }

  /// Carries out one grasp-turn-place; "" on success, else the named failure.
  std::string executeStep(const GraspPlan& plan) {
    Physics& physics = world_->physics();
    const double start_z = physics.objectPose().translation().z();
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
    if (physics.fingerOpening() < 0.005) return "grasp slipped: nothing between the fingers after closing";
    physics.moveGripper(plan.lifted, push_speed_, angular_speed_);
    trace("lifted");
    if (physics.objectPose().translation().z() < start_z + 0.02) return "grasp slipped: the object stayed on the table when lifted";
    physics.moveGripper(plan.rotated, speed_, angular_speed_ * 0.5);
    trace("turned");
    physics.moveGripper(plan.placed, push_speed_, angular_speed_);
    trace("placed");
    physics.setOpening(plan.open_width, 0.6);
    trace("released");
    physics.moveGripper(plan.retreat, push_speed_, angular_speed_);
    park(plan.clear_height);
    physics.settle(2.0);
    return onTableProblem();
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

  /// A push: the closed fingers side by side across the push direction (the
  /// closing axis horizontal and across it), tilted by `tilt` about that
  /// axis so the tips lead. The leading edge of the tips meets the face at the
  /// contact point; the palm (wider than the fingers along the push) stays
  /// behind and above it. With the closing axis along the push, as before, the
  /// palm overhung the face by ~8 cm at ~0.13 m and pushed (and tipped) any
  /// object taller than that; untilted, it still leads the fingers by 1 cm.
  std::vector<Waypoint> pushPlan(const PushAction& a, double tilt) const {
    const Eigen::Vector3d dir = Eigen::Vector3d(a.direction_W.x(), a.direction_W.y(), 0.0).normalized();
    const Eigen::Vector3d up_W = Eigen::Vector3d::UnitZ();
    const Eigen::Vector3d approach = -std::cos(tilt) * up_W + std::sin(tilt) * dir;
    const Eigen::Matrix3d R = gripperRotation(approach, up_W.cross(dir));
    const GripperConfig& gripper = world_->physics().config().gripper;
    // Tool frame x points against the push: the tips' leading edge is at -x, their lowest (trailing) edge at +x.
    const Eigen::Vector3d lead = R * Eigen::Vector3d(-gripper.finger_width / 2, 0, 0);
    Eigen::Vector3d tool = a.contact_W - lead;
    tool.z() = std::max(tool.z(), 0.004 + lead.z());  // the trailing edge lies lead.z() below the tool point
    const Eigen::Vector3d pre = tool - dir * clearance_;
    const Eigen::Vector3d end = pre + dir * (clearance_ + a.distance);
    const Eigen::Vector3d back = end - dir * clearance_;
    const Eigen::Vector3d up(0, 0, safe_height_);
    return {{"above the push", pose(R, Eigen::Vector3d(pre.x(), pre.y(), 0) + up)},
            {"before contact", pose(R, pre)},
            {"push", pose(R, end), push_speed_ / speed_},
            {"back off", pose(R, back)},
            {"lift", pose(R, Eigen::Vector3d(back.x(), back.y(), 0) + up)},  // straight up, clear of the face
            {"park", world_->physics().config().gripper_park}};
  }

  GraspPlan graspPlan(const SupportChangeAction& action) const {
    GraspPlan plan;
    const Obb& obb = action.obb;
    const Eigen::Matrix3d R_W_B = obb.T_W_B.linear();
    const Eigen::Vector3d n1_B = sideNormal(action.task.approach), n2_B = sideNormal(action.task.support);
    const int approach_axis = int(action.task.approach) / 2, support_axis = int(action.task.support) / 2;
    // The closing axis is horizontal (an OBB x or y axis), across the approach and the support normals.
    int closing_axis = -1;
    for (const int axis : {0, 1})
      if (axis != approach_axis && axis != support_axis &&
          (closing_axis < 0 || obb.extents[axis] < obb.extents[closing_axis]))
        closing_axis = axis;
    const GripperConfig& gripper = world_->physics().config().gripper;
    if (closing_axis < 0) {
      plan.problem = "unreachable: no horizontal closing axis for task " + action.task.name();
      return plan;
    }
    if (obb.extents[closing_axis] > gripper.max_opening - 0.01) {
      plan.problem = "unreachable: the object is " + std::to_string(obb.extents[closing_axis]) +
                     " m wide across the fingers; the gripper opens to " + std::to_string(gripper.max_opening) + " m";
      return plan;
    }
    const Eigen::Vector3d n1 = R_W_B * n1_B, closing = R_W_B.col(closing_axis);
    plan.support_normal_W = R_W_B * n2_B;
    plan.open_width = std::min(gripper.max_opening, obb.extents[closing_axis] + 0.04);

    // Finger tips reach into the object from the approach side, by up to 70 % of the finger.
    const double half_depth = obb.extents[approach_axis] / 2;
    const double depth = std::min(0.7 * gripper.finger_length, half_depth);
    const Eigen::Vector3d g_B = n1_B * (half_depth - depth);
    Eigen::Vector3d g = obb.T_W_B * g_B;
    g.z() = std::max(g.z(), gripper.finger_width / 2 + 0.005);
    const Eigen::Matrix3d R_grasp = gripperRotation(-n1, closing);
    plan.grasp = pose(R_grasp, g);
    const Eigen::Vector3d pre = g + n1 * (0.06 + clearance_);
    // Free-space moves pass 6 cm above the object's top, now and after the change.
    const double top_now = obb.T_W_B.translation().z() + 0.5 * std::abs((R_W_B * obb.extents).z());
    plan.clear_height = std::max({safe_height_, top_now + 0.06, obb.extents[support_axis] + 0.06});
    plan.reach = {{"above the grasp", pose(R_grasp, Eigen::Vector3d(pre.x(), pre.y(), std::max(pre.z(), plan.clear_height)))},
                  {"before the grasp", pose(R_grasp, pre)},
                  {"grasp", plan.grasp, push_speed_ / speed_}};

    const double lift = 0.5 * obb.extents.norm() + 0.03;
    plan.lifted = pose(R_grasp, g + Eigen::Vector3d(0, 0, lift));
    // Rotate about the closing axis so that the support side faces down.
    const Eigen::Vector3d axis = closing.normalized();
    const Eigen::Vector3d from = plan.support_normal_W, to = -Eigen::Vector3d::UnitZ();
    const double angle = std::atan2(axis.dot(from.cross(to)), from.dot(to));
    const Eigen::Matrix3d R_rot = Eigen::AngleAxisd(angle, axis).toRotationMatrix();
    plan.rotated = pose(R_rot * R_grasp, plan.lifted.translation());
    if (plan.rotated.linear().col(2).z() > 0.3) {
      plan.problem = "needs two steps: in one the palm would end under the object";
      return plan;
    }
    // After the turn the support face lies this far below the tool point.
    const double below = obb.extents[support_axis] / 2 - g_B.dot(n2_B);
    plan.placed = pose(R_rot * R_grasp, Eigen::Vector3d(g.x(), g.y(), below + kPlaceGap));
    const Eigen::Vector3d back = -(R_rot * R_grasp).col(2);
    plan.retreat = pose(R_rot * R_grasp, plan.placed.translation() + back * 0.08 + Eigen::Vector3d(0, 0, 0.02));
    return plan;
  }

  std::vector<Waypoint> allWaypoints(const GraspPlan& plan) const {
    std::vector<Waypoint> all = plan.reach;
    all.push_back({"lift", plan.lifted});
    all.push_back({"turn", plan.rotated});
    all.push_back({"place", plan.placed});
    all.push_back({"retreat", plan.retreat});
    return all;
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
      if (wam_->inverse(pose(down, Eigen::Vector3d(0, 0, z)), WamKinematics::home())) return true;
    return false;
  }

  // --- outcome -----------------------------------------------------------

  /// Where object and gripper are after a phase (debug log).
  void trace(const char* phase) const {
    const Physics& physics = world_->physics();
    std::ostringstream line;
    line.precision(3);
    line << phase << ": object at " << physics.objectPose().translation().transpose() << ", gripper at "
         << physics.gripperPose().translation().transpose() << ", opening " << physics.fingerOpening();
    log().debug(line.str());
  }

  std::string onTableProblem() const {
    const Pose3 T = world_->physics().objectPose();
    const Eigen::Vector2d half = world_->physics().config().table_size / 2;
    if (std::abs(T.translation().x()) > half.x() || std::abs(T.translation().y()) > half.y() || T.translation().z() < -0.02)
      return "object left the table";
    return "";
  }

  std::string objectProblem() const {
    if (std::string problem = onTableProblem(); !problem.empty()) return problem;
    if (world_->physics().objectSpeed() > 0.05) return "object fell or tipped: still moving after the push";
    return "";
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
    physics.moveGripper(pose(now.linear(), Eigen::Vector3d(now.translation().x(), now.translation().y(), z)), speed_,
                        angular_speed_);
    physics.moveGripper(physics.config().gripper_park, speed_, angular_speed_);
  }

  SimWorld* world_ = nullptr;
  std::unique_ptr<WamKinematics> wam_;
  bool check_reach_ = true;
  double speed_ = 0.15, push_speed_ = 0.05, angular_speed_ = 1.2, clearance_ = 0.03, safe_height_ = 0.2, push_noise_ = 0.0;
  double push_tilt_ = 20.0 * M_PI / 180;
  std::mt19937_64 rng_;
};

}  // namespace

AOM_PLUGIN(arm, SimArm, "sim_arm")

}  // namespace aom::sim
