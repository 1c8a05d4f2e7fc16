// replay_camera, replay_arm, replay_world: a recording (aom run --record, TUM
// RGB-D layout, see sdk/support/recording) played back through the camera, arm
// and world slots, so that the perception side can be re-run on identical
// frames with no physics and no robot.
//
// The camera holds the recording and the replay's position in it; the arm and
// the world reach it through their `camera` parameter. Frames are grouped by
// the arm actions between them: the camera never steps past the next recorded
// action on its own. Only the arm moves the replay on, by replaying an action.
//
// mode: follow (default) — the recording leads wherever the pipeline's
//   decisions depart from it:
//   - more captures than the recording made between two actions (a segmenter
//     that failed where the recorded one did not): the last frame again (the
//     scene has not changed);
//   - a push where the recording's loop holds no more pushes: the push is
//     reported failed (not carried out, the object stays, the camera shows the
//     same scene), so the pipeline ends the loop through its failed-push rule;
//   - a support change where the recording still pushes: the remaining pushes
//     and their frames are skipped to the recorded support change;
//   - another support task than the recorded one: the recorded attempt with
//     that task when the recording tried it, else the recorded one (noted);
//   - nothing left in the recording: the action is reported failed, saying where.
// mode: strict — every capture and action must match the recording one for
//   one (count, type, support task); the first difference throws an Error
//   saying where, and the pipeline stops with what it has.
#include <cmath>
#include <memory>
#include <optional>
#include <sstream>

#include <aom/arm.hpp>
#include <aom/camera.hpp>
#include <aom/recording/recording.hpp>
#include <aom/world.hpp>

namespace aom::replay {
namespace {

using recording::RecordedAction;

std::string describe(const RecordedAction& a) {
  std::ostringstream out;
  out << "#" << a.index << " (";
  if (a.type == RecordedAction::Type::Push)
    out << "push " << a.attempt + 1 << " of loop " << a.loop + 1;
  else
    out << "support change " << a.support_change.task.name() << " after loop " << a.loop + 1 << ", try "
        << a.attempt + 1;
  out << ", " << (a.result.success ? "succeeded" : "failed") << ")";
  return out.str();
}

/// What the replay arm and world need from the replay camera.
class ReplaySession {
 public:
  virtual ~ReplaySession() = default;
  virtual ActionResult replayPush(const PushAction& action) = 0;
  virtual ActionResult replaySupportChange(const SupportChangeAction& action) = 0;
  virtual const recording::Reader& recordingRead() const = 0;
  /// Index of the frame the camera returned last (0 before the first capture).
  virtual std::size_t currentFrame() const = 0;
  /// The recorded loop the replay is in (0-based).
  virtual int currentLoop() const = 0;
};

ReplaySession& sessionOf(Camera& camera, const std::string& key, const std::string& id) {
  // Same library: RTTI is shared, so the cross-cast finds the replay camera.
  if (auto* session = dynamic_cast<ReplaySession*>(&camera)) return *session;
  throw ConfigError(key, "'" + id + "' is not a replay_camera; point " + key + " at the replay_camera instance");
}

class ReplayCamera final : public Camera, public ReplaySession {
 public:
  static constexpr const char* kSummary =
      "frames of a recording (aom run --record, TUM RGB-D layout) in the order they were captured";

  static ParamSchema parameters() {
    ParamSchema s;
    s.path("recording", "", "the recording: the run folder of `aom run --record` (or a TUM RGB-D layout folder with "
                            "a camera.yaml)")
        .required();
    s.path("pose_file", "", "another camera.yaml (e.g. from `aom calibrate`) whose T_W_C, and intrinsics when it has "
                            "them, replace the recording's; empty: the recording's own");
    s.choice("mode", "follow", {"follow", "strict"},
             "follow: the recording leads where the pipeline's decisions depart from it (see plugins/replay/README.md); "
             "strict: the first difference in captures or actions stops the run, saying where");
    return s;
  }

