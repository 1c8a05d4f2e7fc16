#pragma once
// Kind "grasp_evaluator": can the gripper hold the object when it approaches
// through one side of the OBB?
#include "kind_checks.hpp"
#include "plugin.hpp"
#include "types.hpp"

namespace aom {

class GraspEvaluator : public Plugin {
 public:
  static constexpr const char* kKind = "grasp_evaluator";
  const char* kind() const final { return kKind; }

  /// `model_W` is the model so far in the table frame; `obb` its box.
  Feasibility evaluate(const PointCloud& model_W, const Obb& obb, ObbSide approach) {
    detail::checkCloud(model_W, context(), "model_W");
    Feasibility result = timed("evaluate", [&] { return doEvaluate(model_W, obb, approach); });
    detail::checkFeasibility(result, context());
    return result;
  }

 protected:
  virtual Feasibility doEvaluate(const PointCloud& model_W, const Obb& obb, ObbSide approach) = 0;
};

namespace kinds { using grasp_evaluator = GraspEvaluator; }

}  // namespace aom
