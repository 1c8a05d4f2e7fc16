#include "stance_rules.hpp"

#include <algorithm>
#include <cmath>

#include <aom/text.hpp>

namespace aom::stability_checkers {

using namespace box_frame;

bool standsOnTableNow(const Obb& obb, ObbSide side, double table_tolerance) {
  const Eigen::Vector3d normal_W = obb.T_W_B.linear() * sideNormal(side);
  const Eigen::Vector3d centre_W = obb.T_W_B * (sideNormal(side) * obb.extents[axisOf(side)] / 2);
  return normal_W.z() < -std::cos(25.0 * M_PI / 180.0) && std::abs(centre_W.z()) <= table_tolerance;
}

bool interiorObserved(const std::vector<Eigen::Vector2d>& near_side, const Obb& obb, ObbSide side) {
  const auto [u, v] = planeAxes(axisOf(side));
  const Eigen::Vector2d half(obb.extents[u] / 2, obb.extents[v] / 2);
  const double inset = 0.25 * std::min(obb.extents[u], obb.extents[v]);
  std::size_t inside = 0;
  for (const auto& p : near_side)
    if (half.x() - std::abs(p.x()) > inset && half.y() - std::abs(p.y()) > inset) ++inside;
  // A tenth, not one point: a few mixed pixels at depth edges land anywhere.
  return !near_side.empty() && inside >= 0.1 * double(near_side.size());
}

void HiddenSupportRule::declare(ParamSchema& s) {
  s.choice("hidden_support", "footprint", {"footprint", "refuse"},
           "the side the object stands on now is hidden by the table (only the walls' lower rows are seen): "
           "'footprint' takes the hull of the whole model projected onto it as its support polygon (the object "
           "stands there now), 'refuse' judges only the points seen near it");
  s.real("table_tolerance", 0.015, "m",
         "a side stands on the table now when its plane is this close to z = 0 of W (segmenters crop the lowest "
         "5-10 mm: Kinect noise lifts table points) and its normal points down within 25 deg")
      .range(0.0, 0.1);
}

HiddenSupportRule HiddenSupportRule::read(const Params& params) {
  return {params.text("hidden_support") == "footprint", params.real("table_tolerance")};
}

bool HiddenSupportRule::applies(const std::vector<Eigen::Vector2d>& near_side, const Obb& obb, ObbSide side) const {
  return use_footprint && standsOnTableNow(obb, side, table_tolerance) && !interiorObserved(near_side, obb, side);
}

double flatShare(const BoxCloud& cloud, const Obb&, ObbSide side) {
  // Bands wide against the fused model's noise shell (~2 mm), narrower than a can's radius.
  constexpr double kFlatBand = 0.003, kNearBand = 0.012;
  const int axis = axisOf(side);
  const double sign = signOf(side);
  const auto [u, v] = planeAxes(axis);
  // The face itself, not the box side: the box holds every point, the noisiest depth-edge ones a few mm out.
  std::vector<double> heights;
  heights.reserve(cloud.points.size());
  for (const auto& p : cloud.points) heights.push_back(sign * p[axis]);
  if (heights.size() < 50) return 1.0;
  const auto k = std::ptrdiff_t(0.98 * double(heights.size() - 1));
  std::nth_element(heights.begin(), heights.begin() + k, heights.end());
  const double plane = heights[std::size_t(k)];
  Eigen::Vector2d lo_flat = Eigen::Vector2d::Constant(1e9), hi_flat = -lo_flat, lo_near = lo_flat, hi_near = hi_flat;
  std::size_t flat = 0, near = 0;
  for (const auto& p : cloud.points) {
    const double gap = std::abs(sign * p[axis] - plane);
    const Eigen::Vector2d q(p[u], p[v]);
    if (gap <= kNearBand) lo_near = lo_near.cwiseMin(q), hi_near = hi_near.cwiseMax(q), ++near;
    if (gap <= kFlatBand) lo_flat = lo_flat.cwiseMin(q), hi_flat = hi_flat.cwiseMax(q), ++flat;
  }
  if (flat < 10 || near < 10) return 1.0;
  const Eigen::Vector2d span_flat = hi_flat - lo_flat, span_near = hi_near - lo_near;
  double share = 1.0;
  for (int i = 0; i < 2; ++i)
    if (span_near[i] > 1e-6) share = std::min(share, span_flat[i] / span_near[i]);
  return share;
}

void RoundSideRule::declare(ParamSchema& s) {
  s.real("min_flat_share", 0.75, "",
         "a side is no support when less of its seen extent than this lies flat (within 3 mm of its face, against "
         "within 12 mm): a round side rolls when pushed (a cylinder: 0.5 without noise; a flat face: ~1; 0: off)")
      .range(0.0, 1.0);
}

RoundSideRule RoundSideRule::read(const Params& params) { return {params.real("min_flat_share")}; }

Feasibility judgeStance(const BoxCloud& cloud, const Obb& obb, ObbSide side, const Eigen::Vector3d& point_B,
                        const StanceRule& rule, const HiddenSupportRule& hidden, const RoundSideRule& round) {
  const std::string S2 = toString(side);
  std::vector<Eigen::Vector2d> polygon = pointsNearSide(cloud, obb, side, rule.band);
  std::string source = std::to_string(polygon.size()) + " points within " + rule.band_key + " " + fixed(rule.band, 3) +
                       " m of " + S2;
  const bool stands_on_it = hidden.applies(polygon, obb, side);
  if (stands_on_it) {
    source = "the footprint of all " + std::to_string(cloud.points.size()) + " points (" + S2 +
             " stands on the table now and hides its inside; " + source + ")";
    polygon = projectOntoSide(cloud, side);
  }
  if (polygon.size() < rule.min_points)
    return {false, 0.0, source + "; a support polygon needs " + rule.points_key + " " +
                            std::to_string(rule.min_points) + " (the side is a point, edge or tip, or was not seen)"};
  const Hull hull = convexHull(polygon);
  if (hull.degenerate() || hull.area < rule.min_area) {
    const std::string needed = rule.min_area > 0 ? fixed(rule.min_area, 5) + " m^2 (min_area)" : "an area";
    return {false, 0.0, "the hull of " + source + " covers " + fixed(hull.area, 5) + " m^2; at least " + needed +
                            " is needed to stand on " + S2 + ": it is an edge, a tip or unseen"};
  }
  const auto [u, v] = planeAxes(axisOf(side));
  const double margin = signedMargin(hull, Eigen::Vector2d(point_B[u], point_B[v]));
  if (margin < rule.min_margin) {
    const std::string needed =
        rule.min_margin > 0 ? "at least " + fixed(rule.min_margin, 3) + " m inside (min_margin)" : "inside";
    return {false, 0.0, std::string(rule.point_name) + " projects " + fixed(std::abs(margin), 3) + " m " +
                            (margin < 0 ? "outside" : "inside") + " the hull of " + source + "; it must lie " +
                            needed + ", else the object tips over"};
  }
  if (!stands_on_it && round.min_flat_share > 0) {
    const double share = flatShare(cloud, obb, side);
    if (share < round.min_flat_share)
      return {false, 0.0, S2 + " is round: " + fixed(100 * share, 0) + " % of its seen extent lies within 3 mm of its "
                              "face (of what lies within 12 mm), below min_flat_share " +
                              fixed(100 * round.min_flat_share, 0) + " %; on it the object would roll"};
  }
  return {true, marginScore(hull, margin),
          std::string(rule.point_name) + " " + fixed(margin, 3) + " m inside the hull of " + source + " (" +
              fixed(hull.area, 5) + " m^2)"};
}

}  // namespace aom::stability_checkers
