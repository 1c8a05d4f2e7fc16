#pragma once
// Kind "world": a simulated environment (object, table, physics). It owns the
// ground truth, which only evaluation may read, never the pipeline (see
// ground_truth.hpp for how that is enforced).
#include <cmath>
#include <string>

#include "ground_truth.hpp"
#include "kind_checks.hpp"
#include "plugin.hpp"
#include "types.hpp"

namespace aom {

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

 protected:
  virtual void doAdvance(double seconds) = 0;
  virtual double doTime() const = 0;
  /// Exact state for evaluation; nullptr when the world has none.
  virtual const GroundTruth* doGroundTruth() const { return nullptr; }

 private:
  friend class GroundTruthAccess;
};

namespace kinds { using world = World; }

}  // namespace aom
