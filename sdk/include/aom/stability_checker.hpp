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

  /// `model_W` is the model so far in the table frame, `obb` its box and
  /// `centre_of_mass_W` the best estimate of its centre of mass (the centroid
  /// of the occupied and occluded voxels when a voxel map exists, else the
  /// OBB centre).
  Feasibility evaluate(const PointCloud& model_W, const Obb& obb, ObbSide support,
                       const Eigen::Vector3d& centre_of_mass_W) {
    detail::checkCloud(model_W, context(), "model_W");
    detail::requireInput(centre_of_mass_W.allFinite(), context(), "the centre of mass must be finite");
    Feasibility result =
        timed("evaluate", [&] { return doEvaluate(model_W, obb, support, centre_of_mass_W); });
    detail::checkFeasibility(result, context());
    return result;
  }

 protected:
  virtual Feasibility doEvaluate(const PointCloud& model_W, const Obb& obb, ObbSide support,
                                 const Eigen::Vector3d& centre_of_mass_W) = 0;
};

namespace kinds { using stability_checker = StabilityChecker; }

}  // namespace aom
