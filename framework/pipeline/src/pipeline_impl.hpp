#pragma once
// Pipeline::Impl, the two loops of the method (pipeline.hpp,
// docs/architecture.md), defined in parts: pipeline.cpp (the run and the
// outer loop's control), inner_loop.cpp (one rotation: capture, push,
// register, keep), loop_closure.cpp (a loop's closure and its quality
// figures), outer_loop.cpp (merge, plan, support change) and run_state.cpp
// (what a checkpoint holds, saved and restored by one list of fields).
#include "aom/pipeline/pipeline.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <future>
#include <numeric>
#include <sstream>

#include <aom/errors.hpp>
#include <aom/text.hpp>

#include "aom/core/run_log.hpp"
#include "aom/perception/inter_loop.hpp"
#include "aom/perception/model.hpp"
#include "aom/pipeline/outputs.hpp"
#include "action_checks.hpp"
#include "state_codec.hpp"
#include "aom/planning/obb.hpp"

namespace aom::pipeline {

constexpr double kDeg = M_PI / 180.0;
using Clock = std::chrono::steady_clock;

inline double seconds(Clock::time_point since) { return std::chrono::duration<double>(Clock::now() - since).count(); }

/// Adds the time of its scope to one entry of the framework's phase times.
class PhaseTimer {
 public:
  PhaseTimer(std::map<std::string, double>& phases, const char* name)
      : phases_(phases), name_(name), started_(Clock::now()) {}
  ~PhaseTimer() { phases_[name_] += seconds(started_); }
  PhaseTimer(const PhaseTimer&) = delete;
  PhaseTimer& operator=(const PhaseTimer&) = delete;

 private:
  std::map<std::string, double>& phases_;
  const char* name_;
  Clock::time_point started_;
};

/// Rotation of a motion about the table normal, degrees.
inline double yawDeg(const Pose3& motion) {
  const Eigen::Matrix3d& R = motion.linear();
  return std::atan2(R(1, 0) - R(0, 1), R(0, 0) + R(1, 1)) / kDeg;
}

/// A captured and segmented frame, with what the feature step needs.
struct Capture {
  RgbdFrame rgbd;
  Segmentation segmentation;
};

/// Table points within `radius` of the object's centroid: free space the
/// camera saw around the object (the table itself is not the object).
inline std::vector<Eigen::Vector3f> surroundings(const RgbdFrame& frame, const Eigen::Vector3d& centre, double radius) {
  std::vector<Eigen::Vector3f> points;
  const Intrinsics& K = frame.intrinsics;
  for (int v = 0; v < K.height; v += 2)
    for (int u = 0; u < K.width; u += 2) {
      const float z = frame.depthAt(u, v);
      if (!std::isfinite(z)) continue;
      const Eigen::Vector3d p = frame.T_W_C * K.backProject(u, v, z);
      if (std::abs(p.z()) < 0.004 && (p - centre).head<2>().norm() < radius) points.push_back(p.cast<float>());
    }
  return points;
}

/// The frames' object points in the model frame: T_M_L * T_L (the chained
/// odometry's T_L when `odometry`).
inline std::vector<Eigen::Vector3f> framePointsInM(const std::vector<FrameRecord>& frames, const Pose3& T_M_L, bool odometry) {
  std::vector<Eigen::Vector3f> out;
  for (const FrameRecord& f : frames) {
    const Eigen::Affine3f T = (T_M_L * (odometry ? f.T_L_odometry : f.T_L)).cast<float>();
    for (const Eigen::Vector3f& p : f.object_W.xyz) out.push_back(T * p);
  }
  return out;
}


/// The loop being recorded: what a checkpoint in the middle of a loop holds.
struct LoopInProgress {
  LoopRecord record;
  Capture kept;    ///< the last kept frame: what the next one registers to
  Capture latest;  ///< what the camera saw last: what the planner plans on
  PushHistory history;
  int failed = 0;  ///< failed pushes in a row
  int stance_start = 0;  ///< record.pushes when the stance this loop turns began (a tip restarts the loop)
};

namespace codec {
/// The latest frame is written only when it is not the kept one (a step that
/// keeps its frame, the common case, would store the same frame twice).
template <class A, class P>
IfRecord<P, LoopInProgress> fields(A& a, P& p) {
  a(p.record, p.kept.rgbd, p.kept.segmentation);
  bool latest_is_kept = p.latest.rgbd.index == p.kept.rgbd.index;
  a(latest_is_kept);
  if (!latest_is_kept)
    a(p.latest.rgbd, p.latest.segmentation);
  else if constexpr (A::kLoading)
    p.latest = p.kept;
  a(p.history, p.failed, p.stance_start);
}
}  // namespace codec

class Pipeline::Impl {
 public:
  Impl(const Plugins& plugins, const Settings& settings, core::RunLog& log, std::string run_directory, Observer* observer,
       const CheckpointOptions& checkpoints)
      : p_(plugins),
        s_(settings),
        log_(log),
        outputs_(run_directory),
        observer_(observer),
        checkpoints_(checkpoints),
        store_(std::move(run_directory)) {}

