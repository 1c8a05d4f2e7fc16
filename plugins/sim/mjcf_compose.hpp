#pragma once
// A robot's MJCF file, flattened so that the world's model can take it in:
// MuJoCo 2.2 has no model composition (mjSpec came in 3.2), and an <include>d
// file must be a <mujocoinclude>, which a robot's own model file is not.
#include <string>
#include <vector>

namespace aom::sim {

struct RobotMjcf {
  /// Top-level sections to put before the world's own: compiler (asset
  /// folders made absolute), size, default, asset, tendon, equality, contact,
  /// actuator, sensor, ... The robot's <option>, <visual>, <statistic> and
  /// <keyframe> are dropped: the world's physics settings rule, and a
  /// keyframe would not fit the world's larger state.
  std::string sections;
  /// The bodies of the robot's worldbody, to hang under the world's base body.
  /// Worldbody geoms, lights, sites and cameras (ground planes, scenery) are dropped.
  std::string bodies;
  /// Names of the bodies, hinge/slide joints (in file order) and actuated joints.
  std::vector<std::string> body_names, joint_names, actuated_joints;
  std::vector<std::string> actuator_names;  ///< of joint actuators, parallel to actuated_joints
  std::vector<std::string> notes;  ///< what was dropped or repaired, for the log
};

/// Reads `path` with its <include>s expanded as MuJoCo would (relative to the
/// main file's folder), makes meshdir/texturedir absolute and drops contact
/// exclusions naming bodies the file does not have (the UWARL WAM names its
/// mobile base's). Throws ConfigError("model", ...) when the file is unreadable.
RobotMjcf flattenRobotMjcf(const std::string& path);

/// <actuator> section with a position actuator (gain kp) for each joint in `joints`.
std::string positionActuators(const std::vector<std::string>& joints, double kp);

}  // namespace aom::sim
