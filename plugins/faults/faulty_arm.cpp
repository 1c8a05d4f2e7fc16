// faulty_arm: another arm of the config, with seeded faults: a push that
// slips (no motion) or overshoots, the object nudged after a push as if by a
// person, a grasp that drops the object, a support change that lands on
// another side, a call that throws or hangs, the process killed at a call.
// It reports what the arm would (a slipped push looks done; a dropped grasp is
// a slipped grasp); the faults go to the run folder's faults.jsonl only.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <thread>

#include <aom/arm.hpp>

#include "fault_support.hpp"

namespace aom::faults {
namespace {

enum ArmFault : std::uint64_t { kThrow = 1, kHang, kKill, kPushKind, kNudge, kChangeKind };

constexpr double kDeg = M_PI / 180.0;

class FaultyArm final : public Arm {
 public:
  static constexpr const char* kSummary =
      "fault injection: another arm whose pushes slip or overshoot, whose grasps drop, and whose calls throw, hang "
      "or kill the process at seeded rates";
  static ParamSchema parameters() {
    ParamSchema s;
    s.instance("arm", "arm", "", "the arm that carries out the actions").required();
    s.integer("seed", 0, "", "seed of the faults (0: the instance's seed, from the run's)").atLeast(0);
    s.real("slip_rate", 0.0, "", "share of pushes that slip: the finger slides off, the object does not move, the arm "
                                 "reports the push done").range(0.0, 1.0);
    s.real("overshoot_rate", 0.0, "", "share of pushes that travel overshoot_factor times the distance asked")
        .range(0.0, 1.0);
    s.real("overshoot_factor", 2.0, "", "how much further an overshooting push travels").range(1.0, 10.0);
    s.real("nudge_rate", 0.0, "", "share of pushes after which the object is moved as if by a person").range(0.0, 1.0);
    s.reals("nudge_shift", {0.02, 0.05}, "m", "shortest and longest slide of a nudge, in a random direction")
        .range(0.0, 0.3).elements(2);
    s.reals("nudge_turn_deg", {10.0, 30.0}, "deg", "smallest and largest turn of a nudge, either way")
        .range(0.0, 180.0).elements(2);
    s.real("drop_rate", 0.0, "", "share of grasped support changes (not tips) whose grasp drops the object on the "
                                 "way up (the arm senses the lost load and reports a slipped grasp)").range(0.0, 1.0);
    s.reals("drop_height", {0.04, 0.12}, "m", "lowest and highest fall of a dropped object").range(0.0, 0.5).elements(2);
    s.real("wrong_side_rate", 0.0, "", "share of support changes that end with the object on a neighbouring side "
                                       "(the arm reports the change done)").range(0.0, 1.0);
    s.real("throw_rate", 0.0, "", "share of arm calls that fail with a device error (half before the motion, half "
                                  "after it)").range(0.0, 1.0);
    s.real("hang_rate", 0.0, "", "share of arm calls that do not return for hang_seconds; at most once a run folder "
                                 "(the watchdog, pipeline.plugin_timeout_s.arm, then stops the run)").range(0.0, 1.0);
    s.real("hang_seconds", 900.0, "s", "how long a hung call blocks before it fails").range(0.0, 86400.0);
    s.real("kill_rate", 0.0, "", "share of arm calls at which the process ends at once (as if killed; at most once a "
                                 "run folder, so that --resume goes on)").range(0.0, 1.0);
    s.integer("kill_exit_status", 86, "", "exit status of a killed process (the campaign resumes runs that end with it)")
        .range(1, 125);
    return s;
  }

