#pragma once
// Kind "world": a simulated environment (object, table, physics). It owns the
// ground truth, which only evaluation may read, never the pipeline.
#include <cmath>
#include <string>

#include "kind_checks.hpp"
#include "plugin.hpp"
#include "types.hpp"

namespace aom {

/// What a simulation knows exactly. For evaluation only.
class GroundTruth {
 public:
  virtual ~GroundTruth() = default;
  virtual Pose3 objectPose() const = 0;          ///< T_W_O now
  virtual TriangleMesh objectMesh() const = 0;   ///< in the object frame O
  virtual std::string objectName() const = 0;
};

class World : public Plugin {
 public:
  static constexpr const char* kKind = "world";
  const char* kind() const final { return kKind; }

  /// Runs the simulation forward by `seconds` (>= 0).
  void advance(double seconds) {
    detail::requireInput(std::isfinite(seconds) && seconds >= 0.0, context(),
                         "advance(seconds) needs a finite value >= 0; got " + std::to_string(seconds));
    timed("advance", [&] { doAdvance(seconds); });
  }
  /// Simulated time in seconds since the world was configured.
  double time() const { return doTime(); }
  /// Exact state for evaluation; nullptr when the world has none.
  const GroundTruth* groundTruth() const { return doGroundTruth(); }

 protected:
  virtual void doAdvance(double seconds) = 0;
  virtual double doTime() const = 0;
  virtual const GroundTruth* doGroundTruth() const { return nullptr; }
};

namespace kinds { using world = World; }

}  // namespace aom
