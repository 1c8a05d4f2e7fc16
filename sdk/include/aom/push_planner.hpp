#pragma once
// Kind "push_planner": where, in which direction and how far to push next.
#include <cmath>
#include <optional>
#include <string>

#include "kind_checks.hpp"
#include "plugin.hpp"
#include "types.hpp"

namespace aom {

/// What the planner knows about earlier pushes of this loop.
struct PushHistory {
  std::optional<PushAction> previous;             ///< the last push, if any
  Pose3 last_motion_W = Pose3::Identity();        ///< estimated object motion caused by it
  double last_rotation_rad = 0.0;                 ///< its rotation about the table normal
  int loop = 0;  ///< rotation loop, from 0; a new value means the object stands on a new side
  int step = 0;  ///< pushes tried so far in this loop (0: the loop starts: forget what was carried)
  std::string last_failure;  ///< why the arm refused or failed the last push; "" when it did not
};

struct PushPlan {
  PushAction action;
  bool rechosen = false;  ///< true when the push point was chosen anew, not carried
  std::string reason;     ///< why it was (re)chosen
};

class PushPlanner : public Plugin {
 public:
  static constexpr const char* kKind = "push_planner";
  const char* kind() const final { return kKind; }

  PushPlan plan(const RgbdFrame& frame, const PointCloud& object_W, const PushHistory& history) {
    detail::checkFrame(frame, context(), false);
    detail::checkCloud(object_W, context(), "object_W");
    detail::requireInput(!object_W.empty(), context(), "the object cloud is empty");
    PushPlan plan = timed("plan", [&] { return doPlan(frame, object_W, history); });
    detail::requireResult(plan.action.contact_W.allFinite() &&
                              std::abs(plan.action.direction_W.norm() - 1.0) < 1e-6 && plan.action.distance > 0.0,
                          context(), "a push needs a finite contact, a unit direction and a distance > 0");
    return plan;
  }

 protected:
  virtual PushPlan doPlan(const RgbdFrame& frame, const PointCloud& object_W, const PushHistory& history) = 0;
};

namespace kinds { using push_planner = PushPlanner; }

}  // namespace aom
