// The two loops of the method. See pipeline.hpp and docs/architecture.md.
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

#include "aom/core/run_log.hpp"
#include "aom/perception/inter_loop.hpp"
#include "aom/perception/model.hpp"
#include "aom/pipeline/outputs.hpp"
#include "action_checks.hpp"
#include "state_codec.hpp"
#include "aom/planning/obb.hpp"

namespace aom::pipeline {
namespace {

constexpr double kDeg = M_PI / 180.0;
using Clock = std::chrono::steady_clock;

double seconds(Clock::time_point since) { return std::chrono::duration<double>(Clock::now() - since).count(); }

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
double yawDeg(const Pose3& motion) {
  const Eigen::Matrix3d& R = motion.linear();
  return std::atan2(R(1, 0) - R(0, 1), R(0, 0) + R(1, 1)) / kDeg;
}

std::string fixed(double value, int digits) {
  char text[64];
  std::snprintf(text, sizeof text, "%.*f", digits, value);
  return text;
}

/// A captured and segmented frame, with what the feature step needs.
struct Capture {
  RgbdFrame rgbd;
  Segmentation segmentation;
};

/// Table points within `radius` of the object's centroid: free space the
/// camera saw around the object (the table itself is not the object).
std::vector<Eigen::Vector3f> surroundings(const RgbdFrame& frame, const Eigen::Vector3d& centre, double radius) {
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
std::vector<Eigen::Vector3f> framePointsInM(const std::vector<FrameRecord>& frames, const Pose3& T_M_L, bool odometry) {
  std::vector<Eigen::Vector3f> out;
  for (const FrameRecord& f : frames) {
    const Eigen::Affine3f T = (T_M_L * (odometry ? f.T_L_odometry : f.T_L)).cast<float>();
    for (const Eigen::Vector3f& p : f.object_W.xyz) out.push_back(T * p);
  }
  return out;
}

}  // namespace

/// The loop being recorded: what a checkpoint in the middle of a loop holds.
struct LoopInProgress {
  LoopRecord record;
  Capture kept;    ///< the last kept frame: what the next one registers to
  Capture latest;  ///< what the camera saw last: what the planner plans on
  PushHistory history;
  int failed = 0;  ///< failed pushes in a row
  int stance_start = 0;  ///< record.pushes when the stance this loop turns began (a tip restarts the loop)
};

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

  Result run() {
    start_ = Clock::now();
    if (checkpoints_.resume) {
      restoreCheckpoint();
      resumeQuality();
    }
    if (!stopped_) runLoops();
    Result result = resultSoFar();
    finishModel(result);
    finishQuality(true);  // the last loop's figures were computed while the model was meshed
    result.framework_seconds = phases_;
    log_.info("done in " + fixed(seconds(start_), 1) + " s: " + result.stop_reason);
    return result;
  }

  // Nothing else runs on the pipeline's state now: its thread is blocked in
  // a plugin call that the watchdog does not let return.
  Result stopAfterOverrun(const std::string& reason) {
    if (stopped_) {  // the mesher: the loops' own stop reason stands
      result_.stop_reason += "; then " + reason;
    } else {
      result_.stop_reason = "stopped in loop " + std::to_string(loop_ + 1) + ": " + reason;
      keepFramesOfFirstLoop();
    }
    Result result = resultSoFar();
    outputs_.writeModel(result.model_M);
    outputs_.writeObb(loops_.empty() ? Obb{} : loops_.back().obb);
    if (checkpoints_.enabled) {
      try {
        store_.waitForWrites();
      } catch (const Error& error) {
        log_.warn(std::string("the last checkpoint was not written: ") + error.what());
      }
    }
    result.framework_seconds = phases_;
    return result;
  }

  void discardCheckpoint() {
    if (!checkpoints_.enabled) return;
    try {
      store_.waitForWrites();
    } catch (const Error& error) {  // the run is over: the checkpoint that failed is not needed any more
      log_.warn(std::string("the last checkpoint was not written: ") + error.what());
    }
    store_.remove();
  }

 private:
  /// The outer loop, from wherever the run stands (loop_, current_).
  void runLoops() {
    for (;;) {
      try {
        if (!current_) {
          current_ = startLoop(loop_);
          checkpoint();
        }
        turn(*current_);
        camera_pose_ = current_->latest.rgbd.T_W_C;
        camera_intrinsics_ = current_->latest.rgbd.intrinsics;
        LoopRecord record = std::move(current_->record);
        current_.reset();
        closeLoop(record);
        mergeLoop(record, prior_T_M_L_);
        const Pose3 T_M_last = record.T_M_L * record.frames.back().T_L;
        result_.T_W_M = T_M_last.inverse();
        outputs_.writeModel(model_M_);
        const bool stop = plan(record, result_);
        loops_.push_back(std::move(record));
        LoopRecord& done = loops_.back();
        ActionResult change;
        if (!stop) change = changeSupport(done, result_);
        startQuality(done);  // computed while the next loop turns, or while the model is meshed
        outputs_.writeLoopRow(done);
        if (observer_) observer_->onLoopDone(done);
        if (stop || !change.success) break;
        prior_T_M_L_ = T_M_last * change.intended_motion_W.inverse();
        ++loop_;
        current_ = startLoop(loop_, std::move(*after_change_));  // the view that checked the change is its first frame
        after_change_.reset();
        checkpoint();
      } catch (const Error& error) {
        result_.stop_reason = "stopped in loop " + std::to_string(loop_ + 1) + ": " + error.what();
        keepFramesOfFirstLoop();
        log_.error(result_.stop_reason + " (the partial model is kept)");
        break;
      }
    }
    stopped_ = true;
    checkpoint();
  }

