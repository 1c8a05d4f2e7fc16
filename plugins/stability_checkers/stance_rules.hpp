#pragma once
// What the stability checkers share: the rule for the side the object stands
// on now (hidden by the table), the rule that a round side is no support, and
// the stance judged on the support polygon. Library-internal.
#include <string>
#include <vector>

#include <aom/box_frame/box_frame.hpp>
#include <aom/params.hpp>
#include <aom/types.hpp>

namespace aom::stability_checkers {

using box_frame::BoxCloud;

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

}  // namespace aom::stability_checkers