  ActionResult replayPush(const PushAction& asked) override {
    const auto& actions = reader_->actions();
    const std::size_t k = next_action_;
    if (k == actions.size())
      return refuse("a push", "the recording holds no more actions" + lastActionNote());
    const RecordedAction& recorded = actions[k];
    if (recorded.type != RecordedAction::Type::Push)
      return refuse("a push",
                    "the recording's next action " + describe(recorded) + " is a support change: its loop " +
                        std::to_string(recorded.loop + 1) + " holds no more pushes; the object stays where it is");
    checkCapturesStrictly(recorded);
    const Eigen::Vector3d d = recorded.push.contact_W - asked.contact_W;
    const double angle = std::acos(std::clamp(recorded.push.direction_W.dot(asked.direction_W), -1.0, 1.0)) * 180 / M_PI;
    log().debug("replay: push " + describe(recorded) + "; the recorded contact lies " +
                std::to_string(d.norm() * 1e3) + " mm and its direction " + std::to_string(angle) +
                " deg from the asked one");
    return play(k, "");
  }

  ActionResult replaySupportChange(const SupportChangeAction& asked) override {
    const auto& actions = reader_->actions();
    const std::string what = "support change " + asked.task.name();
    std::size_t k = next_action_;
    if (k == actions.size()) return refuse(what, "the recording holds no more actions" + lastActionNote());
    if (actions[k].type == RecordedAction::Type::Push) {
      std::size_t j = k;
      while (j < actions.size() && actions[j].type == RecordedAction::Type::Push) ++j;
      const std::string pushes_on = "the recording pushes on: its next action is " + describe(actions[k]);
      if (strict_) fail(what, pushes_on);
      if (j == actions.size())
        return refuse(what, pushes_on + " and it holds no support change after it (it ends with " +
                                describe(actions.back()) + ")");
      log().warn("replay: the pipeline ends the loop earlier than the recording did; skipping the recorded pushes #" +
                 std::to_string(k) + " to #" + std::to_string(j - 1) + " and their frames " +
                 std::to_string(actions[k].frames_before) + " to " + std::to_string(actions[j].frames_before - 1) +
                 " to reach the recorded support change " + describe(actions[j]));
      k = j;
    }
    checkCapturesStrictly(actions[k]);
    if (actions[k].support_change.task == asked.task) return play(k, "");
    const std::string other = "the recording's support change " + describe(actions[k]) + " has another task";
    if (strict_) fail(what, other);
    // The same loop's later tries: the recorded attempt with the asked task, if it was tried.
    for (std::size_t j = k + 1; j < actions.size() && actions[j].type == RecordedAction::Type::SupportChange &&
                                actions[j].loop == actions[k].loop;
         ++j)
      if (actions[j].support_change.task == asked.task) {
        log().info("replay: " + what + " is the recorded " + describe(actions[j]) + "; skipping the recorded tries #" +
                   std::to_string(k) + " to #" + std::to_string(j - 1) + " before it");
        return play(j, "");
      }
    log().warn("replay: the pipeline asks for " + what + " but the recording did " + describe(actions[k]) +
               "; replaying the recorded one (its frames show that)");
    return play(k, " (replayed the recorded " + actions[k].support_change.task.name() + "; the pipeline asked for " +
                       asked.task.name() + ")");
  }

  const recording::Reader& recordingRead() const override { return *reader_; }
  std::size_t currentFrame() const override { return last_returned_ < 0 ? 0 : std::size_t(last_returned_); }
  int currentLoop() const override {
    const auto& actions = reader_->actions();
    if (actions.empty()) return 0;
    if (next_action_ < actions.size()) return actions[next_action_].loop;
    const RecordedAction& last = actions.back();
    return last.loop + (last.type == RecordedAction::Type::SupportChange && last.result.success ? 1 : 0);
  }

 protected:
  void onConfigure(const Params& params, Context& context) override {
    (void)context;
    const std::string& pose_file = params.text("pose_file");
    if (!pose_file.empty()) {
      try {
        (void)recording::readCameraFile(pose_file);
      } catch (const Error& error) {
        throw ConfigError("pose_file", error.what());
      }
    }
    try {
      reader_ = std::make_unique<recording::Reader>(params.text("recording"), pose_file);
      reader_->checkImages();  // a damaged recording is refused now, not half way through the run
    } catch (const Error& error) {
      throw ConfigError("recording", error.what());
    }
    strict_ = params.text("mode") == "strict";
    const std::size_t frames = reader_->frameCount(), actions = reader_->actions().size();
    log().info("replaying " + std::to_string(frames) + " frames and " + std::to_string(actions) + " arm actions of " +
               reader_->folder() + (reader_->hasTruth() ? " (with the object's ground truth)" : "") + ", mode " +
               params.text("mode"));
  }

