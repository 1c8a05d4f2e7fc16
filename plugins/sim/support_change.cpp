#include "support_change.hpp"

namespace aom::sim {

ActionResult carryOutSupportChange(const SupportChangeAction& action, const std::vector<GraspPlan>& steps,
                                   SimWorld& world, const std::function<std::string(const GraspPlan&)>& execute_step,
                                   const std::function<ActionResult(const std::string&)>& fail) {
  Physics& physics = world.physics();
  Pose3 intended = Pose3::Identity();
  for (const GraspPlan& step : steps) {
    if (std::string problem = execute_step(step); !problem.empty()) return fail(problem);
    intended = settledMotion(step) * intended;
  }
  world.afterArmAction(true);
  // Which side ended down is the camera's call (the pipeline registers the next view to the model).
  return {true, "support changed: " + action.task.name() + (steps.size() > 1 ? " in two steps" : ""), physics.time(),
          intended};
}

}  // namespace aom::sim
