#pragma once
// What a robot's own sensors tell it, and the verdicts the simulated arms
// build from them alone. This folder is compiled on its own (aom_sim_outcome)
// with no path to the physics: the object's pose, speed and side down are not
// reachable from here, as on a real arm (test sim.ArmOutcomeUsesNoObjectState).
// Whether an action moved the object as intended is the camera's call
// (the pipeline checks every push and support change).
#include <string>

namespace aom::sim {

/// The hand's sensors at this moment: finger joint encoders and a tared
/// wrist force/torque sensor.
class ArmSensors {
 public:
  virtual ~ArmSensors() = default;
  virtual double fingerOpening() const = 0;  ///< metres between the pads
  virtual double heldLoad() const = 0;       ///< N, vertical load the hand carries besides its own weight
};

/// Contact force felt on the hand's bodies during one motion, and whether the
/// controller gave up (the simulation diverged).
struct FeltMotion {
  bool contact = false;
  bool unstable = false;
};

/// Below this opening after closing, the fingers met each other, not an object.
constexpr double kEmptyGraspOpening = 0.005;
/// A held object weighs at least ~50 g (0.49 N); below this load the hand carries nothing.
constexpr double kMinHeldLoad = 0.2;

/// "" or why the free-space move down to the push failed: something was hit on the way.
std::string descentProblem(const FeltMotion& descent, const std::string& waypoint, double height);
/// "" or "no contact": the push never felt the object.
std::string pushProblem(bool felt_contact_during_push, const std::string& mover);
/// "" or why the closed fingers hold nothing.
std::string closedGraspProblem(const ArmSensors& sensors);
/// "" or why the lifted hand holds nothing: the object slipped out and stayed behind.
std::string liftedGraspProblem(const ArmSensors& sensors);

}  // namespace aom::sim
