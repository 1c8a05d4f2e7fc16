// support_polygon: the object can stand on S2 when its centre of mass (the
// pipeline's estimate: the centroid of the occupied and occluded voxels),
// projected along S2's normal, lies inside the convex hull of the model points
// within `contact_band` of S2's plane by at least `min_margin`. The score is
// the margin relative to the hull's size (½ √area, the inradius of a square).
#include <aom/stability_checker.hpp>

#include <aom/text.hpp>

#include "stance_rules.hpp"

namespace aom::stability_checkers {
namespace {

using namespace box_frame;

class SupportPolygon final : public StabilityChecker {
 public:
  static constexpr const char* kSummary =
      "stands on S2 when the centre of mass projects into the contact points' hull with a margin";

  static ParamSchema parameters() {
    ParamSchema s;
    s.real("contact_band", 0.005, "m", "model points this close to S2's plane touch the table (δ)")
        .range(0.0005, 0.05);
    s.real("min_margin", 0.005, "m", "the centre of mass must project this far inside the support polygon")
        .range(0.0, 0.5);
    s.integer("min_contact_points", 10, "", "fewest model points in the contact band").range(3, 1000000);
    HiddenSupportRule::declare(s);
    RoundSideRule::declare(s);
    return s;
  }

 protected:
  void onConfigure(const Params& params, Context&) override {
    rule_.band = params.real("contact_band");
    rule_.band_key = "contact_band";
    rule_.min_points = std::size_t(params.integer("min_contact_points"));
    rule_.points_key = "min_contact_points";
    rule_.min_area = 0.0;  // the margin decides; a sliver has none
    rule_.min_margin = params.real("min_margin");
    rule_.point_name = "the centre of mass";
    hidden_ = HiddenSupportRule::read(params);
    round_ = RoundSideRule::read(params);
    if (hidden_.use_footprint && hidden_.table_tolerance < rule_.band)
      throw ConfigError("table_tolerance", fixed(hidden_.table_tolerance, 3) + " m is below contact_band " +
                                               fixed(rule_.band, 3) +
                                               " m: a side whose contacts lie on the table would not count as "
                                               "standing on it; raise table_tolerance to at least contact_band");
  }

  Feasibility doEvaluate(const PointCloud& model_W, const Obb& obb, ObbSide support,
                         const Eigen::Vector3d& centre_of_mass_W) override {
    if (auto why = unusableInput(model_W, obb)) return {false, 0.0, "cannot judge the stance: " + *why};
    const Eigen::Vector3d com_B = obb.T_W_B.inverse() * centre_of_mass_W;
    return judgeStance(toBoxFrame(model_W, obb), obb, support, com_B, rule_, hidden_, round_);
  }

 private:
  StanceRule rule_;
  HiddenSupportRule hidden_;
  RoundSideRule round_;
};

}  // namespace

AOM_PLUGIN(stability_checker, SupportPolygon, "support_polygon")

}  // namespace aom::stability_checkers
