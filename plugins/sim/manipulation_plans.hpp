#pragma once
// The Cartesian plans of pushes and support changes, in tool poses G (origin
// between the finger tips, +z from the palm towards the tips, y the closing
// axis), shared by the arms of this library: sim_arm moves the floating
// gripper through them, mjcf_arm turns them into joint trajectories by IK.
#include <string>
#include <vector>

#include <aom/types.hpp>

namespace aom::sim {

/// A tool pose of a plan, named for messages.
struct Waypoint {
  const char* name;
  Pose3 T_W_G;
  double speed_scale = 1.0;
};

/// What the plans need to know about the tool and the arm's habits.
struct PlanSettings {
  double max_opening = 0.15;    ///< metres between the finger pads, fully open
  double finger_length = 0.09;  ///< along the approach axis
  double finger_width = 0.025;  ///< across the approach and closing axes
  double clearance = 0.03;      ///< distance kept before contact and after release
  double safe_height = 0.2;     ///< lowest height of free-space moves
  double slow_scale = 1.0 / 3;  ///< push speed / free-space speed
  Pose3 park = Pose3::Identity();
  /// The hand turned half a turn about its approach axis: the same grasp for
  /// the two symmetric fingers, another pose for the arm's joints to reach.
  bool flip_hand = false;
};

/// The plan of a support change in the table frame, from the estimated OBB.
struct GraspPlan {
  std::vector<Waypoint> reach;  ///< to the grasp
  Pose3 grasp, lifted, rotated, placed, retreat;
  double open_width = 0.0;
  double clear_height = 0.0;         ///< free-space moves above this, clear of the object in any pose
  Eigen::Vector3d support_normal_W;  ///< the side that must face down, before the change
  std::string problem;               ///< why no plan exists
};

/// Free-space moves of a push pass this far above the object's top.
constexpr double kTopClearance = 0.05;

/// The support side is released this far above the table.
constexpr double kPlaceGap = 0.004;

/// Tool orientation with its fingers along `approach` and its closing axis along `closing`.
Eigen::Matrix3d gripperRotation(const Eigen::Vector3d& approach, const Eigen::Vector3d& closing);
Pose3 makePose(const Eigen::Matrix3d& R, const Eigen::Vector3d& t);

/// A push with the closed fingers side by side across the push direction,
/// tilted by `tilt` (rad) so the tips lead: above, down, push, back off, up, park.
std::vector<Waypoint> pushWaypoints(const PushAction& action, double tilt, const PlanSettings& settings);

/// One grasp-turn-place, or the reason there is none ("needs two steps: ..."
/// when the palm would end under the object).
GraspPlan graspPlan(const SupportChangeAction& action, const PlanSettings& settings);

/// One grasp-turn-place, or two with a re-grasp from the new top when one
/// would leave the palm under the object; the first plan's problem says why none.
std::vector<GraspPlan> supportChangeSteps(const SupportChangeAction& action, const PlanSettings& settings);

/// The reach waypoints followed by lift, turn, place and retreat.
std::vector<Waypoint> allWaypoints(const GraspPlan& plan);

/// The object's motion from before the grasp to where it rests after the
/// release kPlaceGap above the table, as far as the OBB tells.
Pose3 settledMotion(const GraspPlan& step);

ObbSide sideFacingUp(const Obb& obb);

/// A tip (SupportTask::tip): the push on S1 near its top, away from it, far
/// enough that the OBB centre passes over the bottom edge on the S2 side, and
/// the object's motion when it lands on S2 (a quarter turn about that edge).
struct TipPlan {
  PushAction push;
  Pose3 intended = Pose3::Identity();
  std::string problem;  ///< why there is no tip plan
};
TipPlan tipPlan(const SupportChangeAction& action);

}  // namespace aom::sim
