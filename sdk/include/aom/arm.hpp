#pragma once
// Kind "arm": carries out pushes and support changes. What an arm can tell
// beyond that is a separate, optional capability (MotionCostModel), so that a
// person-in-the-loop arm or a logging arm implements only what it can.
// ObjectDisturbance is the other optional capability: moving the object as an
// outside agent would (fault injection, tests), never used by the pipeline.
#include <cmath>
#include <string>

#include "kind_checks.hpp"
#include "plugin.hpp"
#include "types.hpp"

namespace aom {

/// Optional capability: reachability and path cost of actions before they run.
class MotionCostModel {
 public:
  virtual ~MotionCostModel() = default;
  virtual MotionEstimate estimatePush(const PushAction& action) const = 0;
  virtual MotionEstimate estimateSupportChange(const SupportChangeAction& action) const = 0;
};

/// Optional capability: moves the object as an outside agent would (a person's
/// hand, an object that slips from the fingers), for fault injection
/// (`faulty_arm`) and tests. The pipeline never calls it. Nothing comes back:
/// where the object ends up is, as always, the camera's to find out. A
/// simulated arm implements it through its world; a real cell could honour it
/// by asking a person (the manual arm's prompt), or not offer it.
class ObjectDisturbance {
 public:
  virtual ~ObjectDisturbance() = default;
  /// Slides the object by `shift_W` (m, along the table) and turns it by
  /// `yaw_rad` about the vertical through its centre, then lets it settle.
  virtual void nudgeObject(const Eigen::Vector2d& shift_W, double yaw_rad) = 0;
  /// Turns the object a quarter turn (sign of `direction`) about the
  /// horizontal table axis at `axis_angle_rad` from +x through its centre, so
  /// that a neighbouring side faces down, then lets it settle.
  virtual void tipObject(double axis_angle_rad, double direction) = 0;
  /// Lifts the object by `height` m, turns it by `tumble_rad` about the
  /// horizontal axis at `axis_angle_rad` from +x and lets it fall and settle:
  /// a grasp that lost it on the way up.
  virtual void dropObject(double height, double tumble_rad, double axis_angle_rad) = 0;
};

class Arm : public Plugin {
 public:
  static constexpr const char* kKind = "arm";
  const char* kind() const final { return kKind; }

  ActionResult push(const PushAction& action) {
    checkPush(action);
    return timed("push", [&] { return doPush(action); });
  }
  ActionResult changeSupport(const SupportChangeAction& action) {
    detail::requireInput(action.obb.extents.allFinite() && (action.obb.extents.array() > 0.0).all() &&
                             isRigid(action.obb.T_W_B, 1e-4),
                         context(), "changeSupport needs an OBB with positive extents and a rigid pose");
    return timed("change_support", [&] { return doChangeSupport(action); });
  }
  /// nullptr when the arm cannot predict reachability or cost. The estimates
  /// are the arm's calls like any other: timed and watched (`estimate_push`,
  /// `estimate_support_change`, under pipeline.plugin_timeout_s.arm).
  const MotionCostModel* motionCost() const { return doMotionCost() != nullptr ? &watched_motion_cost_ : nullptr; }
  /// nullptr when the arm cannot move the object as an outside agent would.
  ObjectDisturbance* disturbance() { return doDisturbance(); }

 protected:
  virtual ActionResult doPush(const PushAction& action) = 0;
  virtual ActionResult doChangeSupport(const SupportChangeAction& action) = 0;
  virtual const MotionCostModel* doMotionCost() const { return nullptr; }
  virtual ObjectDisturbance* doDisturbance() { return nullptr; }

 private:
  /// The arm's own model, each estimate through Plugin::timed.
  class WatchedMotionCost final : public MotionCostModel {
   public:
    explicit WatchedMotionCost(const Arm& arm) : arm_(arm) {}
    MotionEstimate estimatePush(const PushAction& action) const override {
      return arm_.timed("estimate_push", [&] { return arm_.doMotionCost()->estimatePush(action); });
    }
    MotionEstimate estimateSupportChange(const SupportChangeAction& action) const override {
      return arm_.timed("estimate_support_change", [&] { return arm_.doMotionCost()->estimateSupportChange(action); });
    }

   private:
    const Arm& arm_;
  };

  void checkPush(const PushAction& action) {
    const double norm = action.direction_W.norm();
    detail::requireInput(action.contact_W.allFinite() && std::abs(norm - 1.0) < 1e-6, context(),
                         "push direction must be a finite unit vector; its norm is " + std::to_string(norm) +
                             "; normalise it");
    detail::requireInput(std::isfinite(action.distance) && action.distance > 0.0, context(),
                         "push distance must be > 0 m; got " + std::to_string(action.distance));
  }

  const WatchedMotionCost watched_motion_cost_{*this};
};

namespace kinds { using arm = Arm; }

}  // namespace aom
