#pragma once
// Drives a robot arm composed into the world's MuJoCo model (mjcf_arm):
// inverse kinematics by damped least squares on MuJoCo's Jacobians, table
// collision checks of candidate configurations, and execution of joint
// trajectories through the model's position actuators with gravity
// compensation, contacts and gravity on. MuJoCo stays in robot_controller.cpp.
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <aom/types.hpp>

#include "manipulation_plans.hpp"
#include "physics.hpp"

namespace aom::sim {

using Joints = Eigen::VectorXd;

struct RobotControllerConfig {
  std::vector<std::string> joints;  ///< the arm's joints, base to wrist
  std::string tool_site;            ///< the end-effector site, or empty to use `tool_body`
  std::string tool_body;
  Pose3 T_frame_tool = Pose3::Identity();   ///< tool point G in the site/body frame
  std::vector<std::string> gripper_actuators;  ///< ctrl over their range maps linearly to 0..max_opening
  double max_opening = 0.08;
  double position_tolerance = 1e-3;  ///< m
  double angle_tolerance = 0.01;     ///< rad
  int ik_iterations = 200;
  int ik_restarts = 6;
  double joint_speed = 1.0;          ///< rad/s, the fastest joint
  double table_penetration = 0.0;    ///< m; a robot link deeper in the table top hits it
  std::vector<double> joint_weights; ///< path-cost weight per joint
};

/// A Cartesian segment turned into joints: dense points along the straight line.
struct JointSegment {
  const char* name = "";
  std::vector<Joints> points;
  double duration = 0.0;  ///< seconds
};

struct JointPlan {
  bool reachable = false;
  std::string reason;  ///< why not: names the waypoint and the cause
  double cost = 0.0;   ///< weighted joint-space path length
  std::vector<JointSegment> segments;
};

class RobotController {
 public:
  /// Throws ConfigError naming the key ("joints", "tool_site", ...) when a name is not in the model.
  RobotController(Physics& physics, const RobotControllerConfig& config);
  ~RobotController();
  RobotController(const RobotController&) = delete;
  RobotController& operator=(const RobotController&) = delete;

  int jointCount() const { return int(joint_ids_.size()); }
  Joints current() const;
  Pose3 toolPose(const Joints& q) const;
  Pose3 toolPose() const { return toolPose(current()); }
  Joints lowerLimits() const { return lower_; }
  Joints upperLimits() const { return upper_; }

  /// Joint angles within the limits that put the tool at T_W_G within the
  /// tolerances, from `seed` and deterministic restarts; nullopt when none.
  std::optional<Joints> solve(const Pose3& T_W_G, const Joints& seed) const;
  /// The robot geom that would touch the table in configuration q, or "".
  std::string tableContact(const Joints& q) const;

  /// Waypoint by waypoint from `start` (each solved seeded by the previous);
  /// with `dense`, every straight segment is also sampled for execution.
  JointPlan plan(const std::vector<Waypoint>& waypoints, const Joints& start, double speed, double angular_speed,
                 bool dense) const;

  /// Runs the segment through the position actuators, then holds 0.2 s.
  MotionReport execute(const JointSegment& segment);
  /// Puts the arm at q at once (before the first settle only) and holds it there.
  void setConfiguration(const Joints& q);
  /// Drives the gripper to `opening` (m) over `seconds`.
  MotionReport setOpening(double opening, double seconds);
  double opening() const;  ///< metres, from the finger joints over their ranges
  bool hasGripper() const { return !gripper_actuators_.empty(); }
  /// Keeps holding the current targets while the physics runs.
  MotionReport hold(double seconds);

 private:
  using Jacobian = Eigen::Matrix<double, 6, Eigen::Dynamic>;
  /// Of the tool point, arm columns only; after toolPose() put the scratch data there.
  Jacobian toolJacobian(const Eigen::Vector3d& point_W) const;
  Joints limitAwareStep(Jacobian J, const Eigen::Matrix<double, 6, 1>& error, const Joints& q) const;
  std::string sampleProblem(const Joints& q, const std::optional<Joints>& next, const char* waypoint, bool on_the_way,
                            bool dense) const;
  void stepHolding(MotionReport& report, const Joints* velocity = nullptr);
  double weightedDistance(const Joints& a, const Joints& b) const;

  Physics& physics_;
  RobotControllerConfig config_;
  std::vector<int> joint_ids_, qpos_adr_, dof_adr_, actuators_, gripper_actuators_;
  int site_ = -1, body_ = -1;
  Joints lower_, upper_, weights_;
  struct Scratch;
  std::unique_ptr<Scratch> scratch_;
};

}  // namespace aom::sim
