#pragma once
// Kind "stability_checker": can the object stand on one side of its OBB?
#include "kind_checks.hpp"
#include "plugin.hpp"
#include "types.hpp"

namespace aom {

class StabilityChecker : public Plugin {
 public:
  static constexpr const char* kKind = "stability_checker";
  const char* kind() const final { return kKind; }

  Feasibility evaluate(const PointCloud& model_W, const Obb& obb, ObbSide support) {
    detail::checkCloud(model_W, context(), "model_W");
    Feasibility result = timed("evaluate", [&] { return doEvaluate(model_W, obb, support); });
    detail::checkFeasibility(result, context());
    return result;
  }

 protected:
  virtual Feasibility doEvaluate(const PointCloud& model_W, const Obb& obb, ObbSide support) = 0;
};

namespace kinds { using stability_checker = StabilityChecker; }

}  // namespace aom