  /// The loops' result and the smoothed model, before meshing.
  Result resultSoFar() {
    Result result = result_;
    result.loops = loops_;
    const PhaseTimer timer(phases_, "smoothing");
    result.model_M = perception::smoothSurface(model_M_, s_.model_smoothing_radius, 1, s_.model_smoothing_max_normal_deg);
    return result;
  }

  /// A run that stops before its first loop is merged still has the frames
  /// it kept: model.ply holds them (fused as registered so far), and the stop
  /// reason says so. Later loops' frames are not merged unregistered.
  void keepFramesOfFirstLoop() {
    if (!model_M_.empty() || !current_ || current_->record.frames.empty()) return;
    const LoopRecord& record = current_->record;
    std::vector<PointCloud> clouds;
    for (const auto& f : record.frames) clouds.push_back(perception::transformed(f.object_W, f.T_L_odometry));
    model_M_ = perception::fuseVoxelGrid(clouds, s_.model_voxel);
    result_.T_W_M = record.frames.back().T_L_odometry.inverse();
    ++model_merges_;
    result_.stop_reason += "; model.ply holds the " + std::to_string(record.frames.size()) +
                           " frame(s) that loop kept (" + std::to_string(model_M_.size()) + " points)";
  }

  // ------------------------------------------------------------ inner loop

  Capture capture(const std::optional<Eigen::Vector3d>& last_centroid) {
    for (int attempt = 0; attempt < 3; ++attempt) {
      Capture c;
      c.rgbd = captureFrame();
      if (observer_) observer_->onFrameCaptured(c.rgbd);
      c.segmentation = p_.segmenter->segment(c.rgbd, {last_centroid});
      if (observer_) observer_->onFrameSegmented(c.rgbd, c.segmentation);
      if (c.segmentation.found && c.segmentation.object_W.size() >= 100) return c;
      log_.warn("capture " + std::to_string(attempt + 1) + ": " +
                (c.segmentation.found ? "too few object points" : c.segmentation.reason) + "; capturing again");
    }
    throw Error("object lost: three captures in a row found no object on the table within the segmenter's reach of where "
                "it was (it left the table or the workspace)");
  }

  /// One frame; a device error (a frame that never came) is retried up to
  /// camera_retries times in a row, as a driver's timeout is.
  RgbdFrame captureFrame() {
    for (int attempt = 1;; ++attempt) {
      try {
        return p_.camera->capture();
      } catch (const DeviceError& error) {
        if (attempt >= s_.camera_retries)
          throw Error("the camera delivered no frame in " + std::to_string(attempt) + " tries (pipeline.camera_retries): " +
                      error.what());
        log_.warn(std::string("capture failed: ") + error.what() + "; trying again (" + std::to_string(attempt) + " of " +
                  std::to_string(s_.camera_retries) + ")");
      }
    }
  }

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
                       const std::optional<Eigen::Vector3d>& last_centroid) {
    try {
      return capture(last_centroid);
    } catch (const Error& error) {
      writeVerdict(loop, action, arm, "object lost", error.what());
      throw;
    }
  }

  /// A verdict without registration evidence (the arm failed, the object is lost).
  void writeVerdict(int loop, const std::string& action, const ActionResult& arm, const std::string& verdict,
                    const std::string& note) const {
    ActionVerdict v;
    v.loop = loop;
    v.action = action;
    v.arm = arm.message;
    v.verdict = verdict;
    v.note = note;
    outputs_.writeVerdict(v);
  }

  /// The highest segmented point: what the arm's free-space moves must clear.
  /// An object taller than the arm's safe height was knocked over on the way
  /// down to a push (a 262 mm spray bottle under a 0.2 m safe_height).
  double objectTop(const PointCloud& object_W, int loop, bool report) const {
    double top = 0.0;
    for (const auto& p : object_W.xyz) top = std::max(top, double(p.z()));
    if (report)
      log_.info("loop " + std::to_string(loop + 1) + ": the object's top stands " + fixed(top * 1e3, 0) +
                " mm above the table (segmented view); pushes ask the arm to pass above it");
    return top;
  }

  FrameRecord frameOf(const Capture& c, int loop, int index) {
    const PhaseTimer timer(phases_, "frame");
    FrameRecord f;
    f.loop = loop;
    f.index = index;
    f.frame_index = c.rgbd.index;
    f.object_W = c.segmentation.object_W;
    f.surroundings_W = surroundings(c.rgbd, c.segmentation.centroid_W, 0.3);
    f.camera_W = c.rgbd.T_W_C.translation();
    return f;
  }

  LoopInProgress startLoop(int loop) { return startLoop(loop, capture(std::nullopt)); }
  LoopInProgress startLoop(int loop, Capture first) {
    LoopInProgress progress;
    progress.record.loop = loop;
    progress.kept = std::move(first);
    keep(progress.record, frameOf(progress.kept, loop, 0));
    progress.latest = progress.kept;
    return progress;
  }