  Intrinsics doIntrinsics() const override { return reader_->intrinsics(); }

  RgbdFrame doCapture() override {
    const std::size_t end = segmentEnd();
    if (cursor_ < end) return deliver(cursor_++);
    const std::string where = "the recording made " + std::to_string(end - segmentStart()) + " captures " +
                              (next_action_ == 0 ? "before its first action"
                               : next_action_ == reader_->actions().size()
                                   ? "after its last action " + describe(reader_->actions().back())
                                   : "between actions " + describe(reader_->actions()[next_action_ - 1]) + " and " +
                                         describe(reader_->actions()[next_action_]));
    if (strict_ || last_returned_ < 0)
      throw Error("replay_camera '" + id() + "': the pipeline asks for a capture the recording does not hold: " + where +
                  (strict_ ? ", and all were returned (mode strict)" : ", none of them a frame to show") +
                  "; recording " + reader_->folder() + ", " + std::to_string(reader_->frameCount()) + " frames");
    log().debug("replay: " + where + "; the scene has not changed: frame " + std::to_string(last_returned_) + " again");
    return deliver(std::size_t(last_returned_));
  }

  void onSaveState(StateWriter& out) const override {
    out.put(std::uint64_t(next_action_)), out.put(std::uint64_t(cursor_)), out.put(last_returned_);
  }
  void onRestoreState(StateReader& in) override {
    next_action_ = std::size_t(in.read<std::uint64_t>());
    cursor_ = std::size_t(in.read<std::uint64_t>());
    in.get(last_returned_);
    if (next_action_ > reader_->actions().size() || cursor_ > reader_->frameCount() ||
        last_returned_ >= std::int64_t(reader_->frameCount()))
      in.corrupt();
    cached_.reset();
  }

 private:
  std::size_t segmentStart() const {
    return next_action_ == 0 ? 0 : std::size_t(reader_->actions()[next_action_ - 1].frames_before);
  }
  std::size_t segmentEnd() const {
    const auto& actions = reader_->actions();
    return next_action_ < actions.size() ? std::size_t(actions[next_action_].frames_before) : reader_->frameCount();
  }

  RgbdFrame deliver(std::size_t index) {
    if (!cached_ || cached_index_ != index) {
      cached_ = reader_->frame(index);
      cached_index_ = index;
    }
    last_returned_ = std::int64_t(index);
    return *cached_;
  }

  /// Replays recorded action k: its result, and the camera moves on to the frames after it.
  ActionResult play(std::size_t k, const std::string& note) {
    const RecordedAction& recorded = reader_->actions()[k];
    next_action_ = k + 1;
    cursor_ = std::size_t(recorded.frames_before);
    ActionResult result = recorded.result;
    result.message += note + " [replayed action #" + std::to_string(k) + "]";
    return result;
  }

  /// An action the recording does not hold: an Error in strict mode, else a
  /// failure the pipeline handles like a robot's (nothing moved).
  ActionResult refuse(const std::string& asked, const std::string& why) {
    if (strict_) fail(asked, why);
    ActionResult result;
    result.success = false;
    result.message = "replay: not carried out: " + why;
    log().warn("replay: the pipeline asks for " + asked + " after frame " + std::to_string(currentFrame()) + "; " + why +
               "; reporting it as failed");
    return result;
  }

  [[noreturn]] void fail(const std::string& asked, const std::string& why) const {
    throw Error("replay (mode strict): the pipeline asks for " + asked + " after frame " +
                std::to_string(last_returned_ < 0 ? 0 : last_returned_) + " of " + reader_->folder() + ", but " + why +
                "; the replay stops here (mode follow lets the recording lead)");
  }

  void checkCapturesStrictly(const RecordedAction& recorded) const {
    if (!strict_ || cursor_ == std::size_t(recorded.frames_before)) return;
    throw Error("replay (mode strict): before action " + describe(recorded) + " the recording made " +
                std::to_string(recorded.frames_before - segmentStart()) + " captures since the previous action, the "
                "pipeline " + std::to_string(cursor_ - segmentStart()) + " (recording " + reader_->folder() + ")");
  }

  std::string lastActionNote() const {
    return reader_->actions().empty() ? " (it has none)" : " (its last was " + describe(reader_->actions().back()) + ")";
  }

