#pragma once
// The 17 candidate support changes of the method and 4 tips, each scored from simulated
// views of the voxel map (overlap and new surface) and the feasibility
// plugins (grasp through S1, stability on S2), pushability on the new support
// and the arm's path cost; and when to stop.
#include <ostream>
#include <string>
#include <vector>

#include <aom/arm.hpp>
#include <aom/grasp_evaluator.hpp>
#include <aom/stability_checker.hpp>
#include <aom/task_scorer.hpp>

#include "aom/planning/voxel_map.hpp"

namespace aom::planning {

/// +X-X, +X+Z, -X+X, -X+Z, +Y-Y, +Y+Z, -Y+Y, -Y+Z, +Z+X, +Z-X, +Z+Y, +Z-Y,
/// +X+X, -X-X, +Y+Y, -Y-Y, +Z+Z: the method's order; then the four tips
/// tip+X-X, tip-X+X, tip+Y-Y, tip-Y+Y (SupportTask::tip), for objects the
/// gripper cannot hold.
const std::vector<SupportTask>& candidateTasks();

/// Horizontal box axis (0 = x, 1 = y) the gripper closes along for a task:
/// not the approach axis and not the support axis; the narrower when both
/// x and y qualify. The object turns about it. -1 when none qualifies.
int closingAxis(const SupportTask& task, const Eigen::Vector3d& extents);

/// Rotation of the box frame by the support change: about the closing axis,
/// by the angle that turns S2's outward normal to -z (a half turn for +Z+Z).
/// Identity when the task has no closing axis.
Eigen::Matrix3d supportChangeRotation(const SupportTask& task, const Eigen::Vector3d& extents);

struct CandidateSettings {
  /// Virtual cameras per simulated loop: one per expected push step.
  double expected_push_deg = 15.0;
  /// Ray spacing at the object in voxels (1 = one ray per voxel).
  double rays_per_voxel = 1.0;
  /// Pushability: the narrower side of the footprint on the new support, m.
  double min_push_width = 0.04;
  /// Pushability: height over the narrower footprint side on the new support;
  /// taller stances tip over when pushed round.
  double max_height_ratio = 1.5;
  /// The height ratio of the stance the object was just pushed round on (0:
  /// none). A stance no taller than that one is accepted above
  /// max_height_ratio: this run has shown pushes turn the object at it (the
  /// mustard bottle stands at 2.9; lying on its edge, 1.6, was refused).
  double proven_height_ratio = 0.0;
  /// Tips: the table friction the push relies on. A push at height h tips
  /// the object over an edge at horizontal distance d from its centre of mass
  /// only when d / h is below the friction; above it the object slides.
  double tip_friction = 0.3;
};



/// Everything the candidates are evaluated from. The real camera's pose
/// gives the distance and elevation of the virtual cameras.
struct PlanningScene {
  const PointCloud* model_W = nullptr;  ///< the model so far, table frame
  Obb obb;                              ///< its upright OBB
  const VoxelMap* map = nullptr;        ///< labelled (labelOcplane done)
  Pose3 T_W_camera = Pose3::Identity();
  Intrinsics intrinsics;
  double quality = 1.0;                 ///< registration quality of the model so far, [0, 1]
};

/// The box's motion by a tip (task.tip): a quarter turn about its bottom edge
/// on the S2 side, which puts S2 on the table.
Pose3 tipMotion(const Obb& obb, const SupportTask& task);

/// Whether a tip (task.tip) can turn the object onto task.support: the
/// centre of mass close enough to the edge it tips over for tip_friction,
/// model surface on S1 at the push height, and the landed box still within
/// the camera's image. The score falls from 1 as d / h nears tip_friction.
/// Used in place of the grasp factor.
Feasibility tipFeasibility(const PlanningScene& scene, const SupportTask& task, const Eigen::Vector3d& centre_of_mass_W,
                           const CandidateSettings& settings);

/// The plugins that judge a candidate. `motion` may be null (no cost model:
/// every change counts as reachable at cost 0).
struct PlanningPlugins {
  GraspEvaluator* grasp_evaluator = nullptr;
  StabilityChecker* stability_checker = nullptr;
  TaskScorer* task_scorer = nullptr;
  const MotionCostModel* motion = nullptr;
};

struct CandidateEvaluation {
  TaskFactors factors;
  double theta = 0.0;
  ViewHits hits;
  int views = 0;
};

/// Every candidate with its factors and Θ, in candidateTasks() order.
/// Throws InvalidInputError when the scene or a plugin is missing.
std::vector<CandidateEvaluation> evaluateCandidates(const PlanningScene& scene, const PlanningPlugins& plugins,
                                                    const CandidateSettings& settings = {});

/// The candidates with Θ > 0 in the order they are tried: the grasped ones
/// by falling Θ (the first of equals first), then the tips by falling Θ. A
/// tip is the fallback for objects the gripper cannot hold: it throws the
/// object onto its new side, and a flat one tipped over showed its sides to
/// the camera too little to be pushed round (the YCB cracker box).
std::vector<std::size_t> attemptOrder(const std::vector<CandidateEvaluation>& candidates);

/// Why no candidate is valid, from the planner's own reasons: how many fail
/// each factor first (grasp or tip, stance, pushability, reach, the scorer's
/// gate), each with one example ("of the 21 candidates, 9 fail the grasp
/// (+X-X: 0.211 m across the fingers ...), ...").
std::string whyNoCandidate(const std::vector<CandidateEvaluation>& candidates);

/// The first of attemptOrder(); -1 when every Θ is 0.
int bestCandidate(const std::vector<CandidateEvaluation>& candidates);

/// The virtual cameras of one candidate, in the grid frame, and the table
/// plane after the change (for castViews' clip plane).
struct SimulatedLoop {
  std::vector<VirtualView> views;
  Eigen::Vector4d table_plane_G = Eigen::Vector4d::Zero();
};
SimulatedLoop simulatedLoop(const PlanningScene& scene, const SupportTask& task, const CandidateSettings& settings);

struct TerminationSettings {
  std::int64_t min_ocplane_voxels = 30;  ///< complete when fewer unseen-surface voxels remain
  double complete_ocplane_fraction = 0.001;  ///< ... or when they are at most this share of the map
  int max_loops = 6;                     ///< rotation loops, the first included
};

struct TerminationDecision {
  bool stop = false;
  std::string reason;
};

/// True when the unseen surface left is below either threshold.
bool isComplete(const VoxelCounts& counts, const TerminationSettings& settings);

/// Stop when the ocplane voxels fall below the thresholds (complete), when every Θ is 0,
/// or when `loops_done` reached the limit; the reason says which.
TerminationDecision decideTermination(const std::vector<CandidateEvaluation>& candidates, const VoxelCounts& counts,
                                      int loops_done, const TerminationSettings& settings = {});

/// The run's tasks.csv: one row per candidate of every loop with each factor and Θ.
void writeTasksCsvHeader(std::ostream& out);
void writeTasksCsvRows(std::ostream& out, int loop, const std::vector<CandidateEvaluation>& candidates);

}  // namespace aom::planning