  /// Pushes and registers until the loop has turned once (or cannot go on);
  /// a checkpoint after every push.
  void turn(LoopInProgress& p) {
    LoopRecord& record = p.record;
    const int loop = record.loop;
    const auto loop_start = Clock::now();
    const double turned_at_start = std::abs(record.turned_deg);
    while (std::abs(record.turned_deg) < s_.loop_degrees && record.pushes < s_.max_pushes_per_loop &&
           p.failed < s_.max_failed_pushes) {
      p.history.loop = loop;
      p.history.step = record.pushes - p.stance_start;
      PushPlan plan = p_.push_planner->plan(p.latest.rgbd, p.latest.segmentation.object_W, p.history);
      plan.action.object_top = objectTop(p.latest.segmentation.object_W, loop, record.pushes == 0);
      const auto push_start = Clock::now();
      const ActionResult pushed = armCall("push", [&] { return p_.arm->push(plan.action); });
      if (observer_) {
        ActionRecord action;
        action.type = ActionRecord::Type::Push;
        action.loop = loop;
        action.attempt = record.pushes;
        action.push = plan.action;
        action.result = pushed;
        action.call_s = seconds(push_start);
        observer_->onAction(action);
      }
      ++record.pushes;
      Capture current = captureAfter("push " + std::to_string(record.pushes), pushed, loop, p.latest.segmentation.centroid_W);
      const InitialGuess guess =
          p_.features->estimate(p.kept.rgbd, p.kept.segmentation.mask, current.rgbd, current.segmentation.mask);
      const RegistrationResult reg =
          p_.registration->align(current.segmentation.object_W, p.kept.segmentation.object_W, guess.T_previous_current);
      const bool registered = reg.converged && reg.fitness >= s_.min_step_fitness;
      ActionVerdict verdict = checks::judgePush(s_, plan.action, pushed, p.kept.segmentation, current.segmentation, reg,
                                                registered);
      verdict.loop = loop;
      verdict.action = "push " + std::to_string(record.pushes);
      if (verdict.verdict == "not registered") verdict.note = registrationProblem(reg);
      outputs_.writeVerdict(verdict);
      const bool tipped = verdict.verdict == "tipped";
      outputs_.writeStep({loop, record.pushes, verdict.verdict, pushed.success && registered && !tipped, reg.fitness,
                          reg.inlier_rmse, guess.inliers, guess.fallback});
      if (!pushed.success || !registered || tipped) {
        ++p.failed;
        p.history = {};
        p.history.last_failure = !pushed.success ? pushed.message : tipped ? verdict.note : "the frame after it did not register";
        const std::string where = "loop " + std::to_string(loop + 1) + ": ";
        if (tipped && record.frames.size() < 3) {
          restartLoop(p, std::move(current), verdict.note);
          continue;
        }
        if ((tipped || (!pushed.success && !registered)) && record.frames.size() >= 3) {
          log_.warn(where + (tipped ? "the camera sees that the push " + verdict.note
                                    : "push failed (" + pushed.message + ") and the object no longer registers to the "
                                      "last frame: it was disturbed") +
                    "; ending the loop with " + std::to_string(record.frames.size()) + " frames");
          break;
        }
        log_.warn(where + (tipped ? "the camera sees that the push " + verdict.note + "; frame dropped"
                           : pushed.success ? registrationProblem(reg) + "; frame dropped"
                                            : "push failed (" + pushed.message + ")") +
                  "; planning a new push on what the camera sees now");
        p.latest = std::move(current);
        checkpoint();
        continue;
      }
      p.failed = 0;
      const Pose3 motion_W = reg.T_target_source.inverse();
      p.history = PushHistory{};  // loop and step are set before each plan; a push that worked has no failure
      p.history.previous = plan.action;
      p.history.last_motion_W = motion_W;
      p.history.last_rotation_rad = yawDeg(motion_W) * kDeg;
      FrameRecord frame = frameOf(current, loop, int(record.frames.size()));
      frame.T_L_odometry = record.frames.back().T_L_odometry * reg.T_target_source;
      frame.fitness = reg.fitness;
      frame.yaw_deg = yawDeg(motion_W);
      record.turned_deg += frame.yaw_deg;
      edges_.push_back({frame.index - 1, frame.index, reg.T_target_source, reg.information, reg.correspondences});
      keep(record, std::move(frame));
      progress(record, reg, guess, loop_start, turned_at_start);
      p.kept = std::move(current);
      p.latest = p.kept;
      checkpoint();
    }
    if (record.frames.size() < 3) throw Error("the loop kept fewer than 3 frames; the object could not be turned");
  }

  /// The push tipped the object before the loop had 3 frames: it stands on
  /// another side, which this loop turns from the view after the push (as
  /// after a support change that landed elsewhere); the frames of the old
  /// stance are dropped. The loop's push budget bounds how often this happens.
  void restartLoop(LoopInProgress& p, Capture current, const std::string& note) {
    LoopRecord& record = p.record;
    log_.warn("loop " + std::to_string(record.loop + 1) + ": the camera sees that the push " + note +
              "; the loop starts again from the side it stands on now (" + std::to_string(record.frames.size()) +
              " frame(s) of the old stance dropped)");
    record.frames.clear();
    record.turned_deg = 0.0;
    p.history = {};
    p.failed = 0;
    p.stance_start = record.pushes;
    p.kept = std::move(current);
    keep(record, frameOf(p.kept, record.loop, 0));
    p.latest = p.kept;
    checkpoint();
  }

