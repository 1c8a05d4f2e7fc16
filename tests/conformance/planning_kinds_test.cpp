// Contracts of the arm, push_planner, grasp_evaluator, stability_checker and
// task_scorer kinds.
#include <gtest/gtest.h>

#include "conformance_support.hpp"

namespace aom::conformance {
namespace {

class ArmConformance : public PluginSuite {};

TEST_P(ArmConformance, RefusesAPushWhoseDirectionIsNotAUnitVector) {
  Host host(GetParam());
  PushAction push;
  push.direction_W = Eigen::Vector3d(2, 0, 0);
  EXPECT_THROW(host.get<Arm>().push(push), InvalidInputError);
  push.direction_W = Eigen::Vector3d::UnitX();
  push.distance = 0.0;
  EXPECT_THROW(host.get<Arm>().push(push), InvalidInputError);
}

TEST_P(ArmConformance, APushNearTheTableCentreEitherSucceedsOrSaysWhy) {
  Host host(GetParam());
  PushAction push;
  push.contact_W = Eigen::Vector3d(-0.064, 0.0, 0.06);
  const ActionResult result = host.get<Arm>().push(push);
  EXPECT_TRUE(result.success || !result.message.empty());
  EXPECT_TRUE(isRigid(result.intended_motion_W));
  if (const MotionCostModel* cost = host.get<Arm>().motionCost()) {
    const MotionEstimate estimate = cost->estimatePush(push);
    EXPECT_TRUE(estimate.reachable || !estimate.reason.empty());
    EXPECT_GE(estimate.path_cost, 0.0);
  }
}

INSTANTIATE_TEST_SUITE_P(Found, ArmConformance, ::testing::ValuesIn(pluginsOfKind("arm")), nameOf);

class PushPlannerConformance : public PluginSuite {};

TEST_P(PushPlannerConformance, PushesAPointOnTheObjectAlongTheTable) {
  Host host(GetParam());
  const ReferenceScene& scene = referenceScene();
  const PushPlan plan = host.get<PushPlanner>().plan(scene.frame, scene.object_W, PushHistory{});
  EXPECT_NEAR(plan.action.direction_W.norm(), 1.0, 1e-9);
  EXPECT_NEAR(plan.action.direction_W.z(), 0.0, 0.1) << "pushes run along the table";
  EXPECT_LE(std::abs(plan.action.contact_W.x()), 0.064 + 0.01);
  EXPECT_LE(std::abs(plan.action.contact_W.y()), 0.1285 + 0.01);
}

INSTANTIATE_TEST_SUITE_P(Found, PushPlannerConformance, ::testing::ValuesIn(pluginsOfKind("push_planner")), nameOf);

// Grasp evaluators take (model, obb, side); stability checkers also the centre of mass.
Feasibility evaluateSide(GraspEvaluator& grasp, const ReferenceScene& scene, ObbSide side) {
  return grasp.evaluate(scene.object_W, scene.obb, side);
}
Feasibility evaluateSide(StabilityChecker& stability, const ReferenceScene& scene, ObbSide side) {
  return stability.evaluate(scene.object_W, scene.obb, side, scene.obb.T_W_B.translation());
}

template <class Kind>
void checkAllSidesScoredDeterministically(Kind& kind) {
  const ReferenceScene& scene = referenceScene();
  for (int i = 0; i < 6; ++i) {
    const auto side = static_cast<ObbSide>(i);
    const Feasibility first = evaluateSide(kind, scene, side);
    const Feasibility second = evaluateSide(kind, scene, side);
    EXPECT_EQ(first.feasible, second.feasible) << toString(side);
    EXPECT_EQ(first.score, second.score) << toString(side);
    EXPECT_TRUE(first.feasible || !first.reason.empty()) << toString(side) << ": say why not";
  }
}

class GraspEvaluatorConformance : public PluginSuite {};

TEST_P(GraspEvaluatorConformance, ScoresEverySideDeterministicallyAndExplainsRefusals) {
  Host host(GetParam());
  checkAllSidesScoredDeterministically(host.get<GraspEvaluator>());
}

INSTANTIATE_TEST_SUITE_P(Found, GraspEvaluatorConformance, ::testing::ValuesIn(pluginsOfKind("grasp_evaluator")), nameOf);

class StabilityCheckerConformance : public PluginSuite {};

TEST_P(StabilityCheckerConformance, ScoresEverySideDeterministicallyAndExplainsRefusals) {
  Host host(GetParam());
  checkAllSidesScoredDeterministically(host.get<StabilityChecker>());
}

TEST_P(StabilityCheckerConformance, ABoxStandsOnItsLargestFace) {
  Host host(GetParam());
  const ReferenceScene& scene = referenceScene();
  EXPECT_TRUE(evaluateSide(host.get<StabilityChecker>(), scene, ObbSide::NegZ).feasible);
}

INSTANTIATE_TEST_SUITE_P(Found, StabilityCheckerConformance, ::testing::ValuesIn(pluginsOfKind("stability_checker")),
                         nameOf);

class TaskScorerConformance : public PluginSuite {};

TaskFactors goodFactors() {
  TaskFactors f;
  f.task = {ObbSide::PosZ, ObbSide::PosZ};
  f.overlap_voxels = 2400;  // two thirds of what the views see is known: registrable
  f.new_surface_voxels = 1200;
  f.occupied_voxels_total = 5000;
  f.ocplane_voxels_total = 3000;
  f.grasp = {true, 0.8, ""};
  f.stability = {true, 0.9, ""};
  f.pushability = {true, 1.0, ""};
  f.motion = {true, 1.5, ""};
  return f;
}

TEST_P(TaskScorerConformance, AnInfeasibleFactorMakesThetaZero) {
  Host host(GetParam());
  TaskScorer& scorer = host.get<TaskScorer>();
  EXPECT_GT(scorer.score(goodFactors()), 0.0);
  TaskFactors no_grasp = goodFactors();
  no_grasp.grasp = {false, 0.0, "too wide"};
  EXPECT_EQ(scorer.score(no_grasp), 0.0);
  TaskFactors unstable = goodFactors();
  unstable.stability = {false, 0.0, "tips over"};
  EXPECT_EQ(scorer.score(unstable), 0.0);
  TaskFactors unreachable = goodFactors();
  unreachable.motion = {false, 0.0, "out of reach"};
  EXPECT_EQ(scorer.score(unreachable), 0.0);
}

TEST_P(TaskScorerConformance, NothingNewToSeeMakesThetaZero) {
  Host host(GetParam());
  TaskFactors nothing_new = goodFactors();
  nothing_new.new_surface_voxels = 0;
  EXPECT_EQ(host.get<TaskScorer>().score(nothing_new), 0.0);
}

INSTANTIATE_TEST_SUITE_P(Found, TaskScorerConformance, ::testing::ValuesIn(pluginsOfKind("task_scorer")), nameOf);

}  // namespace
}  // namespace aom::conformance