  std::unique_ptr<recording::Reader> reader_;
  bool strict_ = false;
  std::size_t next_action_ = 0;   ///< the recorded action the arm replays next
  std::size_t cursor_ = 0;        ///< the next frame to return within the current segment
  std::int64_t last_returned_ = -1;
  std::optional<RgbdFrame> cached_;
  std::size_t cached_index_ = 0;
};

/// The arm's recorded reachability and path cost of each candidate support
/// change (motion_estimates.jsonl), so that the planner weighs the candidates
/// as it did in the recorded run. Pushes: counted as reachable (the recording
/// holds only the pushes that were carried out).
class RecordedMotionCosts final : public MotionCostModel {
 public:
  explicit RecordedMotionCosts(const ReplaySession& session) : session_(session) {}
  MotionEstimate estimatePush(const PushAction&) const override { return {true, 0.0, ""}; }
  MotionEstimate estimateSupportChange(const SupportChangeAction& action) const override {
    const int loop = session_.currentLoop();
    if (const MotionEstimate* recorded = session_.recordingRead().estimate(loop, action.task)) return *recorded;
    return {true, 0.0, "not in the recording (loop " + std::to_string(loop + 1) + "): counted as reachable"};
  }

 private:
  const ReplaySession& session_;
};

class ReplayArm final : public Arm {
 public:
  static constexpr const char* kSummary = "the recorded result of each arm action of a recording (via its replay_camera)";

  static ParamSchema parameters() {
    ParamSchema s;
    s.instance("camera", "camera", "camera", "the replay_camera whose recording holds the actions");
    return s;
  }

 protected:
  void onConfigure(const Params& params, Context& context) override {
    session_ = &sessionOf(context.instance<Camera>(params.text("camera")), "camera", params.text("camera"));
    if (session_->recordingRead().hasEstimates()) costs_ = std::make_unique<RecordedMotionCosts>(*session_);
  }
  const MotionCostModel* doMotionCost() const override { return costs_.get(); }
  ActionResult doPush(const PushAction& action) override { return session_->replayPush(action); }
  ActionResult doChangeSupport(const SupportChangeAction& action) override {
    return session_->replaySupportChange(action);
  }

 private:
  ReplaySession* session_ = nullptr;
  std::unique_ptr<RecordedMotionCosts> costs_;
};

class RecordedTruth final : public GroundTruth {
 public:
  explicit RecordedTruth(const ReplaySession& session) : session_(session) {}
  Pose3 objectPose() const override { return session_.recordingRead().truth(session_.currentFrame()); }
  TriangleMesh objectMesh() const override { return *session_.recordingRead().objectMesh(); }
  std::string objectName() const override { return session_.recordingRead().objectName(); }

 private:
  const ReplaySession& session_;
};

class ReplayWorld final : public World {
 public:
  static constexpr const char* kSummary =
      "the recorded ground truth (object pose at every frame, true mesh) of a recording, for evaluation";

  static ParamSchema parameters() {
    ParamSchema s;
    s.instance("camera", "camera", "camera", "the replay_camera whose recording holds groundtruth.txt and the mesh");
    return s;
  }

 protected:
  void onConfigure(const Params& params, Context& context) override {
    const ReplaySession& session =
        sessionOf(context.instance<Camera>(params.text("camera")), "camera", params.text("camera"));
    const recording::Reader& recording = session.recordingRead();
    if (recording.hasTruth() && recording.objectMesh())
      truth_ = std::make_unique<RecordedTruth>(session);
    else
      log().warn("the recording " + recording.folder() + " holds " +
                 (recording.hasTruth() ? "no object_mesh.ply" : "no object trajectory (groundtruth.txt from aom)") +
                 ": no ground truth to evaluate against (a recording of real hardware has none)");
  }
  void doAdvance(double seconds) override { time_ += seconds; }
  double doTime() const override { return time_; }
  const GroundTruth* doGroundTruth() const override { return truth_.get(); }
  void onSaveState(StateWriter& out) const override { out.put(time_); }
  void onRestoreState(StateReader& in) override { in.get(time_); }

 private:
  std::unique_ptr<RecordedTruth> truth_;
  double time_ = 0.0;
};

}  // namespace

AOM_PLUGIN(camera, ReplayCamera, "replay_camera")
AOM_PLUGIN(arm, ReplayArm, "replay_arm")
AOM_PLUGIN(world, ReplayWorld, "replay_world")

}  // namespace aom::replay
