// The task scorers. Both share the hard rules: a candidate whose grasp,
// stance, push or path is infeasible, that shows no new surface, or whose
// views would overlap the model too little to register them, scores 0.
#include <algorithm>
#include <string>

#include <aom/task_scorer.hpp>

namespace aom::task_scorers {
namespace {

/// Share of the voxels the simulated views would see that the model already
/// holds: what the next loop can be registered on.
double overlapFraction(const TaskFactors& f) {
  const double seen = double(f.overlap_voxels + f.new_surface_voxels);
  return seen > 0 ? double(f.overlap_voxels) / seen : 0.0;
}

bool allFeasible(const TaskFactors& f) {
  return f.grasp.feasible && f.stability.feasible && f.pushability.feasible && f.motion.reachable;
}

double feasibilityProduct(const TaskFactors& f) { return f.grasp.score * f.stability.score * f.pushability.score; }

void declareMinOverlap(ParamSchema& s, double value) {
  s.real("min_overlap", value, "",
         "least share of the seen voxels that must already be in the model (overlap / (overlap + new surface)); "
         "below it Θ = 0 because the next loop could not be registered")
      .range(0.0, 1.0);
}

/// Θ = f(overlap) · f(new surface) · quality · grasp · stability · pushability · utility.
class ProductScorer final : public TaskScorer {
 public:
  static constexpr const char* kSummary =
      "the method's Θ: overlap gate x share of unseen surface revealed x quality x grasp x stability x "
      "pushability x path utility";
  static ParamSchema parameters() {
    ParamSchema s;
    declareMinOverlap(s, 0.3);
    s.real("cost_weight", 0.1, "1/cost", "c in the manipulation utility 1 / (1 + c * path cost)").atLeast(0.0);
    return s;
  }

 protected:
  void onConfigure(const Params& params, Context&) override {
    min_overlap_ = params.real("min_overlap");
    cost_weight_ = params.real("cost_weight");
  }
  double doScore(const TaskFactors& f) override {
    if (!allFeasible(f) || f.new_surface_voxels == 0 || overlapFraction(f) < min_overlap_) return 0.0;
    // f(new surface): the share of the model's unseen surface the loop would show.
    const double revealed = f.ocplane_voxels_total > 0
                                ? std::min(1.0, double(f.new_surface_voxels) / double(f.ocplane_voxels_total))
                                : 0.0;
    const double utility = 1.0 / (1.0 + cost_weight_ * f.motion.path_cost);
    return revealed * f.quality * feasibilityProduct(f) * utility;
  }

 private:
  double min_overlap_ = 0.3;
  double cost_weight_ = 0.1;
};

/// Θ = unknown voxels the change is expected to reveal × its chance of success.
class InformationGainScorer final : public TaskScorer {
 public:
  static constexpr const char* kSummary =
      "expected reduction of unknown voxels: new-surface voxels seen x grasp x stability x pushability "
      "(path cost only as reachable or not)";
  static ParamSchema parameters() {
    ParamSchema s;
    declareMinOverlap(s, 0.3);
    return s;
  }

 protected:
  void onConfigure(const Params& params, Context&) override { min_overlap_ = params.real("min_overlap"); }
  double doScore(const TaskFactors& f) override {
    if (!allFeasible(f) || f.new_surface_voxels == 0 || overlapFraction(f) < min_overlap_) return 0.0;
    return double(f.new_surface_voxels) * f.quality * feasibilityProduct(f);
  }

 private:
  double min_overlap_ = 0.3;
};

}  // namespace

AOM_PLUGIN(task_scorer, ProductScorer, "product")
AOM_PLUGIN(task_scorer, InformationGainScorer, "information_gain")

}  // namespace aom::task_scorers
