#pragma once
// The modelling pipeline: the inner loop (capture, segment, keypoint guess,
// registration, push, until one turn), loop optimisation, inter-loop
// registration, and the outer loop (OBB, voxel map, 17 candidates, Θ, support
// change) until nothing new can be seen. No ground truth reaches it: an
// Observer on the host side may look at the world when a frame is taken.
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <aom/arm.hpp>
#include <aom/camera.hpp>
#include <aom/features.hpp>
#include <aom/grasp_evaluator.hpp>
#include <aom/loop_optimizer.hpp>
#include <aom/mesher.hpp>
#include <aom/params.hpp>
#include <aom/push_planner.hpp>
#include <aom/registration.hpp>
#include <aom/segmenter.hpp>
#include <aom/stability_checker.hpp>
#include <aom/task_scorer.hpp>

#include "aom/core/pipeline_settings.hpp"
#include "aom/pipeline/checkpoint.hpp"
#include "aom/planning/candidates.hpp"
#include "aom/planning/voxel_map.hpp"

namespace aom::core {
class InstanceSet;
class RunLog;
}  // namespace aom::core

namespace aom::pipeline {

/// The `pipeline:` section (core::PipelineSettings, each key declared once in
/// core/pipeline_settings.cpp) and the planning library's settings made from
/// it; planning's own struct defaults never reach a run.
struct Settings : core::PipelineSettings {
  planning::VoxelMapSettings map;             ///< map_voxel, map_margin, map_carve_margin, map_max_mb
  planning::CandidateSettings candidates;     ///< expected_push_deg, min_push_width, max_height_ratio, tip_friction
  planning::TerminationSettings termination;  ///< min_ocplane_voxels, complete_ocplane_fraction, max_loops
};
Settings settingsFrom(const Params& pipeline_section);

/// The plugins of the run's slots. Every one but the mesher is required.
struct Plugins {
  Camera* camera = nullptr;
  Arm* arm = nullptr;
  Segmenter* segmenter = nullptr;
  Features* features = nullptr;
  Registration* registration = nullptr;
  LoopOptimizer* loop_optimizer = nullptr;
  PushPlanner* push_planner = nullptr;
  GraspEvaluator* grasp_evaluator = nullptr;
  StabilityChecker* stability_checker = nullptr;
  TaskScorer* task_scorer = nullptr;
  Mesher* mesher = nullptr;
};
/// Looks the slots up by kind name; throws Error naming every missing slot.
Plugins pluginsFrom(const core::InstanceSet& instances);

/// One kept frame of a rotation loop.
struct FrameRecord {
  int loop = 0;
  int index = 0;                    ///< within its loop
  std::uint64_t frame_index = 0;    ///< the camera's running number
  PointCloud object_W;              ///< segmented object, table frame when taken
  std::vector<Eigen::Vector3f> surroundings_W;  ///< table points around the object (free space for the map)
  Eigen::Vector3d camera_W = Eigen::Vector3d::Zero();
  Pose3 T_L_odometry = Pose3::Identity();  ///< chained pairwise registrations, loop frame L
  Pose3 T_L = Pose3::Identity();           ///< after loop optimisation
  double fitness = 1.0;                    ///< registration to the previous frame
  double yaw_deg = 0.0;                    ///< estimated turn since the previous frame
};

/// What one loop produced and decided.
struct LoopRecord {
  int loop = 0;
  std::vector<FrameRecord> frames;
  LoopSolution solution;
  double closure_before_deg = 0, closure_before_mm = 0, closure_after_deg = 0, closure_after_mm = 0;
  double turned_deg = 0.0;
  int pushes = 0;
  Pose3 T_M_L = Pose3::Identity();  ///< the loop frame in the model frame (inter-loop registration)
  bool inter_loop_global = false;
  double inter_loop_fitness = 1.0;
  double inter_loop_levelled_mm = 0.0;  ///< the model's support face moved onto the table by this much
  Obb obb;                           ///< of the model after this loop, table frame now
  Eigen::Vector3i map_dims = Eigen::Vector3i::Zero();
  planning::VoxelCounts counts;
  std::vector<planning::CandidateEvaluation> candidates;
  std::string chosen_task;          ///< "" when the run stopped after this loop
  double chosen_theta = 0.0;
  std::string support_change;       ///< what the arm reported
};

/// The camera's verdict on one arm action, with its evidence (verdicts.csv).
/// The arm reports only what it sensed; whether the object moved as intended
/// is judged here, from the frame captured after the action.
struct ActionVerdict {
  int loop = 0;
  std::string action;   ///< "push 7", "support change +Z+Y"
  std::string arm;      ///< the arm's own report
  std::string verdict;  ///< ok, arm failed, not registered, tipped, landed on another side, same side down, unrecognised
  double fitness = -1.0;           ///< registration fitness of the check; -1: none
  double tilt_deg = -1.0;          ///< how far the table normal turned (pushes); -1: not measured
  double height_change_mm = 0.0;   ///< top of the segmented object, after minus before (pushes)
  double yaw_deg = 0.0;            ///< the estimated turn about the table normal (pushes)
  std::string note;
};

struct Result {
  bool complete = false;            ///< stopped because nothing was left to see
  std::string stop_reason;
  std::vector<LoopRecord> loops;
  PointCloud model_M;               ///< fused model, model frame (frame 0 of loop 0)
  Pose3 T_W_M = Pose3::Identity();  ///< where the model frame is in the table frame at the end
  std::optional<TriangleMesh> mesh;
  double ocplane_fraction = 0.0;    ///< ocplane voxels / all voxels of the last map
  /// Seconds of the framework's own work by phase (frame, checkpoint, quality,
  /// merge, voxel_map, candidates, smoothing), outside the plugin calls, in
  /// this process only (a resumed run counts from the resume).
  std::map<std::string, double> framework_seconds;
};

/// One arm action as the pipeline asked for it and as the arm answered
/// (what a recording keeps in actions.jsonl and a replay gives back).
struct ActionRecord {
  enum class Type : std::uint8_t { Push, SupportChange };
  Type type = Type::Push;
  int loop = 0;     ///< 0-based loop the action belongs to (a support change: the loop it ends)
  int attempt = 0;  ///< push: pushes asked for before it in this loop; support change: 0, 1, ... per try
  PushAction push;                     ///< when type == Push
  SupportChangeAction support_change;  ///< when type == SupportChange
  ActionResult result;                 ///< what the arm reported
  double call_s = 0.0;                 ///< wall time of the arm call, seconds
};

/// Called on the host side; may read the world (evaluation), never feeds back.
class Observer {
 public:
  virtual ~Observer() = default;
  /// Every capture, kept or not (also the ones the segmenter rejected).
  virtual void onFrameCaptured(const RgbdFrame&) {}
  /// Every capture with what the segmenter made of it (found or not).
  virtual void onFrameSegmented(const RgbdFrame&, const Segmentation&) {}
  /// Every arm action, succeeded or not, right after the arm returned.
  virtual void onAction(const ActionRecord&) {}
  virtual void onFrameKept(const FrameRecord&) {}
  virtual void onLoopDone(const LoopRecord&) {}
};

/// Checkpoints (checkpoint.hpp): off, or written after every step; `resume`
/// continues from the run folder's checkpoint instead of starting anew.
struct CheckpointOptions {
  bool enabled = false;
  bool resume = false;
  HostState* host = nullptr;  ///< the host's part of every checkpoint; may be null
  /// Test hook: end the process (std::_Exit(kHaltExitCode)) right after the
  /// checkpoint of this step, as a kill would; 0 = never.
  int halt_after_steps = 0;
};
constexpr int kHaltExitCode = 75;

class Pipeline {
 public:
  Pipeline(const Plugins& plugins, const Settings& settings, core::RunLog& log, std::string run_directory,
           Observer* observer = nullptr, const CheckpointOptions& checkpoints = {});
  ~Pipeline();
  /// Runs to termination. Outputs that depend only on the pipeline (model.ply,
  /// loops.csv, tasks.csv, registration_quality.*, obb.json) are written to
  /// the run folder as they become available. A resumed run gives the result
  /// an uninterrupted one would have given (the plugins' states restored by
  /// the host). Throws Error when asked to resume without a usable checkpoint.
  Result run();
  /// Deletes the checkpoint once the host has written everything else.
  void discardCheckpoint();
  /// The watchdog's stop (core::Watchdog), on its own thread while the run's
  /// thread is blocked for good inside the plugin call that overran: the
  /// result so far with `reason` as stop reason, model.ply and obb.json
  /// written, no mesh (the mesher is a plugin call) and no new checkpoint (the
  /// last one, waited for, stays, so --resume repeats the step that overran).
  Result stopAfterOverrun(const std::string& reason);

 private:
  class Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace aom::pipeline
