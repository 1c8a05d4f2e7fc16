#pragma once
// The MuJoCo side of the simulated world: a table, the object as a free body
// with convex collision parts, and either a floating parallel-jaw gripper
// driven through a mocap weld, so that it moves the object only through
// contacts, or a robot arm composed in from its MJCF file (mjcf_arm).
// MuJoCo's headers stay inside the .cpp files; the raw model and data are
// reached through forward declarations by this library's robot controller.
#include <memory>
#include <random>
#include <string>
#include <vector>

#include <aom/state.hpp>

#include "object_model.hpp"

struct mjModel_;
struct mjData_;

namespace aom::sim {

struct GripperConfig {
  double max_opening = 0.15;     ///< metres between the finger pads, fully open
  double finger_length = 0.09;   ///< along the approach axis
  double finger_width = 0.025;   ///< across the approach and closing axes
  double finger_thickness = 0.012;
  double force_limit = 40.0;     ///< newtons per finger
  double friction = 1.0;         ///< rubber pads
};

/// A robot arm from an MJCF file, in the world instead of the floating gripper.
struct RobotConfig {
  std::string mjcf_path;               ///< empty: the floating gripper
  Pose3 T_W_base = Pose3::Identity();  ///< the model's world frame in the table frame
  /// Joints that get a position actuator (gain `actuator_kp`) when the model has none for them.
  std::vector<std::string> actuated_joints;
  double actuator_kp = 2000.0;
};

struct PhysicsConfig {
  Eigen::Vector2d table_size{1.2, 0.8};  ///< x, y, metres; top at z = 0
  double table_height = 0.75;            ///< top above the floor
  double table_friction = 0.4;
  double object_friction = 0.5;
  double object_mass = 0.5;
  Eigen::Vector3d object_start{0.0, 0.0, 0.0};  ///< x, y on the table and yaw (rad)
  double timestep = 0.002;
  double friction_jitter = 0.0;  ///< friction scaled by U(1-j, 1+j) per seed
  std::uint64_t seed = 0;
  GripperConfig gripper;
  Pose3 gripper_park = Pose3::Identity();  ///< where the gripper waits, out of the way
  RobotConfig robot;
};

/// Pose and box half extents of one gripper geom, for rendering.
struct GripperPart {
  Pose3 T_W_P = Pose3::Identity();
  Eigen::Vector3d half_extents = Eigen::Vector3d::Zero();
};

struct MotionReport {
  bool touched_object = false;  ///< the gripper (or robot) touched the object during the motion
  bool unstable = false;        ///< MuJoCo flagged the simulation as diverging
  double highest_contact = -1.0;  ///< metres above the table of the highest object-gripper contact; -1: none (debug log)
};

class Physics {
 public:
  Physics(const PhysicsConfig& config, const ObjectModel& object);
  ~Physics();
  Physics(const Physics&) = delete;
  Physics& operator=(const Physics&) = delete;

  /// Steps until the object rests (or `max_seconds` of simulated time pass).
  void settle(double max_seconds = 3.0);
  void advance(double seconds);
  double time() const;

  Pose3 objectPose() const;          ///< T_W_O
  double objectSpeed() const;        ///< linear speed plus 0.1 m/rad times angular speed
  // The floating gripper; with a robot these throw, and gripperParts() is empty.
  Pose3 gripperPose() const;         ///< tool point between the finger tips, z along the fingers
  double fingerOpening() const;      ///< metres between the pads
  std::vector<GripperPart> gripperParts() const;
  /// The vertical force (N) the gripper's or robot's bodies feel from their
  /// contacts now: what a tared wrist force/torque sensor reads as the load
  /// it carries. The squeeze of opposite fingers cancels out.
  double heldLoad() const;

  /// Puts the object at `T_W_O` at rest (mujoco_world's test disturbances only).
  void placeObject(const Pose3& T_W_O);

  /// Moves the gripper's target along a straight line (position and slerped
  /// orientation) at the given speeds while the physics runs, then lets it settle.
  MotionReport moveGripper(const Pose3& target, double speed, double angular_speed);
  /// Drives the fingers to `opening` and waits `seconds` for them to get there.
  MotionReport setOpening(double opening, double seconds = 0.6);
  /// Puts the gripper straight back to its park pose (no physics in between:
  /// for resets after a failed action only).
  void parkGripper();

  /// The whole simulation state (MuJoCo's data block and time), for resume:
  /// restored into a Physics built from the same config and object, stepping
  /// on gives bit-identical results.
  void saveState(StateWriter& out) const;
  void restoreState(StateReader& in);

  bool hasRobot() const { return !config_.robot.mjcf_path.empty(); }
  /// One physics step, noting contacts between the object and the gripper or robot.
  void step(MotionReport& report);
  /// The raw MuJoCo model and data, for this library's robot controller (robot_arm.cpp).
  const mjModel_* mujocoModel() const;
  mjData_* mujocoData();
  int tableGeom() const;      ///< geom id of the table top
  int robotRootBody() const;  ///< body id under which the robot hangs; -1 without one

  const PhysicsConfig& config() const { return config_; }
  std::string modelXml() const;  ///< the generated MJCF, for debugging

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  PhysicsConfig config_;
};

}  // namespace aom::sim
