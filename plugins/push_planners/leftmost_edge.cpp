// leftmost_edge (leftmost_edge.hpp): its parameters, its state for resume and the
// plan of one call.
#include <aom/text.hpp>
#include "leftmost_edge.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "push_scale.hpp"

namespace aom::push_planners {

double quantile(std::vector<double> values, double q) {
  const std::size_t k = std::min(values.size() - 1, std::size_t(q * double(values.size() - 1) + 0.5));
  std::nth_element(values.begin(), values.begin() + std::ptrdiff_t(k), values.end());
  return values[k];
}

ParamSchema LeftmostEdge::parameters() {
  ParamSchema s;
  s.real("push_height", 0.0, "m", "height of the push point above the table (lowered to half the object's "
                                  "height when above 80 % of it); 0: derived at each stance from its first view, "
                                  "below 0.8 x the footprint's narrower half / 0.7 (the highest table friction "
                                  "assumed) so that the push slides the object rather than tipping it, and at most "
                                  "half its height").range(0.0, 0.5);
  s.real("push_distance", 0.0, "m", "how far the gripper travels after contact; 0: derived at each stance, 0.4 "
                                    "of the footprint's narrower side within 15-50 mm").range(0.0, 0.3);
  s.real("edge_inset", 0.0, "m", "push point's distance from the silhouette edge along the face, so the "
                                 "paddle meets the face and not the corner; 0: derived at each stance, 0.15 of "
                                 "the footprint's narrower side within 5-20 mm").range(0.0, 0.2);
  s.real("left_fraction", 0.3, "", "a carried point stays while its image column lies within this left share "
                                   "of the object's image extent").range(0.01, 1.0);
  s.real("segment_fraction", 0.2, "", "left share of the image extent of the object's sides whose side points "
                                      "fit the face").range(0.02, 1.0);
  s.real("fit_tolerance", 0.004, "m", "largest distance of a face point from the fitted line on the table")
      .range(0.0005, 0.05);
  s.integer("ransac_iterations", 200, "", "line samples tried on the face footprint").range(10, 100000);
  s.integer("min_points", 30, "points", "fewest face points needed for a fit").range(3, 1000000);
  s.real("surface_tolerance", 0.01, "m", "a carried point farther than this from the cloud is re-chosen")
      .range(0.0005, 0.2);
  s.real("min_rotation_deg", 5.0, "deg", "a push that turned the object less than this is re-chosen")
      .range(0.0, 90.0);
  s.real("max_drift", 0.03, "m", "when the method's push would leave the object's footprint centre farther than "
                                 "this from where the loop started (predicted with the last push's displacement), "
                                 "push a side back towards the start instead, near the end that keeps the turning "
                                 "sense; 1 m turns the correction off").range(0.002, 1.0);
  s.real("min_lever_ratio", 0.6, "", "when the left-face push's lever (its line's distance from the footprint "
                                     "centre) is below this share of the longest lever of a footprint side that "
                                     "turns the object the same way and pushes it the same way, push that side "
                                     "instead: a short left face turns the object little and shoves it far; 0 keeps "
                                     "the left face always").range(0.0, 1.0);
  s.flag("try_alternatives", true, "when the chosen push is unreachable, try other insets and heights on the same "
                                   "face, then the footprint's other sides, before returning it with a warning");
  s.instance("arm", "arm", "", "arm whose motion cost model says whether a push is reachable (empty: skip)");
  return s;
}

void LeftmostEdge::onConfigure(const Params& params, Context& context) {
  given_height_ = push_height_ = params.real("push_height");
  given_distance_ = push_distance_ = params.real("push_distance");
  given_inset_ = edge_inset_ = params.real("edge_inset");
  left_fraction_ = params.real("left_fraction");
  segment_fraction_ = params.real("segment_fraction");
  fit_tolerance_ = params.real("fit_tolerance");
  iterations_ = int(params.integer("ransac_iterations"));
  min_points_ = std::size_t(params.integer("min_points"));
  surface_tolerance_ = params.real("surface_tolerance");
  min_rotation_rad_ = params.real("min_rotation_deg") * kDeg;
  max_drift_ = params.real("max_drift");
  min_lever_ratio_ = params.real("min_lever_ratio");
  try_alternatives_ = params.flag("try_alternatives");
  arm_id_ = params.text("arm");
  if (!arm_id_.empty()) arm_ = &context.instance<Arm>(arm_id_);
}

void LeftmostEdge::onSaveState(StateWriter& out) const {
  out.put(carried_.has_value());
  if (carried_) out.put(carried_->contact_W), out.put(carried_->direction_W), out.put(carried_->distance);
  out.put(last_corrective_);
  for (const auto* centre : {&anchor_, &last_centre_}) {
    out.put(centre->has_value());
    if (*centre) out.put(**centre);
  }
  out.put(anchor_loop_);
  out.put(last_shift_);
  out.put(push_height_), out.put(push_distance_), out.put(edge_inset_);
  out.put(round_stance_);
}

void LeftmostEdge::onRestoreState(StateReader& in) {
  carried_.reset();
  if (in.read<bool>()) {
    PushAction& action = carried_.emplace();
    in.get(action.contact_W), in.get(action.direction_W), in.get(action.distance);
  }
  in.get(last_corrective_);
  for (auto* centre : {&anchor_, &last_centre_}) {
    centre->reset();
    if (in.read<bool>()) in.get(centre->emplace());
  }
  in.get(anchor_loop_);
  in.get(last_shift_);
  in.get(push_height_), in.get(push_distance_), in.get(edge_inset_);
  in.get(round_stance_);
}

PushPlan LeftmostEdge::doPlan(const RgbdFrame& frame, const PointCloud& object_W, const PushHistory& history) {
  // The planner carries the push it planned; history.previous stands in when this
  // instance planned nothing yet (a resumed loop). Taken out first so that a call
  // that throws leaves no stale point behind.
  if (history.step == 0) {  // a loop starts: nothing to carry over from the last one
    carried_.reset();
    last_corrective_ = false;
  }
  const std::optional<PushAction> previous = carried_ ? carried_ : history.previous;
  const bool after_correction = last_corrective_;
  carried_.reset();
  last_corrective_ = false;
  const ObjectView view = look(frame, object_W);
  const bool stance_starts = history.step == 0 || push_height_ <= 0.0;  // push_height_ > 0 once derived
  if (stance_starts) round_stance_ = looksRound(view);
  const std::optional<RoundFootprint> round = round_stance_ ? roundOf(view) : std::nullopt;
  std::optional<Segment> face;
  const Footprint footprint = round ? circleFootprint(*round) : footprintOf(view, face.emplace(fitLeftFace(frame, view)));
  if (stance_starts) scaleToStance(view, footprint);
  const std::string anchored = updateAnchor(footprint, history);
  PushPlan plan = round ? rimPushPlan(frame, view, *round)
                        : methodPush(frame, view, *face, footprint, history, previous, after_correction);
  // The drift this push would leave, assuming the object moves about as far as
  // the last push moved it (the milk box: 25-45 mm a push), along the push.
  const Eigen::Vector2d after = footprint.centre + last_shift_ * plan.action.direction_W.head<2>();
  const double drift = (footprint.centre - *anchor_).norm(), predicted = (after - *anchor_).norm();
  if (predicted > max_drift_) {
    std::optional<PushPlan> back = round ? correctRound(*round, plan, drift, predicted)
                                         : correct(view, *face, footprint, drift, predicted);
    if (back) plan = *back;
  }
  plan.reason += "; " + (anchored.empty() ? "" : anchored + ", ") + "drift " + fixed(1000 * drift, 0) + " mm, " +
                 fixed(1000 * predicted, 0) + " mm after the method's push (max_drift " +
                 fixed(1000 * max_drift_, 0) + " mm)";
  carried_ = plan.action;
  log().debug("push at " + fixed(plan.action.contact_W.x(), 3) + " " + fixed(plan.action.contact_W.y(), 3) + " " +
              fixed(plan.action.contact_W.z(), 3) + " along " + fixed(plan.action.direction_W.x(), 2) + " " +
              fixed(plan.action.direction_W.y(), 2) + ": " + plan.reason);
  return plan;
}

void LeftmostEdge::scaleToStance(const ObjectView& view, const Footprint& footprint) {
  StanceSize size;
  size.top = view.top;
  size.half_narrow = std::min(footprint.half[0], footprint.half[1]);
  size.half_wide = std::max(footprint.half[0], footprint.half[1]);
  const PushScale scale = derivePushScale(size, given_height_, given_distance_, given_inset_);
  push_height_ = scale.height.value;
  push_distance_ = scale.distance.value;
  edge_inset_ = scale.inset.value;
  const std::pair<const char*, const PushSetting*> settings[] = {
      {"push_height", &scale.height}, {"push_distance", &scale.distance}, {"edge_inset", &scale.inset}};
  for (const auto& [key, setting] : settings)
    if (setting->derived) context().reportDerived(key, fixed(1000 * setting->value, 0) + " mm", setting->reason);
}

AOM_PLUGIN(push_planner, LeftmostEdge, "leftmost_edge")

}  // namespace aom::push_planners
