// The inner loop: one rotation of the object on its current support (capture, plan and check each push, register, keep frames). See pipeline_impl.hpp.
#include "pipeline_impl.hpp"

namespace aom::pipeline {

Capture Pipeline::Impl::capture(const std::optional<Eigen::Vector3d>& last_centroid) {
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
RgbdFrame Pipeline::Impl::captureFrame() {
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

/// A capture after an action; "object lost" is also the action's verdict.
Capture Pipeline::Impl::captureAfter(const std::string& action, const ActionResult& arm, int loop,
                     const std::optional<Eigen::Vector3d>& last_centroid) {
  try {
    return capture(last_centroid);
  } catch (const Error& error) {
    writeVerdict(loop, action, arm, "object lost", error.what());
    throw;
  }
}

/// A verdict without registration evidence (the arm failed, the object is lost).
void Pipeline::Impl::writeVerdict(int loop, const std::string& action, const ActionResult& arm, const std::string& verdict,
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
double Pipeline::Impl::objectTop(const PointCloud& object_W, int loop, bool report) const {
  double top = 0.0;
  for (const auto& p : object_W.xyz) top = std::max(top, double(p.z()));
  if (report)
    log_.info("loop " + std::to_string(loop + 1) + ": the object's top stands " + fixed(top * 1e3, 0) +
              " mm above the table (segmented view); pushes ask the arm to pass above it");
  return top;
}

FrameRecord Pipeline::Impl::frameOf(const Capture& c, int loop, int index) {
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

LoopInProgress Pipeline::Impl::startLoop(int loop, Capture first) {
  LoopInProgress progress;
  progress.record.loop = loop;
  progress.kept = std::move(first);
  keep(progress.record, frameOf(progress.kept, loop, 0));
  progress.latest = progress.kept;
  return progress;
}

/// Pushes and registers until the loop has turned once (or cannot go on);
/// a checkpoint after every push.
void Pipeline::Impl::turn(LoopInProgress& p) {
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
void Pipeline::Impl::restartLoop(LoopInProgress& p, Capture current, const std::string& note) {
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

void Pipeline::Impl::keep(LoopRecord& record, FrameRecord frame) {
  if (record.frames.empty()) edges_.clear();
  if (checkpoints_.enabled) store_.writeFramePoints(frame);
  record.frames.push_back(std::move(frame));
  if (observer_) observer_->onFrameKept(record.frames.back());
}

void Pipeline::Impl::progress(const LoopRecord& r, const RegistrationResult& reg, const InitialGuess& guess, Clock::time_point start,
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

}  // namespace aom::pipeline
