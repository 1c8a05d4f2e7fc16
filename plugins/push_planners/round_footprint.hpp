#pragma once
// A round footprint (a can, a bottle, a bowl) and how to turn it by pushing.
// Library-internal.
//
// A push into a round side meets it along the normal, which runs through the
// axis: it shoves the body and hardly turns it (the tuna can in a loop of face
// pushes, acceptance sweep). What turns it is the finger's friction, so the
// finger runs along a tangent, `depth` inside the rim: it enters the rim
// obliquely and drags the side round with it while the motion stays inside
// the friction cone of rubber on the body.
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace aom::push_planners {

/// A circle on the table fitted to the points on the object's sides.
struct RoundFootprint {
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();
  double radius = 0.0;
  double rms = 0.0;        ///< m, RMS radial residual of the side points
  double arc_deg = 0.0;    ///< share of the circle the side points cover
  double normal_deg = 0.0; ///< median angle between a point's normal and the radius (0 without normals)
  std::size_t points = 0;
  std::string describe() const;
};

/// What a footprint must show to count as round.
struct RoundnessRule {
  double max_rms = 0.004;        ///< m: the planner's fit_tolerance
  double min_arc_deg = 60.0;     ///< a flat face fits a huge circle over a small arc
  double max_normal_deg = 12.0;  ///< a box's corner: its normals turn up to 45 deg from any radius
  double max_extent_misfit = 0.2;  ///< the footprint's half extents lie within this share of the radius
  std::size_t min_points = 30;
};

/// The circle through `side_xy` (algebraic fit, then one refit without points
/// beyond 3 RMS), if it meets `rule`; else nullopt and `why` says which test failed.
/// `side_normals` (horizontal parts) may be empty; `footprint_half` are the
/// half extents of the whole object's footprint along its principal axes
/// (the top's outline shows the sides the camera does not see).
std::optional<RoundFootprint> fitRoundFootprint(const std::vector<Eigen::Vector2d>& side_xy,
                                                const std::vector<Eigen::Vector2d>& side_normals,
                                                const Eigen::Vector2d& footprint_half, const RoundnessRule& rule,
                                                std::string& why);

/// A push along a tangent line `depth` inside the rim: where the line enters
/// the circle and its direction.
struct RimPush {
  Eigen::Vector2d contact = Eigen::Vector2d::Zero();
  Eigen::Vector2d direction = Eigen::Vector2d::UnitX();
};

/// The tangent push at the rim point of outward radial direction `outward`,
/// running along `+tangent` (unit, perpendicular to `outward`).
RimPush rimPush(const RoundFootprint& round, const Eigen::Vector2d& outward, const Eigen::Vector2d& tangent,
                double depth);

/// The rim pushes that turn the body with the sign of `sense` (torque about
/// the table normal), at the rim point at `angle` (rad, about the centre) and
/// then 20 and 40 deg either side of it: stand-ins when one is out of reach.
std::vector<RimPush> rimPushesAround(const RoundFootprint& round, double angle, double sense, double depth);

/// The rim push that runs along `direction` and turns the body with `sense`.
RimPush rimPushAlong(const RoundFootprint& round, const Eigen::Vector2d& direction, double sense, double depth);

}  // namespace aom::push_planners
