#pragma once
// The host's only door to a world's ground truth, for evaluation and for the
// world's own tests. Pipeline code must never include this header.
#include <aom/world.hpp>

namespace aom {

class GroundTruthAccess {
 public:
  /// nullptr when the world has no ground truth.
  static const GroundTruth* of(const World& world) { return world.doGroundTruth(); }
};

}  // namespace aom