  void keep(LoopRecord& record, FrameRecord frame) {
    if (record.frames.empty()) edges_.clear();
    if (checkpoints_.enabled) store_.writeFramePoints(frame);
    record.frames.push_back(std::move(frame));
    if (observer_) observer_->onFrameKept(record.frames.back());
  }

  void progress(const LoopRecord& r, const RegistrationResult& reg, const InitialGuess& guess, Clock::time_point start,
                double turned_at_start) {
    const double turned = std::abs(r.turned_deg);
    const double elapsed = seconds(start);
    const double rate = (turned - turned_at_start) / std::max(elapsed, 1e-6);  // deg/s since this process took over
    const double expected = rate > 0 ? (s_.loop_degrees - turned) / rate : 0.0;
    log_.info("loop " + std::to_string(r.loop + 1) + " step " + std::to_string(r.frames.size() - 1) + ": turned " +
              fixed(turned, 1) + " of " + fixed(s_.loop_degrees, 0) + " deg, fitness " + fixed(reg.fitness, 2) +
              ", rmse " + fixed(reg.inlier_rmse * 1e3, 2) + " mm, keypoint inliers " + std::to_string(guess.inliers) +
              (guess.fallback ? " (identity guess)" : "") + "; " + fixed(elapsed, 0) + " s, about " +
              fixed(std::max(0.0, expected), 0) + " s to go in this loop");
  }

  // ------------------------------------------------------------ loop closure

  static Eigen::Vector3d meanPoint(const PointCloud& cloud) {
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    std::size_t n = 0;
    for (const auto& p : cloud.xyz)
      if (p.allFinite()) sum += p.cast<double>(), ++n;
    return n == 0 ? sum : Eigen::Vector3d(sum / double(n));
  }

  void closeLoop(LoopRecord& record) {
    std::vector<PointCloud> clouds;
    for (const auto& f : record.frames) clouds.push_back(f.object_W);
    LoopGraph graph;
    for (const auto& f : record.frames) graph.initial_poses.push_back(f.T_L_odometry);
    graph.edges = edges_;
    const int n = int(clouds.size());
    const auto addEdge = [&](int from, int to) {
      const Pose3 guess = graph.initial_poses[std::size_t(from)].inverse() * graph.initial_poses[std::size_t(to)];
      const RegistrationResult r = p_.registration->align(clouds[std::size_t(to)], clouds[std::size_t(from)], guess);
      if (!r.converged || r.fitness < s_.min_step_fitness) return false;
      graph.edges.push_back({from, to, r.T_target_source, r.information, r.correspondences});
      return true;
    };
    const bool closed = addEdge(n - 1, 0);
    if (!closed) log_.warn("loop " + std::to_string(record.loop + 1) + ": the closure edge did not register; optimising without it");
    for (int i = 0; i + 2 < n; i += s_.non_neighbour_stride) addEdge(i, i + 2);
    record.solution = p_.loop_optimizer->optimize(clouds, graph);
    for (std::size_t i = 0; i < record.frames.size(); ++i) record.frames[i].T_L = record.solution.poses[i];
    if (s_.planar_motion)
      for (auto& f : record.frames) f.T_L = perception::planarMotion(f.T_L, meanPoint(f.object_W));
    if (closed) closureErrors(record, graph);
    log_.info("loop " + std::to_string(record.loop + 1) + " closed: " + std::to_string(n) + " frames, " +
              std::to_string(record.pushes) + " pushes, turned " + fixed(std::abs(record.turned_deg), 1) +
              " deg; closure error " + fixed(record.closure_before_deg, 2) + " deg / " +
              fixed(record.closure_before_mm, 1) + " mm -> " + fixed(record.closure_after_deg, 2) + " deg / " +
              fixed(record.closure_after_mm, 1) + " mm");
  }

  void closureErrors(LoopRecord& record, const LoopGraph& graph) {
    const LoopEdge* closure = nullptr;
    for (const auto& edge : graph.edges)
      if (edge.from == int(record.frames.size()) - 1 && edge.to == 0) closure = &edge;
    const auto error = [&](const Pose3& first, const Pose3& last, double& deg, double& mm) {
      const Pose3 gap = closure->T_from_to.inverse() * (last.inverse() * first);
      deg = Eigen::AngleAxisd(gap.linear()).angle() / kDeg;
      mm = gap.translation().norm() * 1e3;
    };
    error(record.frames.front().T_L_odometry, record.frames.back().T_L_odometry, record.closure_before_deg,
          record.closure_before_mm);
    error(record.frames.front().T_L, record.frames.back().T_L, record.closure_after_deg, record.closure_after_mm);
  }

