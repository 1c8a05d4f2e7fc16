#pragma once
// What a simulation knows exactly. For evaluation only: no pipeline plugin
// (segmenter, features, registration, loop optimiser, planners, scorers,
// mesher) can reach it. World::doGroundTruth() is protected; only the host's
// evaluation code reads it (through aom::GroundTruthAccess, which the SDK
// declares but does not define), and the host refuses to hand a world to
// plugins other than worlds, cameras and arms (the simulated devices).
#include <string>

#include "types.hpp"

namespace aom {

class GroundTruth {
 public:
  virtual ~GroundTruth() = default;
  virtual Pose3 objectPose() const = 0;         ///< T_W_O now
  virtual TriangleMesh objectMesh() const = 0;  ///< in the object frame O
  virtual std::string objectName() const = 0;
};

class GroundTruthAccess;  // defined by the host only

}  // namespace aom
