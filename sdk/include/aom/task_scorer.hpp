#pragma once
// Kind "task_scorer": Θ for one candidate support change from its factors.
// Θ = 0 marks a candidate as invalid; the pipeline stops when all are 0.
#include <cmath>
#include <cstdint>

#include "kind_checks.hpp"
#include "plugin.hpp"
#include "types.hpp"

namespace aom {

struct TaskFactors {
  SupportTask task;
  std::int64_t overlap_voxels = 0;        ///< distinct occupied voxels the simulated views see
  std::int64_t new_surface_voxels = 0;    ///< distinct ocplane voxels the simulated views see
  std::int64_t occupied_voxels_total = 0; ///< occupied voxels in the map
  std::int64_t ocplane_voxels_total = 0;  ///< ocplane voxels in the map
  double quality = 1.0;                   ///< registration quality of the model so far, in [0, 1]
  Feasibility grasp;                      ///< through the approach side
  Feasibility stability;                  ///< on the new support side
  Feasibility pushability;                ///< can the object be turned on the new support
  MotionEstimate motion;                  ///< reachability and path cost of the change
};

class TaskScorer : public Plugin {
 public:
  static constexpr const char* kKind = "task_scorer";
  const char* kind() const final { return kKind; }

  double score(const TaskFactors& factors) {
    detail::requireInput(factors.overlap_voxels >= 0 && factors.new_surface_voxels >= 0, context(),
                         "voxel counts must be >= 0");
    const double theta = timed("score", [&] { return doScore(factors); });
    detail::requireResult(std::isfinite(theta) && theta >= 0.0, context(),
                          "Θ must be finite and >= 0; got " + std::to_string(theta));
    return theta;
  }

 protected:
  virtual double doScore(const TaskFactors& factors) = 0;
};

namespace kinds { using task_scorer = TaskScorer; }

}  // namespace aom
