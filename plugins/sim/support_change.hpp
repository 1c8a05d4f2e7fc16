#pragma once
// A support change carried out step by step, for both arms of this library:
// what differs between them is how the hand gets through one step (sim_arm
// moves the floating gripper, mjcf_arm the robot's joints by IK).
#include <functional>
#include <string>
#include <vector>

#include <aom/arm.hpp>

#include "manipulation_plans.hpp"
#include "sim_world.hpp"

namespace aom::sim {

/// Carries out `steps` (planned and checked for reach by the caller) one
/// after the other: `execute_step` moves the hand through one and returns ""
/// or the named failure, which ends the change with `fail(problem)`. On
/// success the intended motion is the steps' settled motions composed; which
/// side ended down is the camera's call.
ActionResult carryOutSupportChange(const SupportChangeAction& action, const std::vector<GraspPlan>& steps,
                                   SimWorld& world, const std::function<std::string(const GraspPlan&)>& execute_step,
                                   const std::function<ActionResult(const std::string&)>& fail);

}  // namespace aom::sim
