#include "manipulation_plans.hpp"

#include <algorithm>
#include <cmath>

namespace aom::sim {

Eigen::Matrix3d gripperRotation(const Eigen::Vector3d& approach, const Eigen::Vector3d& closing) {
  const Eigen::Vector3d z = approach.normalized();
  const Eigen::Vector3d y = (closing - closing.dot(z) * z).normalized();
  Eigen::Matrix3d R;
  R << y.cross(z), y, z;
  return R;
}

Pose3 makePose(const Eigen::Matrix3d& R, const Eigen::Vector3d& t) {
  Pose3 p = Pose3::Identity();
  p.linear() = R;
  p.translation() = t;
  return p;
}

/// The closed fingers stand side by side across the push (the closing axis
/// horizontal and across it), tilted by `tilt` about that axis so the tips
/// lead. The leading edge of the tips meets the face at the contact point;
/// the palm (wider than the fingers along the push) stays behind and above
/// it. With the closing axis along the push, as before, the palm overhung the
/// face by ~8 cm at ~0.13 m and pushed (and tipped) any object taller than
/// that; untilted, it still leads the fingers by 1 cm.
std::vector<Waypoint> pushWaypoints(const PushAction& a, double tilt, const PlanSettings& s) {
  const Eigen::Vector3d dir = Eigen::Vector3d(a.direction_W.x(), a.direction_W.y(), 0.0).normalized();
  const Eigen::Vector3d up_W = Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d approach = -std::cos(tilt) * up_W + std::sin(tilt) * dir;
  const Eigen::Matrix3d R = gripperRotation(approach, up_W.cross(dir));
  // Tool frame x points against the push: the tips' leading edge is at -x, their lowest (trailing) edge at +x.
  const Eigen::Vector3d lead = R * Eigen::Vector3d(-s.finger_width / 2, 0, 0);
  Eigen::Vector3d tool = a.contact_W - lead;
  tool.z() = std::max(tool.z(), 0.004 + lead.z());  // the trailing edge lies lead.z() below the tool point
  const Eigen::Vector3d pre = tool - dir * s.clearance;
  const Eigen::Vector3d end = pre + dir * (s.clearance + a.distance);
  const Eigen::Vector3d back = end - dir * s.clearance;
  // The free-space moves pass above the top the camera saw: from the park
  // pose down to 'above the push' a gripper at the configured safe_height
  // (0.2 m) swept through a 262 mm spray bottle and knocked it over.
  const Eigen::Vector3d up(0, 0, std::max(s.safe_height, a.object_top + kTopClearance));
  return {{"above the push", makePose(R, Eigen::Vector3d(pre.x(), pre.y(), 0) + up)},
          {"before contact", makePose(R, pre)},
          {"push", makePose(R, end), s.slow_scale},
          {"back off", makePose(R, back)},
          {"lift", makePose(R, Eigen::Vector3d(back.x(), back.y(), 0) + up)},  // straight up, clear of the face
          {"park", s.park}};
}

GraspPlan graspPlan(const SupportChangeAction& action, const PlanSettings& s) {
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
  if (closing_axis < 0) {
    plan.problem = "unreachable: no horizontal closing axis for task " + action.task.name();
    return plan;
  }
  if (obb.extents[closing_axis] > s.max_opening - 0.01) {
    plan.problem = "unreachable: the object is " + std::to_string(obb.extents[closing_axis]) +
                   " m wide across the fingers; the gripper opens to " + std::to_string(s.max_opening) + " m";
    return plan;
  }
  const Eigen::Vector3d n1 = R_W_B * n1_B, closing = (s.flip_hand ? -1.0 : 1.0) * R_W_B.col(closing_axis);
  plan.support_normal_W = R_W_B * n2_B;
  plan.open_width = std::min(s.max_opening, obb.extents[closing_axis] + 0.04);

  // Finger tips reach into the object from the approach side, by up to 70 % of
  // the finger and to 5 mm short of its far side: a 31 mm tuna can grasped from
  // above only to its middle slipped out of 15 mm of finger when lifted.
  const double half_depth = obb.extents[approach_axis] / 2;
  const double depth = std::max(0.0, std::min(0.7 * s.finger_length, 2.0 * half_depth - 0.005));
  const Eigen::Vector3d g_B = n1_B * (half_depth - depth);
  Eigen::Vector3d g = obb.T_W_B * g_B;
  // The fingers' lowest edge stays 5 mm above the table: the tips from above,
  // half a finger's width below the tool point from the side.
  const double sideways = std::sqrt(std::max(0.0, 1.0 - n1.z() * n1.z()));
  g.z() = std::max(g.z(), 0.005 + 0.5 * s.finger_width * sideways);
  const Eigen::Matrix3d R_grasp = gripperRotation(-n1, closing);
  plan.grasp = makePose(R_grasp, g);
  const Eigen::Vector3d pre = g + n1 * (0.06 + s.clearance);
  // Free-space moves pass 6 cm above the object's top, now and after the change.
  const double top_now = obb.T_W_B.translation().z() + 0.5 * std::abs((R_W_B * obb.extents).z());
  plan.clear_height = std::max({s.safe_height, top_now + 0.06, obb.extents[support_axis] + 0.06});
  plan.reach = {{"above the grasp", makePose(R_grasp, Eigen::Vector3d(pre.x(), pre.y(), std::max(pre.z(), plan.clear_height)))},
                {"before the grasp", makePose(R_grasp, pre)},
                {"grasp", plan.grasp, s.slow_scale}};

  const double lift = 0.5 * obb.extents.norm() + 0.03;
  plan.lifted = makePose(R_grasp, g + Eigen::Vector3d(0, 0, lift));
  // Rotate about the closing axis so that the support side faces down.
  const Eigen::Vector3d axis = closing.normalized();
  const Eigen::Vector3d from = plan.support_normal_W, to = -Eigen::Vector3d::UnitZ();
  const double angle = std::atan2(axis.dot(from.cross(to)), from.dot(to));
  const Eigen::Matrix3d R_rot = Eigen::AngleAxisd(angle, axis).toRotationMatrix();
  plan.rotated = makePose(R_rot * R_grasp, plan.lifted.translation());
  if (plan.rotated.linear().col(2).z() > 0.3) {
    plan.problem = "needs two steps: in one the palm would end under the object";
    return plan;
  }
  // After the turn the support face lies this far below the tool point.
  const double below = obb.extents[support_axis] / 2 - g_B.dot(n2_B);
  plan.placed = makePose(R_rot * R_grasp, Eigen::Vector3d(g.x(), g.y(), below + kPlaceGap));
  const Eigen::Vector3d back = -(R_rot * R_grasp).col(2);
  plan.retreat = makePose(R_rot * R_grasp, plan.placed.translation() + back * 0.08 + Eigen::Vector3d(0, 0, 0.02));
  return plan;
}

std::vector<GraspPlan> supportChangeSteps(const SupportChangeAction& action, const PlanSettings& s) {
  GraspPlan single = graspPlan(action, s);
  if (single.problem.rfind("needs two steps", 0) != 0) return {single};
  for (int mid = 0; mid < 6; ++mid) {
    const auto middle = static_cast<ObbSide>(mid);
    const GraspPlan first = graspPlan({{action.task.approach, middle}, action.obb}, s);
    if (!first.problem.empty()) continue;
    SupportChangeAction next{{ObbSide::PosZ, action.task.support}, action.obb};
    next.obb.T_W_B = settledMotion(first) * action.obb.T_W_B;
    next.task.approach = sideFacingUp(next.obb);
    GraspPlan second = graspPlan(next, s);
    if (!second.problem.empty()) continue;
    second.support_normal_W = single.support_normal_W;  // the requested side, before the change
    return {first, second};
  }
  single.problem = "unreachable: no one- or two-step grasp puts " + std::string(toString(action.task.support)) +
                   " down from " + toString(action.task.approach);
  return {single};
}

std::vector<Waypoint> allWaypoints(const GraspPlan& plan) {
  std::vector<Waypoint> all = plan.reach;
  all.push_back({"lift", plan.lifted});
  all.push_back({"turn", plan.rotated});
  all.push_back({"place", plan.placed});
  all.push_back({"retreat", plan.retreat});
  return all;
}

// Without the drop the prior for registering the next loop stood 4 mm too
// high; ICP corrects that on a box, but on a flipped can only its round side
// overlaps the last loop and nothing constrains the axis.
Pose3 settledMotion(const GraspPlan& step) {
  Pose3 drop = Pose3::Identity();
  drop.translation().z() = -kPlaceGap;
  return drop * step.placed * step.grasp.inverse();
}

ObbSide sideFacingUp(const Obb& obb) {
  ObbSide best = ObbSide::PosZ;
  double best_z = -2.0;
  for (int i = 0; i < 6; ++i) {
    const double z = (obb.T_W_B.linear() * sideNormal(static_cast<ObbSide>(i))).z();
    if (z > best_z) best_z = z, best = static_cast<ObbSide>(i);
  }
  return best;
}

TipPlan tipPlan(const SupportChangeAction& action) {
  TipPlan plan;
  const Obb& obb = action.obb;
  const Eigen::Matrix3d R = obb.T_W_B.linear();
  const Eigen::Vector3d n1 = R * sideNormal(action.task.approach), n2 = R * sideNormal(action.task.support);
  if (std::abs(n1.z()) > 0.2 || n1.dot(n2) > -0.99) {
    plan.problem = "unreachable: a tip pushes a vertical side towards the opposite one; " + action.task.name() +
                   " is not such a pair in this box";
    return plan;
  }
  const Eigen::Vector3d dir = Eigen::Vector3d(-n1.x(), -n1.y(), 0.0).normalized();
  double height = 0.0;
  for (int i = 0; i < 3; ++i) height += std::abs(R(2, i)) * obb.extents[i];
  const Eigen::Vector3d centre = obb.T_W_B.translation();
  const double bottom = centre.z() - 0.5 * height;
  const double half = 0.5 * obb.extents[int(action.task.approach) / 2];
  plan.push.contact_W = centre - dir * half;
  plan.push.contact_W.z() = bottom + SupportTask::kTipPushHeight * height;
  plan.push.direction_W = dir;
  // The contact travels about h tan(a) until the centre passes over the edge
  // (a = atan(half / centre height)); a third more makes sure it falls.
  const double h = SupportTask::kTipPushHeight * height;
  plan.push.distance = std::min(0.2, 1.3 * h * half / (0.5 * height) + 0.01);
  plan.push.object_top = bottom + height;
  Eigen::Vector3d pivot = centre + dir * half;
  pivot.z() = bottom;
  const Eigen::Vector3d axis = dir.cross(-Eigen::Vector3d::UnitZ()).normalized();
  Pose3 turn = Pose3::Identity();
  turn.linear() = Eigen::AngleAxisd(M_PI / 2, axis).toRotationMatrix();
  turn.translation() = pivot - turn.linear() * pivot;
  plan.intended = turn;
  return plan;
}

}  // namespace aom::sim