 protected:
  void onConfigure(const Params& params, Context& context) override {
    inner_ = &context.instance<Arm>(params.text("arm"));
    seed_ = params.integer("seed") > 0 ? std::uint64_t(params.integer("seed")) : context.seed();
    slip_ = params.real("slip_rate");
    overshoot_ = params.real("overshoot_rate");
    overshoot_factor_ = params.real("overshoot_factor");
    nudge_ = params.real("nudge_rate");
    nudge_shift_ = params.reals("nudge_shift");
    nudge_turn_ = params.reals("nudge_turn_deg");
    drop_ = params.real("drop_rate");
    drop_height_ = params.reals("drop_height");
    wrong_side_ = params.real("wrong_side_rate");
    throw_ = params.real("throw_rate");
    hang_ = params.real("hang_rate");
    hang_seconds_ = params.real("hang_seconds");
    kill_ = params.real("kill_rate");
    kill_status_ = int(params.integer("kill_exit_status"));
    // Rules across keys; the first broken one is reported (the schema has checked each key).
    if (slip_ + overshoot_ > 1.0 + 1e-12)
      throw ConfigError("overshoot_rate", number(overshoot_) + " with slip_rate " + number(slip_) +
                                              ": a push either slips or overshoots, so the two rates must add up to "
                                              "at most 1; lower one of them");
    if (drop_ + wrong_side_ > 1.0 + 1e-12)
      throw ConfigError("wrong_side_rate", number(wrong_side_) + " with drop_rate " + number(drop_) +
                                               ": a support change either drops or lands on another side, so the two "
                                               "rates must add up to at most 1; lower one of them");
    for (const auto& [key, range] : {std::pair{"nudge_shift", nudge_shift_}, {"nudge_turn_deg", nudge_turn_},
                                     {"drop_height", drop_height_}})
      if (range[0] > range[1])
        throw ConfigError(key, "[" + number(range[0]) + ", " + number(range[1]) +
                                   "]: the lowest must not exceed the highest; swap them");
    log_.open(context, "faulty_arm");
    hung_ = log_.alreadyHappened("hang");
    killed_ = log_.alreadyHappened("kill");
  }

  ActionResult doPush(const PushAction& requested) override {
    const std::uint64_t call = ++calls_;
    const bool throw_after = beforeCall(call);
    const double kind = draw(seed_, call, kPushKind);
    ActionResult result;
    if (kind < slip_) {
      log_.write(call, "push_slip", "\"distance\":" + number(requested.distance));
      result = {true, "pushed", 0.0, Pose3::Identity()};
    } else if (kind < slip_ + overshoot_) {
      PushAction action = requested;
      action.distance *= overshoot_factor_;
      log_.write(call, "push_overshoot", "\"distance\":" + number(requested.distance) +
                                             ",\"travelled\":" + number(action.distance));
      result = inner_->push(action);
    } else {
      result = inner_->push(requested);
    }
    if (draw(seed_, call, kNudge) < nudge_) nudge(call);
    if (throw_after) throwDeviceError(call, true);
    return result;
  }

  ActionResult doChangeSupport(const SupportChangeAction& action) override {
    const std::uint64_t call = ++calls_;
    const bool throw_after = beforeCall(call);
    const double kind = draw(seed_, call, kChangeKind);
    ObjectDisturbance* world = inner_->disturbance();
    ActionResult result;
    // A tip is a push, not a grasp: it has nothing to drop.
    const bool grasped = !action.task.tip;
    if (grasped && kind < drop_ && world != nullptr) {
      const double height = drop_height_[0] + (drop_height_[1] - drop_height_[0]) * draw(seed_, call, kChangeKind, 1);
      const double tumble = (2.0 * draw(seed_, call, kChangeKind, 2) - 1.0) * M_PI;
      const double axis = draw(seed_, call, kChangeKind, 3) * M_PI;
      world->dropObject(height, tumble, axis);
      log_.write(call, "grasp_drop", "\"task\":\"" + action.task.name() + "\",\"height\":" + number(height) +
                                         ",\"tumble_deg\":" + number(tumble / kDeg));
      result = {false, "grasp slipped: the held load fell to 0 N while lifting", 0.0, Pose3::Identity()};
    } else {
      if (grasped && kind < drop_)
        log_.write(call, "grasp_drop", "\"applied\":false,\"why\":\"the arm offers no ObjectDisturbance\"");
      result = inner_->changeSupport(action);
      if (result.success && kind >= drop_ && kind < drop_ + wrong_side_) {
        if (world != nullptr) {
          // About one of the two box axes nearest the table (from the estimated OBB the
          // pipeline gave, moved by the motion the arm intended): a neighbouring side lands down.
          const Eigen::Matrix3d R = (result.intended_motion_W * action.obb.T_W_B).linear();
          int lowest[3] = {0, 1, 2};
          std::sort(lowest, lowest + 3, [&](int a, int b) { return std::abs(R(2, a)) < std::abs(R(2, b)); });
          const Eigen::Vector3d box_axis = R.col(lowest[draw(seed_, call, kChangeKind, 4) < 0.5 ? 0 : 1]);
          const double axis = std::atan2(box_axis.y(), box_axis.x());
          const double direction = draw(seed_, call, kChangeKind, 5) < 0.5 ? -1.0 : 1.0;
          world->tipObject(axis, direction);
          log_.write(call, "wrong_side", "\"task\":\"" + action.task.name() + "\",\"axis_deg\":" + number(axis / kDeg) +
                                             ",\"direction\":" + number(direction));
        } else {
          log_.write(call, "wrong_side", "\"applied\":false,\"why\":\"the arm offers no ObjectDisturbance\"");
        }
      }
    }
    if (throw_after) throwDeviceError(call, true);
    return result;
  }

