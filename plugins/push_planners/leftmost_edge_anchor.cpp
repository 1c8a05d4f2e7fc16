// leftmost_edge: keeping the object in place (anchor, footprint sides, drift
// correction, reachable stand-ins) and carrying the last push with its motion.
#include <aom/text.hpp>
#include "leftmost_edge.hpp"

#include <algorithm>
#include <cmath>
#include <limits>


namespace aom::push_planners {

Footprint LeftmostEdge::footprintOf(const ObjectView& view, const Segment& face) const {
  Footprint footprint;
  footprint.axes[0] = face.normal;
  footprint.axes[1] = face.along;
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();
  for (int k = 0; k < 2; ++k) {
    std::vector<double> positions;
    for (const auto& p : view.points)
      if (p.z() >= 0.1 * view.top) positions.push_back(p.head<2>().dot(footprint.axes[k]));
    const double lo = quantile(positions, 0.005), hi = quantile(positions, 0.995);
    footprint.half[k] = 0.5 * (hi - lo);
    centre += 0.5 * (lo + hi) * footprint.axes[k];
  }
  footprint.centre = centre;
  footprint.left_along = face.left_end > face.right_end ? 1.0 : -1.0;
  return footprint;
}

std::string LeftmostEdge::updateAnchor(const Footprint& footprint, const PushHistory& history) {
  std::string note;
  if (!anchor_ || history.step == 0 || history.loop != anchor_loop_) {
    note = "anchor set where loop " + std::to_string(history.loop + 1) + " starts";
    anchor_ = footprint.centre;
    anchor_loop_ = history.loop;
    last_shift_ = 0.5 * push_distance_;  // a guess until a push was measured: about what the milk box moves
  } else if (history.previous && last_centre_) {
    // How far the last push moved the object, for predicting the next one's drift.
    last_shift_ = std::min((footprint.centre - *last_centre_).norm(), push_distance_);
  }
  last_centre_ = footprint.centre;
  return note;
}

std::vector<LeftmostEdge::Side> LeftmostEdge::sidesOf(const Footprint& footprint, double sense, double height) const {
  const bool image_left = footprint.left_along > 0.0;  // is the side at +axes[1] the one at the image-left end?
  const std::string at_left = "the side at the left face's image-left end", at_other = "the side at its other end";
  const std::string names[4] = {"the left face's side", "the side opposite the left face",
                                image_left ? at_left : at_other, image_left ? at_other : at_left};
  std::vector<Side> sides;
  for (int k = 0; k < 4; ++k) {
    const Eigen::Vector2d m = (k % 2 == 0 ? 1.0 : -1.0) * footprint.axes[k / 2];
    const Eigen::Vector2d t(-m.y(), m.x());
    const double offset = footprint.half[k / 2], span = footprint.half[1 - k / 2];
    const double along = std::max(0.0, span - edge_inset_);
    const Eigen::Vector2d xy = footprint.centre + offset * m + (sense >= 0.0 ? 1.0 : -1.0) * along * t;
    Side side;
    side.name = names[k] + " of the footprint, " + fixed(1000 * std::min(edge_inset_, span), 0) +
                " mm from its end";
    side.action.contact_W = {xy.x(), xy.y(), height};
    side.action.direction_W = {-m.x(), -m.y(), 0.0};
    side.action.distance = push_distance_;
    side.lever = along;
    sides.push_back(side);
  }
  return sides;
}

double LeftmostEdge::turningSense(const Footprint& footprint, const PushAction& push) {
  return cross2(push.contact_W.head<2>() - footprint.centre, push.direction_W.head<2>());
}

std::optional<PushPlan> LeftmostEdge::correct(const ObjectView& view, const Segment& face, const Footprint& footprint,
                                              double drift, double predicted) {
  const double height = pushHeight(view);
  const double sense = turningSense(footprint, leftFacePush(face, edge_inset_, height));
  const Eigen::Vector2d back = (*anchor_ - footprint.centre).normalized();
  const auto aim = [&](const Side& side) { return side.action.direction_W.head<2>().dot(back); };
  std::vector<Side> sides = sidesOf(footprint, sense, height);
  double longest = 0.0;
  for (const Side& side : sides)
    if (aim(side) > 0.0) longest = std::max(longest, side.lever);
  const auto rank = [&](const Side& side) { return (aim(side) > 0.0) + (side.lever >= 0.8 * longest); };
  std::stable_sort(sides.begin(), sides.end(), [&](const Side& a, const Side& b) {
    return rank(a) != rank(b) ? rank(a) > rank(b) : aim(a) > aim(b);
  });
  PushPlan plan;
  plan.rechosen = true;
  plan.action = sides.front().action;
  plan.reason = "chosen anew: drift correction: the footprint centre is " + fixed(1000 * drift, 0) +
                " mm from where the loop started and the method's push would leave it " + fixed(1000 * predicted, 0) +
                " mm away, beyond max_drift = " + fixed(1000 * max_drift_, 0) +
                " mm (raise it to push back less often); pushing " + sides.front().name + ", back towards the start";
  const std::string reach = unreachable(plan.action);
  if (!reach.empty()) {
    std::vector<std::pair<std::string, PushAction>> others;
    for (std::size_t i = 1; i < sides.size(); ++i)
      if (aim(sides[i]) > 0.0) others.push_back({sides[i].name, sides[i].action});
    replaceUnreachable(plan, reach, others);
  }
  // Only when it would end nearer the start than the method's push (not so
  // when the object is at the start and every push moves it beyond max_drift).
  const Eigen::Vector2d after = footprint.centre + last_shift_ * plan.action.direction_W.head<2>();
  if (!((after - *anchor_).norm() < predicted) || !unreachable(plan.action).empty()) return std::nullopt;
  last_corrective_ = true;
  return plan;
}

void LeftmostEdge::replaceUnreachable(PushPlan& plan, const std::string& reach,
                                      const std::vector<std::pair<std::string, PushAction>>& alternatives) const {
  if (try_alternatives_)
    for (const auto& [name, action] : alternatives)
      if (unreachable(action).empty()) {
        plan.action = action;
        plan.reason += "; " + reach + ", so pushing " + name + " instead (reachable)";
        return;
      }
  plan.reason += "; warning: " + reach + (try_alternatives_ ? " and none of " + std::to_string(alternatives.size()) +
                                                                  " alternatives is reachable; move the object "
                                                                  "or the arm's base"
                                                            : " (try_alternatives is off)");
}

PushAction LeftmostEdge::carry(const PushAction& previous, const Pose3& motion_W) {
  PushAction carried = previous;
  carried.contact_W = motion_W * previous.contact_W;
  Eigen::Vector3d v = motion_W.linear() * previous.direction_W;
  v.z() = 0.0;  // pushes run along the table even if the estimate tilts a little
  carried.direction_W = v.norm() > 1e-6 ? v.normalized() : previous.direction_W;
  return carried;
}

std::string LeftmostEdge::whyRechoose(const RgbdFrame& frame, const ObjectView& view, const PushAction& carried,
                                      const Pose3& motion_W, double rotation) const {
  if (!isRigid(motion_W, 1e-4) || !std::isfinite(rotation))
    return "the last motion is not a finite rigid transform with a finite rotation; the registration that "
           "estimated it failed, so the point cannot be carried";
  std::vector<std::string> reasons;
  if (std::abs(rotation) < min_rotation_rad_)
    reasons.push_back("rotation below min_rotation_deg: the last push turned the object " +
                      fixed(rotation / kDeg, 2) + " deg, less than " + fixed(min_rotation_rad_ / kDeg, 2) +
                      " deg (lower min_rotation_deg to keep a point that turns the object slowly)");
  const std::string reach = unreachable(carried);
  if (!reach.empty()) reasons.push_back(reach);
  const double gap = surfaceGap(view, carried.contact_W);
  if (gap > surface_tolerance_)
    reasons.push_back("off the surface: the carried point is " + fixed(1000 * gap, 1) +
                      " mm from the nearest object point, beyond surface_tolerance = " +
                      fixed(1000 * surface_tolerance_, 1) + " mm (raise it if the motion estimate is coarse)");
  const double share = leftShare(frame, view, carried.contact_W);
  if (!(share <= left_fraction_))
    reasons.push_back("not on the left: the carried point's image column lies at " + fixed(share, 2) +
                      " of the object's extent (columns " + fixed(view.left, 0) + " to " + fixed(view.right, 0) +
                      "), beyond left_fraction = " + fixed(left_fraction_, 2));
  std::string joined;
  for (const auto& reason : reasons) joined += (joined.empty() ? "" : "; ") + reason;
  return joined;
}

std::string LeftmostEdge::describe(const RgbdFrame& frame, const ObjectView& view, const PushAction& carried,
                                   double rotation) const {
  return "turned " + fixed(rotation / kDeg, 2) + " deg, " + fixed(1000 * surfaceGap(view, carried.contact_W), 1) +
         " mm from the surface, at " + fixed(leftShare(frame, view, carried.contact_W), 2) +
         " of the image extent from the left" + (arm_ && arm_->motionCost() ? ", reachable" : "");
}

std::string LeftmostEdge::unreachable(const PushAction& action) const {
  const MotionCostModel* cost = arm_ ? arm_->motionCost() : nullptr;
  if (cost == nullptr) return "";
  const MotionEstimate estimate = cost->estimatePush(action);
  if (estimate.reachable) return "";
  return "unreachable: arm '" + arm_id_ + "' cannot carry out the push (" + estimate.reason + ")";
}

double LeftmostEdge::surfaceGap(const ObjectView& view, const Eigen::Vector3d& p) {
  double best = std::numeric_limits<double>::infinity();
  for (const auto& q : view.points) best = std::min(best, (q - p).squaredNorm());
  return std::sqrt(best);
}

double LeftmostEdge::leftShare(const RgbdFrame& frame, const ObjectView& view, const Eigen::Vector3d& p) {
  const double width = std::max(view.right - view.left, 1.0);
  return (column(frame, p) - view.left) / width;
}

}  // namespace aom::push_planners