  /// Fig. 6 is an output only: its K = 100 searches run on a second thread
  /// while the next loop turns (its physics leaves a core free) or the model
  /// is meshed (one core). The rows are appended on this thread once they are
  /// ready: at a checkpoint, at the next loop's end (when its own figures
  /// start) or at the end of the run; a checkpoint taken
  /// before that counts the loops written, and a resumed run computes the
  /// rest again (resumeQuality).
  void startQuality(const LoopRecord& record) {
    finishQuality(true);
    const PhaseTimer timer(phases_, "quality");
    std::vector<PointCloud> before, after;
    for (const auto& f : record.frames) {
      before.push_back(perception::transformed(f.object_W, f.T_L_odometry));
      after.push_back(perception::transformed(f.object_W, f.T_L));
    }
    quality_loop_ = record.loop;
    // One thread: the physics and the mesher each leave one core free; more
    // would only take time from the loop's own work.
    quality_ = std::async(std::launch::async, [before = std::move(before), after = std::move(after)] {
      return Outputs::registrationQuality(before, after, 1);
    });
  }

  /// Appends the pending figures when they are ready, or, with `wait`, once
  /// they are. A failure to write them costs the figures, not the run.
  void finishQuality(bool wait) {
    if (!quality_.valid()) return;
    if (!wait && quality_.wait_for(std::chrono::seconds(0)) != std::future_status::ready) return;
    const PhaseTimer timer(phases_, "quality");
    try {
      outputs_.writeRegistrationQuality(quality_loop_, quality_.get());
    } catch (const Error& error) {
      log_.warn(std::string("registration_quality.csv and its histograms were not written: ") + error.what());
    }
    ++quality_loops_written_;
  }

  /// The closed loops whose figures the checkpoint did not have yet.
  void resumeQuality() {
    for (std::size_t l = std::size_t(quality_loops_written_); l < loops_.size(); ++l) {
      log_.info("loop " + std::to_string(l + 1) + ": computing the registration quality figures again (they were "
                "still being computed at the checkpoint)");
      startQuality(loops_[l]);
      finishQuality(true);
    }
  }

  // ------------------------------------------------------------ outer loop

  /// The outlier removal after a loop is merged (pipeline.model_merge_outlier_filter).
  PointCloud removeMergeOutliers(const PointCloud& cloud) const {
    return s_.model_merge_outlier_filter == "local" ? perception::removeLocalOutliers(cloud)
                                                    : perception::removeStatisticalOutliers(cloud);
  }

  void mergeLoop(LoopRecord& record, const Pose3& prior_T_M_L) {
    std::vector<PointCloud> clouds;
    for (const auto& f : record.frames) clouds.push_back(perception::transformed(f.object_W, f.T_L));
    PointCloud partial;
    {
      const PhaseTimer timer(phases_, "merge");
      partial = perception::removeStatisticalOutliers(perception::fuseVoxelGrid(clouds, s_.model_voxel));
    }
    if (record.loop == 0) {
      record.T_M_L = Pose3::Identity();
      model_M_ = std::move(partial);
      ++model_merges_;
      return;
    }
    perception::InterLoopOptions options;
    options.min_fitness = s_.inter_loop_min_fitness;
    const perception::InterLoopResult r =
        perception::registerLoop(partial, model_M_, prior_T_M_L, *p_.registration, options);
    record.T_M_L = r.registration.T_target_source;
    record.inter_loop_global = r.used_global;
    record.inter_loop_fitness = r.registration.fitness;
    log_.info("loop " + std::to_string(record.loop + 1) + " registered to the model: fitness " +
              fixed(r.registration.fitness, 2) + (r.used_global ? " (global registration fallback)" : "") +
              (r.succeeded ? "" : " - below inter_loop_min_fitness, kept anyway"));
    levelOnTable(record);
    const PhaseTimer timer(phases_, "merge");
    model_M_ = removeMergeOutliers(
        perception::fuseVoxelGrid({model_M_, perception::transformed(partial, record.T_M_L)}, s_.model_voxel));
    ++model_merges_;
  }

  /// Why a step's registration is not kept: too little overlap, or a fit the
  /// plugin does not trust (it said so even with enough overlap).
  std::string registrationProblem(const RegistrationResult& reg) const {
    if (reg.fitness < s_.min_step_fitness)
      return "registration fitness " + fixed(reg.fitness, 2) + " < " + fixed(s_.min_step_fitness, 2) +
             " (min_step_fitness)";
    return "registration did not converge (fitness " + fixed(reg.fitness, 2) + " after " +
           std::to_string(reg.iterations) + " iterations: the points leave a slide or turn free, or the iterations ran out)";
  }

  /// The object rests on the table in every loop: a registered model whose
  /// support face stands off the table (ICP slid along a direction the
  /// loops' overlap does not fix) is moved onto it.
  void levelOnTable(LoopRecord& record) {
    if (!s_.inter_loop_table_contact) return;
    const double height = perception::supportHeightAboveTable(model_M_, record.T_M_L);
    if (std::abs(height) <= s_.inter_loop_table_tolerance) return;
    record.T_M_L = perception::levelledOnTable(record.T_M_L, height);
    record.inter_loop_levelled_mm = -height * 1e3;
    log_.info("loop " + std::to_string(record.loop + 1) + ": the model's support face stood " + fixed(height * 1e3, 1) +
              " mm " + (height > 0 ? "above" : "below") + " the table after registration; moved onto it " +
              "(pipeline.inter_loop_table_tolerance " + fixed(s_.inter_loop_table_tolerance * 1e3, 1) + " mm)");
  }