  Result run();

  // Nothing else runs on the pipeline's state now: its thread is blocked in
  // a plugin call that the watchdog does not let return.
  Result stopAfterOverrun(const std::string& reason);

  void discardCheckpoint();

 private:
  /// The outer loop, from wherever the run stands (loop_, current_).
  void runLoops();

  /// The loops' result and the smoothed model, before meshing.
  Result resultSoFar();

  /// A run that stops before its first loop is merged still has the frames
  /// it kept: model.ply holds them (fused as registered so far), and the stop
  /// reason says so. Later loops' frames are not merged unregistered.
  void keepFramesOfFirstLoop();

  // ------------------------------------------------------------ inner loop

  Capture capture(const std::optional<Eigen::Vector3d>& last_centroid);

  /// One frame; a device error (a frame that never came) is retried up to
  /// camera_retries times in a row, as a driver's timeout is.
  RgbdFrame captureFrame();

  /// An arm action; a device error the arm throws is a failed action (what
  /// happened to the object is the camera's to see), not the end of the run.
  template <class Call>
  ActionResult armCall(const char* what, Call&& call) {
    try {
      return call();
    } catch (const DeviceError& error) {
      log_.warn(std::string(what) + ": the arm failed with a device error: " + error.what());
      return {false, std::string("arm error: ") + error.what(), 0.0, Pose3::Identity()};
    }
  }

  /// A capture after an action; "object lost" is also the action's verdict.
  Capture captureAfter(const std::string& action, const ActionResult& arm, int loop,
                       const std::optional<Eigen::Vector3d>& last_centroid);

  /// A verdict without registration evidence (the arm failed, the object is lost).
  void writeVerdict(int loop, const std::string& action, const ActionResult& arm, const std::string& verdict,
                    const std::string& note) const;

  /// The highest segmented point: what the arm's free-space moves must clear.
  /// An object taller than the arm's safe height was knocked over on the way
  /// down to a push (a 262 mm spray bottle under a 0.2 m safe_height).
  double objectTop(const PointCloud& object_W, int loop, bool report) const;

  FrameRecord frameOf(const Capture& c, int loop, int index);

  LoopInProgress startLoop(int loop) { return startLoop(loop, capture(std::nullopt)); }
  LoopInProgress startLoop(int loop, Capture first);

  /// Pushes and registers until the loop has turned once (or cannot go on);
  /// a checkpoint after every push.
  void turn(LoopInProgress& p);

  /// The push tipped the object before the loop had 3 frames: it stands on
  /// another side, which this loop turns from the view after the push (as
  /// after a support change that landed elsewhere); the frames of the old
  /// stance are dropped. The loop's push budget bounds how often this happens.
  void restartLoop(LoopInProgress& p, Capture current, const std::string& note);

  void keep(LoopRecord& record, FrameRecord frame);

  void progress(const LoopRecord& r, const RegistrationResult& reg, const InitialGuess& guess, Clock::time_point start,
                double turned_at_start);

  // ------------------------------------------------------------ loop closure

  static Eigen::Vector3d meanPoint(const PointCloud& cloud);

  void closeLoop(LoopRecord& record);

  void closureErrors(LoopRecord& record, const LoopGraph& graph);

