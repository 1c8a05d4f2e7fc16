#pragma once
// Kinematics of the 7-DoF Barrett WAM from its published DH parameters,
// solved with orocos-kdl. Used by sim_arm for reachability and path cost;
// KDL stays inside wam_kinematics.cpp.
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <aom/types.hpp>

namespace aom::sim {

using JointVector = Eigen::Matrix<double, 7, 1>;

class WamKinematics {
 public:
  /// `T_W_base`: the arm's base in the table frame. `tool_length`: from the
  /// wrist flange (joint 7 frame) to the tool point along its z axis, metres.
  WamKinematics(const Pose3& T_W_base, double tool_length);
  ~WamKinematics();
  WamKinematics(WamKinematics&&) noexcept;
  WamKinematics& operator=(WamKinematics&&) noexcept;

  /// Tool pose in the table frame for joint angles q.
  Pose3 forward(const JointVector& q) const;

  /// Joint angles that put the tool at T_W_tool within 1 mm and 0.01 rad,
  /// inside the joint limits, starting the search from `seed` (and a few
  /// deterministic restarts). nullopt when none is found.
  std::optional<JointVector> inverse(const Pose3& T_W_tool, const JointVector& seed) const;

  /// Joint-space path length through the waypoints (each solved seeded by the
  /// previous solution, the first by `start`), weighted per joint
  /// (proximal joints heavier). nullopt plus the index of the first waypoint
  /// that has no solution.
  struct PathResult {
    bool reachable = false;
    double cost = 0.0;
    int failed_waypoint = -1;
    std::vector<JointVector> solution;
  };
  PathResult path(const std::vector<Pose3>& waypoints_W, const JointVector& start) const;

  static JointVector lowerLimits();
  static JointVector upperLimits();
  /// A comfortable configuration (elbow bent, tool pointing down) to seed from.
  static JointVector home();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace aom::sim