  /// Height over the narrower footprint side of the OBB as it stands (its
  /// axis nearest the table normal is the height).
  static double heightRatio(const Obb& obb) {
    int up = 0;
    for (int i = 1; i < 3; ++i)
      if (std::abs(obb.T_W_B.linear()(2, i)) > std::abs(obb.T_W_B.linear()(2, up))) up = i;
    return obb.extents[up] / std::min(obb.extents[(up + 1) % 3], obb.extents[(up + 2) % 3]);
  }

  /// OBB, voxel map, candidates and the decision to stop. True = stop.
  bool plan(LoopRecord& record, Result& result) {
    const PointCloud model_W = perception::transformed(model_M_, result.T_W_M);
    planning::ObbOptions obb_options;
    obb_options.method = s_.obb_method;
    record.obb = planning::computeObb(model_W, obb_options);
    std::optional<PhaseTimer> timer(std::in_place, phases_, "voxel_map");
    planning::VoxelMap map = buildMap(record, result.T_W_M);
    record.map_dims = map.dims();
    record.counts = map.counts();
    result.ocplane_fraction = double(record.counts.ocplane) / double(std::max<std::int64_t>(1, record.counts.total()));
    outputs_.writeMap(record.loop, map);
    timer.emplace(phases_, "candidates");

    planning::PlanningScene scene;
    scene.model_W = &model_W;
    scene.obb = record.obb;
    scene.map = &map;
    scene.T_W_camera.linear() = camera_pose_.linear();  // the camera's view, for where a tip lands
    scene.T_W_camera.translation() = record.frames.back().camera_W;
    scene.intrinsics = camera_intrinsics_;
    scene.quality = meanFitness(record);
    planning::CandidateSettings candidates = s_.candidates;
    candidates.expected_push_deg = std::clamp(std::abs(record.turned_deg) / std::max(1, int(record.frames.size()) - 1),
                                              1.0, 90.0);
    if (std::abs(record.turned_deg) >= s_.loop_degrees) candidates.proven_height_ratio = heightRatio(record.obb);
    record.candidates = planning::evaluateCandidates(
        scene, {p_.grasp, p_.stability, p_.scorer, p_.arm->motionCost()}, candidates);
    outputs_.writeTasks(record.loop, record.candidates);
    timer.reset();
    const planning::TerminationDecision decision =
        planning::decideTermination(record.candidates, record.counts, record.loop + 1, s_.termination);
    const int best = planning::bestCandidate(record.candidates);
    log_.info("loop " + std::to_string(record.loop + 1) + " map " + std::to_string(map.dims().x()) + " x " +
              std::to_string(map.dims().y()) + " x " + std::to_string(map.dims().z()) + ": " +
              std::to_string(record.counts.ocplane) + " ocplane voxels left (" +
              fixed(100 * result.ocplane_fraction, 2) + " %), " + std::to_string(record.counts.occupied) +
              " occupied" +
              (best >= 0 ? "; best task " + record.candidates[std::size_t(best)].factors.task.name() + " with Θ " +
                               fixed(record.candidates[std::size_t(best)].theta, 4)
                         : "; no valid task"));
    if (!decision.stop) return false;
    result.stop_reason = decision.reason;
    result.complete = planning::isComplete(record.counts, s_.termination);
    return true;
  }

  double meanFitness(const LoopRecord& record) const {
    double sum = 0;
    for (std::size_t i = 1; i < record.frames.size(); ++i) sum += record.frames[i].fitness;
    return std::clamp(sum / double(std::max<std::size_t>(1, record.frames.size() - 1)), 0.0, 1.0);
  }

  /// Every kept frame of every loop, in the table frame now.
  planning::VoxelMap buildMap(const LoopRecord& current, const Pose3& T_W_M) const {
    planning::VoxelMap map(current.obb, s_.map);
    map.markSupport(0.0);
    const auto integrateLoop = [&](const LoopRecord& loop) {
      for (const FrameRecord& f : loop.frames) {
        const Pose3 T = T_W_M * loop.T_M_L * f.T_L;
        std::vector<Eigen::Vector3f> object, around;
        for (const auto& p : f.object_W.xyz) object.push_back((T * p.cast<double>()).cast<float>());
        for (const auto& p : f.surroundings_W) around.push_back((T * p.cast<double>()).cast<float>());
        map.integrateFreeSpace(T * f.camera_W, around);
        map.integrate(T * f.camera_W, object);
      }
    };
    for (const auto& loop : loops_) integrateLoop(loop);
    integrateLoop(current);  // not in loops_ yet
    map.labelOcplane();
    return map;
  }