  /// Fig. 6 is an output only: its K = 100 searches run on a second thread
  /// while the next loop turns (its physics leaves a core free) or the model
  /// is meshed (one core). The rows are appended on this thread once they are
  /// ready: at a checkpoint, at the next loop's end (when its own figures
  /// start) or at the end of the run; a checkpoint taken
  /// before that counts the loops written, and a resumed run computes the
  /// rest again (resumeQuality).
  void startQuality(const LoopRecord& record);

  /// Appends the pending figures when they are ready, or, with `wait`, once
  /// they are. A failure to write them costs the figures, not the run.
  void finishQuality(bool wait);

  /// The closed loops whose figures the checkpoint did not have yet.
  void resumeQuality();

  // ------------------------------------------------------------ outer loop

  /// The outlier removal after a loop is merged (pipeline.model_merge_outlier_filter).
  PointCloud removeMergeOutliers(const PointCloud& cloud) const;

  void mergeLoop(LoopRecord& record, const Pose3& prior_T_M_L);

  /// Why a step's registration is not kept: too little overlap, or a fit the
  /// plugin does not trust (it said so even with enough overlap).
  std::string registrationProblem(const RegistrationResult& reg) const;

  /// The object rests on the table in every loop: a registered model whose
  /// support face stands off the table (ICP slid along a direction the
  /// loops' overlap does not fix) is moved onto it.
  void levelOnTable(LoopRecord& record);

  /// Height over the narrower footprint side of the OBB as it stands (its
  /// axis nearest the table normal is the height).
  static double heightRatio(const Obb& obb);

  /// OBB, voxel map, candidates and the decision to stop. True = stop.
  bool plan(LoopRecord& record, Result& result);

  double meanFitness(const LoopRecord& record) const;

  /// Every kept frame of every loop, in the table frame now.
  planning::VoxelMap buildMap(const LoopRecord& current, const Pose3& T_W_M) const;

  /// Tries the candidates in attemptOrder() (grasps by falling Θ, then tips)
  /// until a support change is done and the camera recognises the stance.
  ActionResult changeSupport(LoopRecord& record, Result& result);

  void finishModel(Result& result);

  /// model_loops.ply: the merged loop whose frames first saw each model point
  /// (a frame point within two model voxels, in the model frame).
  void writeModelLoops(const PointCloud& model_M) const;

  // ------------------------------------------------------------ checkpoints

  /// Everything the loops need to go on, after the step just done.
  void checkpoint();

  void restoreCheckpoint();
  /// The run state's fields in checkpoint order, for saving and for restoring.
  template <class Archive>
  void runState(Archive& archive);

  Plugins p_;
  Settings s_;
  core::RunLog& log_;
  Outputs outputs_;
  Observer* observer_;
  CheckpointOptions checkpoints_;
  CheckpointStore store_;
  int steps_checkpointed_ = 0;
  std::size_t state_bytes_ = 0;  ///< the last checkpoint's pipeline state
  Clock::time_point start_;
  // The run's state: what a checkpoint holds.
  int loop_ = 0;                          ///< the loop being recorded, or the next one
  Pose3 prior_T_M_L_ = Pose3::Identity(); ///< expected pose of the next loop's frame in the model
  std::optional<LoopInProgress> current_;
  Pose3 camera_pose_ = Pose3::Identity();  ///< of the last view of the loop just turned
  Intrinsics camera_intrinsics_;
  std::optional<Capture> after_change_;   ///< the view that checked the last support change: the next loop's first frame
  std::map<std::string, double> phases_;  ///< framework time outside plugin calls, this process (Result::framework_seconds)
  bool stopped_ = false;                  ///< the loops are over; only the final model is left
  Result result_;                         ///< complete, stop_reason, T_W_M, ocplane_fraction
  std::vector<LoopRecord> loops_;
  std::vector<LoopEdge> edges_;  ///< neighbour edges of the loop being recorded
  PointCloud model_M_;
  int model_merges_ = 0;          ///< loops merged into model_M_ (names its checkpoint file)
  int model_merges_written_ = 0;
  std::future<Outputs::RegistrationQuality> quality_;  ///< loop quality_loop_'s figures, being computed (startQuality)
  int quality_loop_ = 0;
  int quality_loops_written_ = 0;  ///< closed loops whose figures are in registration_quality.csv
};

}  // namespace aom::pipeline
