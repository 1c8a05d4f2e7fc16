// obb_center (the method's stability test): the object can stand on S2 when a
// nearly flat patch of the model lies on S2's plane (points within
// `flat_tolerance` of it) with at least `min_area` of convex hull, and the
// OBB centre, projected along S2's normal, falls inside that hull.
// The centre-of-mass argument is not used: the method judges by the box.
#include <aom/stability_checker.hpp>

#include <aom/text.hpp>

#include "stance_rules.hpp"

namespace aom::stability_checkers {
namespace {

using namespace box_frame;

class ObbCenter final : public StabilityChecker {
 public:
  static constexpr const char* kSummary = "stands on S2 when the OBB centre projects into a flat patch on S2";

  static ParamSchema parameters() {
    ParamSchema s;
    s.real("flat_tolerance", 0.005, "m", "model points this close to S2's plane form its flat patch")
        .range(0.0005, 0.05);
    s.real("min_area", 0.001, "m^2", "smallest convex-hull area of the flat patch").range(0.0, 1.0);
    s.integer("min_patch_points", 10, "", "fewest model points on the flat patch").range(3, 1000000);
    HiddenSupportRule::declare(s);
    RoundSideRule::declare(s);
    return s;
  }

 protected:
  void onConfigure(const Params& params, Context&) override {
    rule_.band = params.real("flat_tolerance");
    rule_.band_key = "flat_tolerance";
    rule_.min_area = params.real("min_area");
    rule_.min_points = std::size_t(params.integer("min_patch_points"));
    rule_.points_key = "min_patch_points";
    rule_.min_margin = 0.0;  // inside is enough, as in the method
    rule_.point_name = "the OBB centre";
    hidden_ = HiddenSupportRule::read(params);
    round_ = RoundSideRule::read(params);
    if (hidden_.use_footprint && hidden_.table_tolerance < rule_.band)
      throw ConfigError("table_tolerance", fixed(hidden_.table_tolerance, 3) + " m is below flat_tolerance " +
                                               fixed(rule_.band, 3) +
                                               " m: a side whose patch lies on the table would not count as "
                                               "standing on it; raise table_tolerance to at least flat_tolerance");
  }

  Feasibility doEvaluate(const PointCloud& model_W, const Obb& obb, ObbSide support, const Eigen::Vector3d&) override {
    if (auto why = unusableInput(model_W, obb)) return {false, 0.0, "cannot judge the stance: " + *why};
    return judgeStance(toBoxFrame(model_W, obb), obb, support, Eigen::Vector3d::Zero(), rule_, hidden_, round_);
  }

 private:
  StanceRule rule_;
  HiddenSupportRule hidden_;
  RoundSideRule round_;
};

}  // namespace

AOM_PLUGIN(stability_checker, ObbCenter, "obb_center")

}  // namespace aom::stability_checkers