  /// Tries the candidates in attemptOrder() (grasps by falling Θ, then tips)
  /// until a support change is done and the camera recognises the stance.
  ActionResult changeSupport(LoopRecord& record, Result& result) {
    const std::vector<std::size_t> order = planning::attemptOrder(record.candidates);
    ActionResult last;
    Obb obb = record.obb;                  // where the object stands now, as the camera last saw it
    Pose3 T_W_M = result.T_W_M;
    Pose3 moved = Pose3::Identity();       // by attempts that left it on the same side
    for (int attempt = 0; attempt < s_.max_support_change_attempts && attempt < int(order.size()); ++attempt) {
      const planning::CandidateEvaluation& c = record.candidates[order[std::size_t(attempt)]];
      if (c.theta <= 0) break;
      log_.info("support change " + c.factors.task.name() + " (Θ " + fixed(c.theta, 4) + ")");
      const SupportChangeAction action{c.factors.task, obb};
      const auto change_start = Clock::now();
      last = armCall("support change", [&] { return p_.arm->changeSupport(action); });
      if (observer_) {
        ActionRecord done;
        done.type = ActionRecord::Type::SupportChange;
        done.loop = record.loop;
        done.attempt = attempt;
        done.support_change = action;
        done.result = last;
        done.call_s = seconds(change_start);
        observer_->onAction(done);
      }
      const std::string task = "support change " + c.factors.task.name();
      const bool arm_failed = !last.success;
      if (arm_failed) {
        // The camera, not the arm, says where the object is after a failed
        // call: a grasp that dropped it or a call that broke off mid-motion
        // moves it (fault campaign, grasp_drop), so the next task is planned
        // on the object where it now stands.
        writeVerdict(record.loop, task, last, "arm failed", "");
        log_.warn(task + " failed: " + last.message + "; the camera looks where the object stands");
        last.intended_motion_W = Pose3::Identity();
      }
      Capture view = captureAfter(task, last, record.loop, std::nullopt);
      checks::Stance stance = [&] {
        const PhaseTimer timer(phases_, "stance_check");
        return checks::recogniseStance(s_, *p_.registration, model_M_, T_W_M, obb, c.factors.task, last, view.rgbd,
                                       view.segmentation.object_W);
      }();
      stance.verdict.loop = record.loop;
      outputs_.writeVerdict(stance.verdict);
      const std::string& verdict = stance.verdict.verdict;
      if (arm_failed && verdict == "unrecognised") {
        log_.warn(task + ": after the failed call " + stance.verdict.note + "; trying the next task on the last OBB");
        continue;
      }
      if (verdict == "ok" || verdict == "landed on another side") {
        if (arm_failed) {
          log_.warn(task + " failed (" + last.message + "), but the camera sees the object on another side: " +
                    stance.verdict.note);
          last.success = true;
          last.message = "the arm reported a failure (" + last.message + ")";
        } else if (verdict == "ok") {
          log_.info("support change done: " + last.message + "; the camera sees " + stance.verdict.note);
        } else {
          log_.warn(task + " done, but the camera sees " + stance.verdict.note);
        }
        // The arm's intended motion stays the prior when ICP from it fitted; else the camera's.
        if (arm_failed || !stance.as_intended || verdict != "ok") last.intended_motion_W = stance.motion_W;
        last.intended_motion_W = last.intended_motion_W * moved;
        record.chosen_task = c.factors.task.name();
        record.chosen_theta = c.theta;
        record.support_change = last.message + "; camera: " + stance.verdict.note;
        after_change_ = std::move(view);
        return last;
      }
      if (!arm_failed) {  // a failed call keeps its own message for the stop reason
        last.success = false;
        last.message = stance.verdict.note;
      }
      if (verdict == "unrecognised") {
        log_.warn(task + ": " + stance.verdict.note + "; no plan from the last model fits");
        break;
      }
      log_.warn(task + ": " + stance.verdict.note + "; trying the next task where it stands");
      obb.T_W_B = stance.motion_W * obb.T_W_B;
      T_W_M = stance.motion_W * T_W_M;
      moved = stance.motion_W * moved;
    }
    result.stop_reason = "no support change succeeded (last: " + last.message + "); the partial model is kept";
    record.support_change = last.message;
    return last;
  }

  void finishModel(Result& result) {
    if (p_.mesher != nullptr && result.model_M.size() >= 100) {
      try {
        result.mesh = p_.mesher->reconstruct(result.model_M);
        outputs_.writeMesh(*result.mesh);
      } catch (const Error& error) {
        log_.warn(std::string("meshing failed: ") + error.what() + "; model.ply is still written");
      }
    }
    outputs_.writeModel(result.model_M);
    writeModelLoops(result.model_M);
    outputs_.writeObb(loops_.empty() ? Obb{} : loops_.back().obb);
  }

  /// model_loops.ply: the merged loop whose frames first saw each model point
  /// (a frame point within two model voxels, in the model frame).
  void writeModelLoops(const PointCloud& model_M) const {
    std::vector<std::vector<Eigen::Vector3f>> seen_M;
    for (const LoopRecord& loop : loops_) seen_M.push_back(framePointsInM(loop.frames, loop.T_M_L, false));
    if (loops_.empty() && current_ && !model_M.empty())  // keepFramesOfFirstLoop: loop 1 as registered so far
      seen_M.push_back(framePointsInM(current_->record.frames, Pose3::Identity(), true));
    const double radius = 2 * s_.model_voxel;
    outputs_.writeModelLoops(perception::firstLoopLabels(model_M.xyz, seen_M, radius), radius);
  }

  // ------------------------------------------------------------ checkpoints

