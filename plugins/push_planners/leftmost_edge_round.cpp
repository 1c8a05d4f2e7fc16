// leftmost_edge on a round footprint (round_footprint.hpp): pushed along a
// tangent inside the rim, so that the finger's friction turns it.
#include <aom/text.hpp>
#include "leftmost_edge.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Eigenvalues>


namespace aom::push_planners {

bool LeftmostEdge::looksRound(const ObjectView& view) const {
  std::string why;
  const std::optional<RoundFootprint> round = fitRound(view, why);
  context().reportDerived("footprint", round ? "round" : "faces",
                          round ? round->describe() + ": pushed along a tangent inside the rim, so the finger's "
                                                      "friction turns it"
                                : "not round: " + why + "; pushed into the face at its left edge");
  return round.has_value();
}

std::optional<RoundFootprint> LeftmostEdge::fitRound(const ObjectView& view, std::string& why) const {
  std::vector<Eigen::Vector2d> xy, normals;
  for (const std::size_t i : sidePoints(view)) {
    xy.push_back(view.points[i].head<2>());
    if (!view.normals.empty()) normals.push_back(view.normals[i].head<2>());
  }
  RoundnessRule rule;
  rule.max_rms = fit_tolerance_;
  rule.min_points = min_points_;
  return fitRoundFootprint(xy, normals, principalHalfExtents(view), rule, why);
}

Eigen::Vector2d LeftmostEdge::principalHalfExtents(const ObjectView& view) {
  std::vector<Eigen::Vector2d> xy;
  for (const auto& p : view.points)
    if (p.z() >= 0.1 * view.top) xy.push_back(p.head<2>());
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  for (const auto& q : xy) mean += q / double(xy.size());
  Eigen::Matrix2d scatter = Eigen::Matrix2d::Zero();
  for (const auto& q : xy) scatter += (q - mean) * (q - mean).transpose();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> solver(scatter);
  Eigen::Vector2d half;
  for (int k = 0; k < 2; ++k) {
    std::vector<double> along;
    for (const auto& q : xy) along.push_back((q - mean).dot(solver.eigenvectors().col(k)));
    half[k] = 0.5 * (quantile(along, 0.99) - quantile(along, 0.01));
  }
  return half;
}

std::optional<RoundFootprint> LeftmostEdge::roundOf(const ObjectView& view) const {
  std::string why;
  std::optional<RoundFootprint> round = fitRound(view, why);
  if (!round) log().debug("the round footprint does not fit this view (" + why + "); pushing the left face");
  return round;
}

Footprint LeftmostEdge::circleFootprint(const RoundFootprint& round) {
  Footprint footprint;
  footprint.centre = round.centre;
  footprint.half[0] = footprint.half[1] = round.radius;
  return footprint;
}

PushAction LeftmostEdge::rimAction(const RimPush& push, double height) const {
  PushAction action;
  action.contact_W = {push.contact.x(), push.contact.y(), height};
  action.direction_W = {push.direction.x(), push.direction.y(), 0.0};
  action.distance = push_distance_;
  return action;
}

double LeftmostEdge::rimSense(const ObjectView& view, const RoundFootprint& round, double angle) const {
  const Eigen::Vector2d outward(std::cos(angle), std::sin(angle));
  const Eigen::Vector2d away = round.centre + round.radius * outward - view.camera_W.head<2>();
  return cross2(outward, away) >= 0.0 ? 1.0 : -1.0;
}

double LeftmostEdge::leftRimAngle(const RgbdFrame& frame, const RoundFootprint& round, double height) {
  double best = 0.0, best_column = std::numeric_limits<double>::infinity();
  for (int degree = 0; degree < 360; ++degree) {
    const double a = degree * kDeg;
    const Eigen::Vector2d xy = round.centre + round.radius * Eigen::Vector2d(std::cos(a), std::sin(a));
    if (const double c = column(frame, {xy.x(), xy.y(), height}); c < best_column) best_column = c, best = a;
  }
  return best;
}

PushPlan LeftmostEdge::rimPushPlan(const RgbdFrame& frame, const ObjectView& view, const RoundFootprint& round) const {
  const double height = pushHeight(view);
  const double angle = leftRimAngle(frame, round, height);
  const std::vector<RimPush> pushes = rimPushesAround(round, angle, rimSense(view, round, angle), edge_inset_);
  PushPlan plan;
  plan.rechosen = true;
  plan.action = rimAction(pushes.front(), height);
  plan.reason = "round footprint (" + round.describe() + "): along the tangent at its image-left rim, " +
                fixed(1000 * edge_inset_, 0) + " mm inside it, away from the camera, at " + fixed(1000 * height, 0) +
                " mm";
  if (const std::string reach = unreachable(plan.action); !reach.empty()) {
    std::vector<std::pair<std::string, PushAction>> others;
    for (std::size_t i = 1; i < pushes.size(); ++i)
      others.push_back({"the rim " + std::string(i <= 2 ? "20" : "40") + " deg round", rimAction(pushes[i], height)});
    replaceUnreachable(plan, reach, others);
  }
  return plan;
}

std::optional<PushPlan> LeftmostEdge::correctRound(const RoundFootprint& round, const PushPlan& method, double drift,
                                                   double predicted) {
  const double sense = cross2(method.action.contact_W.head<2>() - round.centre, method.action.direction_W.head<2>());
  PushPlan plan;
  plan.rechosen = true;
  plan.action = rimAction(rimPushAlong(round, *anchor_ - round.centre, sense, edge_inset_), method.action.contact_W.z());
  const Eigen::Vector2d after = round.centre + last_shift_ * plan.action.direction_W.head<2>();
  if (!((after - *anchor_).norm() < predicted) || !unreachable(plan.action).empty()) return std::nullopt;
  plan.reason = "chosen anew: drift correction: the round footprint's centre is " + fixed(1000 * drift, 0) +
                " mm from where the loop started and the rim push would leave it " + fixed(1000 * predicted, 0) +
                " mm away, beyond max_drift = " + fixed(1000 * max_drift_, 0) +
                " mm; along the tangent that points back towards the start";
  last_corrective_ = true;
  return plan;
}

PushPlan LeftmostEdge::methodPush(const RgbdFrame& frame, const ObjectView& view, const Segment& face, const Footprint& footprint,
                                  const PushHistory& history, const std::optional<PushAction>& previous,
                                  bool after_correction) const {
  if (!history.previous || !previous)
    return chooseAnew(view, face, footprint, "first push of the loop (no previous push in the history)");
  if (after_correction)
    return chooseAnew(view, face, footprint, "the last push corrected the drift; back to the left face");
  const PushAction carried = carry(*previous, history.last_motion_W);
  const std::string why = whyRechoose(frame, view, carried, history.last_motion_W, history.last_rotation_rad);
  if (!why.empty()) return chooseAnew(view, face, footprint, why);
  PushPlan plan;
  plan.action = carried;
  plan.reason = "carried by the last motion: " + describe(frame, view, carried, history.last_rotation_rad);
  return plan;
}

}  // namespace aom::push_planners
