#include "arm_sensors.hpp"

#include <sstream>

namespace aom::sim {

std::string descentProblem(const FeltMotion& descent, const std::string& waypoint, double height) {
  if (!descent.contact) return "";
  // A tall bottle was knocked over on this free-space move (tilted 56 deg before
  // the push began), which, unnoticed, looked like a push that tipped it.
  std::ostringstream why;
  why << "the gripper hit the object on its way down to '" << waypoint << "' at " << height
      << " m above the table (the larger of safe_height and the object's top as the camera saw it plus "
         "clearance): set the arm's safe_height above the object's top";
  return why.str();
}

std::string pushProblem(bool felt_contact_during_push, const std::string& mover) {
  return felt_contact_during_push ? "" : "no contact: " + mover + " felt no contact during the push";
}

std::string closedGraspProblem(const ArmSensors& sensors) {
  if (sensors.fingerOpening() >= kEmptyGraspOpening) return "";
  return "grasp slipped: nothing between the fingers after closing (opening " +
         std::to_string(sensors.fingerOpening() * 1e3) + " mm)";
}

std::string liftedGraspProblem(const ArmSensors& sensors) {
  if (sensors.fingerOpening() < kEmptyGraspOpening)
    return "grasp slipped: the fingers closed on nothing when lifted (the object stayed behind)";
  if (sensors.heldLoad() < kMinHeldLoad)
    return "grasp slipped: the hand carries " + std::to_string(sensors.heldLoad()) +
           " N after lifting (the object stayed behind)";
  return "";
}

}  // namespace aom::sim