  /// Everything the loops need to go on, after the step just done.
  void checkpoint() {
    finishQuality(false);
    if (!checkpoints_.enabled) return;
    const PhaseTimer timer(phases_, "checkpoint");
    const auto started = Clock::now();
    StateWriter out;
    // Twice the last state: a step that keeps a second frame doubles it, and
    // capacity never touched costs no memory.
    out.reserve(2 * state_bytes_ + (std::size_t(1) << 20));
    out.put(loop_);
    codec::put(out, prior_T_M_L_);
    out.put(stopped_);
    out.put(result_.complete), out.put(result_.stop_reason), out.put(result_.ocplane_fraction);
    codec::put(out, result_.T_W_M);
    codec::putAll(out, loops_);
    codec::putAll(out, edges_);
    out.put(quality_loops_written_);
    // The model before the state that refers to it: a kill in between leaves
    // the old state with its own model file.
    const bool new_model = model_merges_ != model_merges_written_;
    if (new_model) store_.writeModel(model_merges_, model_M_);
    model_merges_written_ = model_merges_;
    out.put(model_merges_);
    out.put(current_.has_value());
    if (current_) {
      const LoopInProgress& p = *current_;
      codec::put(out, p.record);
      codec::put(out, p.kept.rgbd), codec::put(out, p.kept.segmentation);
      const bool latest_is_kept = p.latest.rgbd.index == p.kept.rgbd.index;
      out.put(latest_is_kept);
      if (!latest_is_kept) codec::put(out, p.latest.rgbd), codec::put(out, p.latest.segmentation);
      codec::put(out, p.history);
      out.put(p.failed), out.put(p.stance_start);
    }
    std::vector<std::string> appended = Outputs::appendedFiles();
    if (checkpoints_.host != nullptr)
      for (auto& name : checkpoints_.host->appendedFiles()) appended.push_back(std::move(name));
    std::string host = checkpoints_.host != nullptr ? checkpoints_.host->save() : "";
    state_bytes_ = out.size();
    const std::size_t host_bytes = host.size();
    store_.writeState(out.take(), std::move(host), appended, new_model ? model_merges_ : 0);
    log_.debug("checkpoint: " + fixed(double(state_bytes_) / 1e6, 1) + " MB of pipeline state, " +
               fixed(double(host_bytes) / 1e6, 1) + " MB of host state, encoded in " +
               fixed(seconds(started) * 1e3, 0) + " ms (written in the background)");
    if (checkpoints_.halt_after_steps > 0 && ++steps_checkpointed_ == checkpoints_.halt_after_steps) {
      store_.waitForWrites();
      log_.warn("halting after checkpoint " + std::to_string(steps_checkpointed_) + " (halt_after_steps, a test hook)");
      std::_Exit(kHaltExitCode);
    }
  }

  void restoreCheckpoint() {
    const CheckpointStore::Saved saved = store_.readState();
    StateReader in(saved.pipeline_state, "the pipeline in '" + store_.folder() + "'");
    in.get(loop_);
    codec::get(in, prior_T_M_L_);
    in.get(stopped_);
    in.get(result_.complete), in.get(result_.stop_reason), in.get(result_.ocplane_fraction);
    codec::get(in, result_.T_W_M);
    codec::getAll(in, loops_);
    codec::getAll(in, edges_);
    in.get(quality_loops_written_);
    in.get(model_merges_);
    model_merges_written_ = model_merges_;
    model_M_ = {};
    if (model_merges_ > 0) store_.readModel(model_merges_, model_M_);
    current_.reset();
    if (in.read<bool>()) {
      LoopInProgress& p = current_.emplace();
      codec::get(in, p.record);
      codec::get(in, p.kept.rgbd), codec::get(in, p.kept.segmentation);
      if (in.read<bool>())
        p.latest = p.kept;
      else
        codec::get(in, p.latest.rgbd), codec::get(in, p.latest.segmentation);
      codec::get(in, p.history);
      in.get(p.failed), in.get(p.stance_start);
    }
    in.expectEnd();
    for (LoopRecord& loop : loops_)
      for (FrameRecord& frame : loop.frames) store_.readFramePoints(frame);
    if (current_)
      for (FrameRecord& frame : current_->record.frames) store_.readFramePoints(frame);
    if (checkpoints_.host != nullptr) checkpoints_.host->restore(saved.host_state);
    log_.info("resumed from " + store_.folder() + ": " +
              (stopped_ ? std::string("the loops had ended; finishing the model")
                        : "loop " + std::to_string(loop_ + 1) + ", " +
                              (current_ ? std::to_string(current_->record.frames.size()) + " frames and " +
                                              std::to_string(current_->record.pushes) + " pushes done"
                                        : std::string("not started"))));
  }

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

Pipeline::Pipeline(const Plugins& plugins, const Settings& settings, core::RunLog& log, std::string run_directory,
                   Observer* observer, const CheckpointOptions& checkpoints)
    : impl_(std::make_unique<Impl>(plugins, settings, log, std::move(run_directory), observer, checkpoints)) {}
Pipeline::~Pipeline() = default;
Result Pipeline::run() { return impl_->run(); }
void Pipeline::discardCheckpoint() { impl_->discardCheckpoint(); }
Result Pipeline::stopAfterOverrun(const std::string& reason) { return impl_->stopAfterOverrun(reason); }

}  // namespace aom::pipeline
