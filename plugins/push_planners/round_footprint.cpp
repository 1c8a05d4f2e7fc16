#include "round_footprint.hpp"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <sstream>

#include <Eigen/Dense>

#include <aom/text.hpp>

namespace aom::push_planners {
namespace {

constexpr double kDeg = M_PI / 180.0;

/// Kasa's algebraic circle fit (least squares on x^2 + y^2 + D x + E y + F = 0),
/// about the points' mean for conditioning. False when the points are collinear.
bool algebraicCircle(const std::vector<Eigen::Vector2d>& xy, const std::vector<std::size_t>& use,
                     Eigen::Vector2d& centre, double& radius) {
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  for (const std::size_t i : use) mean += xy[i] / double(use.size());
  Eigen::Matrix3d A = Eigen::Matrix3d::Zero();
  Eigen::Vector3d b = Eigen::Vector3d::Zero();
  for (const std::size_t i : use) {
    const Eigen::Vector2d p = xy[i] - mean;
    const Eigen::Vector3d row(p.x(), p.y(), 1.0);
    A += row * row.transpose();
    b -= row * p.squaredNorm();
  }
  const Eigen::Vector3d def = A.ldlt().solve(b);
  const Eigen::Vector2d c(-0.5 * def.x(), -0.5 * def.y());
  const double squared = c.squaredNorm() - def.z();
  if (!def.allFinite() || !(squared > 0.0)) return false;
  centre = mean + c;
  radius = std::sqrt(squared);
  return true;
}

double rmsResidual(const std::vector<Eigen::Vector2d>& xy, const std::vector<std::size_t>& use,
                   const Eigen::Vector2d& centre, double radius) {
  double sum = 0.0;
  for (const std::size_t i : use) sum += std::pow((xy[i] - centre).norm() - radius, 2);
  return std::sqrt(sum / double(use.size()));
}

/// Degrees of the circle the points cover: 360 less the widest empty gap.
double coveredArc(const std::vector<Eigen::Vector2d>& xy, const std::vector<std::size_t>& use,
                  const Eigen::Vector2d& centre) {
  std::vector<double> angles;
  for (const std::size_t i : use) angles.push_back(std::atan2(xy[i].y() - centre.y(), xy[i].x() - centre.x()));
  std::sort(angles.begin(), angles.end());
  double gap = 2 * M_PI - (angles.back() - angles.front());
  for (std::size_t k = 1; k < angles.size(); ++k) gap = std::max(gap, angles[k] - angles[k - 1]);
  return (2 * M_PI - gap) / kDeg;
}

double medianNormalAngle(const std::vector<Eigen::Vector2d>& xy, const std::vector<Eigen::Vector2d>& normals,
                         const std::vector<std::size_t>& use, const Eigen::Vector2d& centre) {
  std::vector<double> angles;
  for (const std::size_t i : use) {
    const Eigen::Vector2d radial = xy[i] - centre;
    if (normals[i].norm() < 1e-6 || radial.norm() < 1e-9) continue;
    // Unsigned: normals estimated from one view may point either way.
    angles.push_back(std::acos(std::min(1.0, std::abs(normals[i].normalized().dot(radial.normalized())))) / kDeg);
  }
  if (angles.empty()) return 90.0;
  std::nth_element(angles.begin(), angles.begin() + std::ptrdiff_t(angles.size() / 2), angles.end());
  return angles[angles.size() / 2];
}

}  // namespace

std::string RoundFootprint::describe() const {
  return "a circle of radius " + fixed(1000 * radius, 0) + " mm fits " + std::to_string(points) +
         " side points within " + fixed(1000 * rms, 1) + " mm RMS over " + fixed(arc_deg, 0) + " deg of its rim" +
         (normal_deg > 0.0 ? ", their normals " + fixed(normal_deg, 0) + " deg from the radius (median)" : "");
}

std::optional<RoundFootprint> fitRoundFootprint(const std::vector<Eigen::Vector2d>& side_xy,
                                                const std::vector<Eigen::Vector2d>& side_normals,
                                                const Eigen::Vector2d& footprint_half, const RoundnessRule& rule,
                                                std::string& why) {
  std::vector<std::size_t> use(side_xy.size());
  for (std::size_t i = 0; i < use.size(); ++i) use[i] = i;
  RoundFootprint round;
  for (int pass = 0; pass < 2; ++pass) {  // fit, then refit without the points beyond 3 RMS
    if (use.size() < rule.min_points) {
      why = std::to_string(use.size()) + " side points, fewer than " + std::to_string(rule.min_points);
      return std::nullopt;
    }
    if (!algebraicCircle(side_xy, use, round.centre, round.radius)) {
      why = "the side points lie on a line";
      return std::nullopt;
    }
    round.rms = rmsResidual(side_xy, use, round.centre, round.radius);
    if (pass == 1) break;
    std::vector<std::size_t> kept;
    for (const std::size_t i : use)
      if (std::abs((side_xy[i] - round.centre).norm() - round.radius) <= 3.0 * round.rms) kept.push_back(i);
    use.swap(kept);
  }
  round.points = use.size();
  round.arc_deg = coveredArc(side_xy, use, round.centre);
  if (!side_normals.empty()) round.normal_deg = medianNormalAngle(side_xy, side_normals, use, round.centre);
  if (round.rms > rule.max_rms)
    why = "the best circle misses the side points by " + fixed(1000 * round.rms, 1) + " mm RMS, above " +
          fixed(1000 * rule.max_rms, 1) + " mm";
  else if (round.arc_deg < rule.min_arc_deg)
    why = "the side points cover " + fixed(round.arc_deg, 0) + " deg of the best circle (radius " +
          fixed(1000 * round.radius, 0) + " mm), below " + fixed(rule.min_arc_deg, 0) + " deg: a flat face";
  else if (!side_normals.empty() && round.normal_deg > rule.max_normal_deg)
    why = "the side points' normals lie " + fixed(round.normal_deg, 0) + " deg from the circle's radius (median), above " +
          fixed(rule.max_normal_deg, 0) + " deg: faces, not a round side";
  else if (const double misfit = std::max(std::abs(footprint_half.x() / round.radius - 1.0),
                                          std::abs(footprint_half.y() / round.radius - 1.0));
           misfit > rule.max_extent_misfit)
    why = "the footprint's half extents " + fixed(1000 * footprint_half.x(), 0) + " mm x " +
          fixed(1000 * footprint_half.y(), 0) + " mm stray " + fixed(100 * misfit, 0) + " % from the circle's radius " +
          fixed(1000 * round.radius, 0) + " mm, beyond " + fixed(100 * rule.max_extent_misfit, 0) + " %";
  else
    return round;
  return std::nullopt;
}

RimPush rimPush(const RoundFootprint& round, const Eigen::Vector2d& outward, const Eigen::Vector2d& tangent,
                double depth) {
  const double inside = std::clamp(round.radius - depth, 0.0, round.radius);
  const double half_chord = std::sqrt(std::max(0.0, round.radius * round.radius - inside * inside));
  RimPush push;
  push.direction = tangent.normalized();
  push.contact = round.centre + inside * outward.normalized() - half_chord * push.direction;
  return push;
}

std::vector<RimPush> rimPushesAround(const RoundFootprint& round, double angle, double sense, double depth) {
  std::vector<RimPush> pushes;
  for (const double offset : {0.0, 20.0, -20.0, 40.0, -40.0}) {
    const double a = angle + offset * kDeg;
    const Eigen::Vector2d outward(std::cos(a), std::sin(a));
    const Eigen::Vector2d turning(-outward.y(), outward.x());  // cross2(outward, turning) = +1
    pushes.push_back(rimPush(round, outward, (sense >= 0.0 ? 1.0 : -1.0) * turning, depth));
  }
  return pushes;
}

RimPush rimPushAlong(const RoundFootprint& round, const Eigen::Vector2d& direction, double sense, double depth) {
  const Eigen::Vector2d t = direction.normalized();
  const Eigen::Vector2d outward = (sense >= 0.0 ? -1.0 : 1.0) * Eigen::Vector2d(-t.y(), t.x());
  return rimPush(round, outward, t, depth);
}

}  // namespace aom::push_planners
