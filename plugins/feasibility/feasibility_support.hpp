#pragma once
// Geometry shared by the feasibility plugins: the model in the box frame, the
// points near one side of the box, 2-D convex hulls and margins, and the rule
// for the side the object stands on now (hidden by the table). Library-
// internal; CGAL stays in feasibility_support.cpp.
#include <optional>
#include <string>
#include <vector>

#include <aom/params.hpp>
#include <aom/types.hpp>

namespace aom::feasibility {

/// The finite model points (and normals, when the cloud has them) in the box frame B.
struct BoxCloud {
  std::vector<Eigen::Vector3d> points;
  std::vector<Eigen::Vector3d> normals;  ///< empty, or one unit normal per point
  bool hasNormals() const { return !normals.empty(); }
};

/// Why the model and box cannot be judged at all (empty model, no finite
/// point, a box with a non-rigid pose or non-positive extents); nullopt when fine.
std::optional<std::string> unusableInput(const PointCloud& model_W, const Obb& obb);

BoxCloud toBoxFrame(const PointCloud& model_W, const Obb& obb);

/// The box axis of a side (0, 1, 2) and its sign (+1, -1).
int axisOf(ObbSide side);
double signOf(ObbSide side);
/// The two axes spanning a side's plane, in increasing order.
std::pair<int, int> planeAxes(int axis);

/// 2-D coordinates (on `planeAxes(axisOf(side))`) of the points whose distance
/// to the side's plane is at most `band` (inside or just outside the box).
/// `indices`, when given, receives the index of each selected point.
std::vector<Eigen::Vector2d> pointsNearSide(const BoxCloud& cloud, const Obb& obb, ObbSide side, double band,
                                            std::vector<std::size_t>* indices = nullptr);
/// Every point projected onto a side's plane: the model's footprint on it.
std::vector<Eigen::Vector2d> projectOntoSide(const BoxCloud& cloud, ObbSide side);

/// A convex polygon, counter-clockwise; fewer than 3 vertices when degenerate.
struct Hull {
  std::vector<Eigen::Vector2d> vertices;
  double area = 0.0;
  bool degenerate() const { return vertices.size() < 3 || area <= 0.0; }
};
Hull convexHull(const std::vector<Eigen::Vector2d>& points);

/// Distance from q to the hull's boundary: positive inside, negative outside.
double signedMargin(const Hull& hull, const Eigen::Vector2d& q);

/// Score of a margin relative to the hull's size: margin / (½ √area), clamped
/// to [0, 1] (1 = as deep inside as the centre of a square of that area).
double marginScore(const Hull& hull, double margin);

/// The side the object stands on now: its outward normal within 25° of −z of W
/// and its plane within `table_tolerance` of the table top (z = 0).
bool standsOnTableNow(const Obb& obb, ObbSide side, double table_tolerance);

/// True when at least a tenth of `near_side` lies in the side's interior (more
/// than a quarter of the face's shorter edge inside its outline). When the object
/// stands on a side, the camera sees only the walls' lower rows at its outline.
bool interiorObserved(const std::vector<Eigen::Vector2d>& near_side, const Obb& obb, ObbSide side);

/// Parameters and rule for the side the object stands on now, shared by the
/// stability checkers (declared in both schemas alike).
struct HiddenSupportRule {
  bool use_footprint = true;
  double table_tolerance = 0.015;
  static void declare(ParamSchema& s);
  static HiddenSupportRule read(const Params& params);
  /// True when the support polygon of `side` is to be the model's footprint.
  bool applies(const std::vector<Eigen::Vector2d>& near_side, const Obb& obb, ObbSide side) const;
};

/// Share of a side's seen extent that lies flat on its plane: per in-plane
/// axis, the extent of the points within 3 mm of the face over that of the
/// points within 12 mm, the smaller of the two axes (the face: the 98th
/// percentile of the points along the side's normal). A flat face keeps ~1 (its
/// extremes stay within 3 mm despite noise); a round side does not: a can of
/// radius r lying on it, sqrt(2 r 3 mm) / sqrt(2 r 12 mm) = 0.5 across its
/// axis (0.6-0.7 with the fused model's noise). 1 when the side has too few
/// points to tell.
double flatShare(const BoxCloud& cloud, const Obb& obb, ObbSide side);

/// The rule that a round side is no support: it rolls when pushed (a can laid
/// on its side rolled off the table at the first push). Shared by the
/// stability checkers (declared in both schemas alike).
struct RoundSideRule {
  double min_flat_share = 0.75;
  static void declare(ParamSchema& s);
  static RoundSideRule read(const Params& params);
};

/// What a stability checker asks of the support polygon on side S2.
struct StanceRule {
  double band = 0.005;          ///< points this close to S2's plane are on it
  const char* band_key = "";    ///< the parameter that sets `band`, for messages
  std::size_t min_points = 10;  ///< fewest points near S2
  const char* points_key = "";  ///< the parameter that sets `min_points`
  double min_area = 0.0;        ///< smallest hull area (m^2)
  double min_margin = 0.0;      ///< the point must lie this deep inside the hull (m)
  const char* point_name = "";  ///< "the OBB centre", "the centre of mass"
};

/// Whether `point_B` (box frame), projected along S2's normal, lies inside
/// the convex hull of the points near S2 (or of the footprint when `hidden`
/// applies) by `rule.min_margin`, and the side is flat (`round`; not checked
/// for the hidden side it stands on now); the score is marginScore().
Feasibility judgeStance(const BoxCloud& cloud, const Obb& obb, ObbSide side, const Eigen::Vector3d& point_B,
                        const StanceRule& rule, const HiddenSupportRule& hidden, const RoundSideRule& round);

/// Fixed-point text of a number ("0.182").
std::string fmt(double value, int precision = 3);

}  // namespace aom::feasibility