  const MotionCostModel* doMotionCost() const override { return inner_->motionCost(); }
  ObjectDisturbance* doDisturbance() override { return inner_->disturbance(); }
  void onSaveState(StateWriter& out) const override { out.put(calls_); }
  void onRestoreState(StateReader& in) override { in.get(calls_); }

 private:
  /// The faults that strike before the motion: kill, hang, throw. True when
  /// the call is to throw after its motion instead.
  bool beforeCall(std::uint64_t call) {
    if (!killed_ && draw(seed_, call, kKill) < kill_) {
      log_.write(call, "kill", "\"exit_status\":" + std::to_string(kill_status_));
      log().warn("ending the process now (exit status " + std::to_string(kill_status_) + ")");
      std::fflush(nullptr);
      std::_Exit(kill_status_);
    }
    if (!hung_ && draw(seed_, call, kHang) < hang_) {
      hung_ = true;
      log_.write(call, "hang", "\"seconds\":" + number(hang_seconds_));
      const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(hang_seconds_);
      while (std::chrono::steady_clock::now() < until) std::this_thread::sleep_for(std::chrono::milliseconds(20));
      throw DeviceError("the arm's controller stopped answering; no reply for " + number(hang_seconds_) + " s");
    }
    if (draw(seed_, call, kThrow) < throw_) {
      if (draw(seed_, call, kThrow, 1) < 0.5) throwDeviceError(call, false);
      return true;
    }
    return false;
  }

  [[noreturn]] void throwDeviceError(std::uint64_t call, bool after_motion) const {
    log_.write(call, "arm_error", std::string("\"after_motion\":") + (after_motion ? "true" : "false"));
    throw DeviceError(after_motion ? "the arm's controller reported a fault at the end of the motion"
                                   : "the arm's controller refused the command (communication fault)");
  }

  void nudge(std::uint64_t call) {
    ObjectDisturbance* world = inner_->disturbance();
    if (world == nullptr) {
      log_.write(call, "nudge", "\"applied\":false,\"why\":\"the arm offers no ObjectDisturbance\"");
      return;
    }
    const double shift = nudge_shift_[0] + (nudge_shift_[1] - nudge_shift_[0]) * draw(seed_, call, kNudge, 1);
    const double heading = 2.0 * M_PI * draw(seed_, call, kNudge, 2);
    const double turn = (nudge_turn_[0] + (nudge_turn_[1] - nudge_turn_[0]) * draw(seed_, call, kNudge, 3)) *
                        (draw(seed_, call, kNudge, 4) < 0.5 ? -1.0 : 1.0);
    world->nudgeObject(shift * Eigen::Vector2d(std::cos(heading), std::sin(heading)), turn * kDeg);
    log_.write(call, "nudge", "\"shift_m\":" + number(shift) + ",\"heading_deg\":" + number(heading / kDeg) +
                                  ",\"turn_deg\":" + number(turn));
  }

  Arm* inner_ = nullptr;
  std::uint64_t seed_ = 0, calls_ = 0;
  double slip_ = 0, overshoot_ = 0, overshoot_factor_ = 2, nudge_ = 0, drop_ = 0, wrong_side_ = 0, throw_ = 0,
         hang_ = 0, hang_seconds_ = 900, kill_ = 0;
  std::vector<double> nudge_shift_, nudge_turn_, drop_height_;
  int kill_status_ = 86;
  bool hung_ = false, killed_ = false;
  FaultLog log_;
};

}  // namespace
AOM_PLUGIN(arm, FaultyArm, "faulty_arm")
}  // namespace aom::faults
