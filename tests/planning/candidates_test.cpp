// Candidate support changes against analytic answers and the simulated milk
// box: the 17 tasks and 4 tips and their rotations, the two task scorers' formulas,
// where the unseen surface lies after one loop and which change shows it,
// a complete map (every Θ = 0) and bad inputs.
#include <cmath>
#include <iostream>
#include <set>

#include <gtest/gtest.h>

#include <aom/grasp_evaluator.hpp>
#include <aom/segmenter.hpp>
#include <aom/stability_checker.hpp>
#include <aom/task_scorer.hpp>

#include "aom/perception/model.hpp"
#include "aom/planning/candidates.hpp"
#include "aom/planning/obb.hpp"
#include "perception_support.hpp"
#include "sim_host.hpp"
#include "../support/plugin_host.hpp"

namespace aom::test {
namespace {

using planning::CandidateEvaluation;
using planning::VoxelMap;

constexpr double kDeg = M_PI / 180.0;
const Eigen::Vector3d kMilkBox(0.128, 0.257, 0.119);

// ---------------------------------------------------------------- tasks

TEST(CandidateTasks, AreTheMethodsSeventeenInItsOrderThenTheFourTips) {
  std::vector<std::string> names;
  for (const auto& task : planning::candidateTasks()) names.push_back(task.name());
  const std::vector<std::string> expected = {"+X-X", "+X+Z", "-X+X", "-X+Z", "+Y-Y", "+Y+Z", "-Y+Y", "-Y+Z",
                                             "+Z+X", "+Z-X", "+Z+Y", "+Z-Y", "+X+X", "-X-X", "+Y+Y", "-Y-Y",
                                             "+Z+Z", "tip+X-X", "tip-X+X", "tip+Y-Y", "tip-Y+Y"};
  EXPECT_EQ(names, expected);
}

/// The points of a box's four vertical faces (2 mm grid), standing on the table, centred at the origin.
PointCloud boxWalls(const Eigen::Vector3d& size) {
  PointCloud cloud;
  for (double z = 0.0; z <= size.z(); z += 0.002)
    for (double t = -0.5; t <= 0.5; t += 0.002 / std::max(size.x(), size.y())) {
      cloud.xyz.emplace_back(float(0.5 * size.x()), float(t * size.y()), float(z));
      cloud.xyz.emplace_back(float(-0.5 * size.x()), float(t * size.y()), float(z));
      cloud.xyz.emplace_back(float(t * size.x()), float(0.5 * size.y()), float(z));
      cloud.xyz.emplace_back(float(t * size.x()), float(-0.5 * size.y()), float(z));
    }
  return cloud;
}

/// A scene of the box standing at `y` on the table's y axis, seen by a camera 0.8 m from the table
/// origin at 35 deg elevation (the default job's); the model is the caller's.
planning::PlanningScene standingScene(const PointCloud& model, const Eigen::Vector3d& size, double y = 0.0) {
  planning::PlanningScene scene;
  scene.model_W = &model;
  scene.obb.T_W_B = Pose3::Identity();
  scene.obb.T_W_B.translation() = Eigen::Vector3d(0, y, 0.5 * size.z());
  scene.obb.extents = size;
  const Eigen::Vector3d eye(0.0, -0.8 * std::cos(35 * kDeg), 0.8 * std::sin(35 * kDeg));
  scene.T_W_camera = lookAt(eye, Eigen::Vector3d::Zero());
  return scene;
}

// Pushed at 0.85 of its height, a box tips over the far edge when the centre
// of mass lies within friction x push height of it (horizontally), else it
// slides: d / h = (x / 2) / (0.85 z).
TEST(TipFeasibility, ATallBoxTipsOverItsNarrowSideAndAFlatOneDoesNot) {
  const planning::CandidateSettings settings;  // tip_friction 0.3
  const Eigen::Vector3d tall(0.07, 0.2, 0.29), flat = kMilkBox;
  const SupportTask tip_x{ObbSide::PosX, ObbSide::NegX, true}, tip_y{ObbSide::PosY, ObbSide::NegY, true};
  const PointCloud tall_walls = boxWalls(tall), flat_walls = boxWalls(flat);
  const planning::PlanningScene tall_scene = standingScene(tall_walls, tall), flat_scene = standingScene(flat_walls, flat);
  const Feasibility narrow = planning::tipFeasibility(tall_scene, tip_x, Eigen::Vector3d(0, 0, 0.145), settings);
  EXPECT_TRUE(narrow.feasible) << narrow.reason;
  EXPECT_NEAR(narrow.score, 1.0 - (0.035 / (0.85 * 0.29)) / 0.3, 1e-6);
  const Feasibility wide = planning::tipFeasibility(tall_scene, tip_y, Eigen::Vector3d(0, 0, 0.145), settings);
  EXPECT_FALSE(wide.feasible) << "0.1 / 0.2465 = 0.41 needs more friction than 0.3";
  EXPECT_NE(wide.reason.find("slides"), std::string::npos) << wide.reason;
  const Feasibility milk = planning::tipFeasibility(flat_scene, tip_x, Eigen::Vector3d(0, 0, 0.0595), settings);
  EXPECT_FALSE(milk.feasible) << milk.reason;
  // A centre of mass nearer the edge it tips over makes a tip possible (the box
  // stands 0.1 m nearer the camera so that it lands in view).
  PointCloud near_walls = tall_walls;
  for (auto& p : near_walls.xyz) p.y() -= 0.1f;
  const Feasibility heavy_side = planning::tipFeasibility(standingScene(near_walls, tall, -0.1),
                                                          {ObbSide::NegY, ObbSide::PosY, true},
                                                          Eigen::Vector3d(0, -0.05, 0.145), settings);
  EXPECT_TRUE(heavy_side.feasible) << "0.05 / 0.2465 = 0.20: " << heavy_side.reason;
}

// The camera looks along +y from y = -0.66 m, 0.46 m up: the tall box at
// y = -0.12 m tipped towards it (onto -Y, its top falling 0.29 m towards the
// lens) ends 65 deg below the horizon, past the image's lower edge (59.6 deg;
// the middle of the image that a landing must keep to ends at 54.4 deg);
// tipped away (onto +Y) it stays in view. Its points are left where they
// stand: the check moves the box.
TEST(TipFeasibility, RefusesATipThatWouldLandTheObjectOutOfTheCamerasView) {
  const Eigen::Vector3d tall(0.2, 0.07, 0.29);
  PointCloud walls = boxWalls(tall);
  for (auto& p : walls.xyz) p.y() -= 0.12f;
  const planning::PlanningScene scene = standingScene(walls, tall, -0.12);
  const Eigen::Vector3d com(0, -0.12, 0.145);
  const Feasibility towards = planning::tipFeasibility(scene, {ObbSide::PosY, ObbSide::NegY, true}, com, {});
  EXPECT_FALSE(towards.feasible);
  EXPECT_NE(towards.reason.find("outside the middle of the camera's 640 x 480 image"), std::string::npos) << towards.reason;
  const Feasibility away = planning::tipFeasibility(scene, {ObbSide::NegY, ObbSide::PosY, true}, com, {});
  EXPECT_TRUE(away.feasible) << away.reason;
  // The motion puts the landing side down and keeps its bottom edge in place.
  const Pose3 motion = planning::tipMotion(scene.obb, {ObbSide::NegY, ObbSide::PosY, true});
  EXPECT_LT((motion.linear() * Eigen::Vector3d::UnitY() + Eigen::Vector3d::UnitZ()).norm(), 1e-12);
  EXPECT_LT((motion * Eigen::Vector3d(0.1, -0.085, 0.0) - Eigen::Vector3d(0.1, -0.085, 0.0)).norm(), 1e-12);
}

TEST(TipFeasibility, NeedsSurfaceOnThePushedSideAtThePushHeight) {
  const Eigen::Vector3d tall(0.07, 0.2, 0.29);
  PointCloud low;
  for (const auto& p : boxWalls(tall).xyz)
    if (p.z() < 0.15) low.xyz.push_back(p);
  const Feasibility f = planning::tipFeasibility(standingScene(low, tall), {ObbSide::PosX, ObbSide::NegX, true},
                                                 Eigen::Vector3d(0, 0, 0.145), planning::CandidateSettings{});
  EXPECT_FALSE(f.feasible);
  EXPECT_NE(f.reason.find("no surface seen on +X"), std::string::npos) << f.reason;
}

// Every change turns about a horizontal axis across the approach and puts S2 down.
TEST(CandidateTasks, EachRotationPutsTheSupportSideDownAboutTheClosingAxis) {
  for (const auto& task : planning::candidateTasks()) {
    const int closing = planning::closingAxis(task, kMilkBox);
    ASSERT_GE(closing, 0) << task.name();
    EXPECT_NE(closing, int(task.approach) / 2) << task.name();
    EXPECT_NE(closing, int(task.support) / 2) << task.name();
    const Eigen::Matrix3d R = planning::supportChangeRotation(task, kMilkBox);
    EXPECT_TRUE(isRigid(Pose3(R), 1e-9)) << task.name();
    EXPECT_LT((R * sideNormal(task.support) - Eigen::Vector3d(0, 0, -1)).norm(), 1e-12) << task.name();
    EXPECT_LT((R * Eigen::Vector3d::Unit(closing) - Eigen::Vector3d::Unit(closing)).norm(), 1e-12) << task.name();
  }
  // +Z+Z can close across x or y; the narrower side (x, 128 mm) is taken.
  EXPECT_EQ(planning::closingAxis({ObbSide::PosZ, ObbSide::PosZ}, kMilkBox), 0);
}

// ---------------------------------------------------------------- scorers

TaskFactors feasibleFactors() {
  TaskFactors f;
  f.task = {ObbSide::PosY, ObbSide::PosZ};
  f.overlap_voxels = 3000;
  f.new_surface_voxels = 1000;
  f.occupied_voxels_total = 6000;
  f.ocplane_voxels_total = 2000;
  f.quality = 0.9;
  f.grasp = {true, 0.8, ""};
  f.stability = {true, 0.5, ""};
  f.pushability = {true, 1.0, ""};
  f.motion = {true, 10.0, ""};
  return f;
}

TEST(ProductScorer, IsTheProductOfTheFactors) {
  PluginHost host("task_scorer: {plugin: product, cost_weight: 0.1}\n");
  TaskScorer& product = host.get<TaskScorer>();
  // revealed 1000/2000 x quality 0.9 x grasp 0.8 x stability 0.5 x push 1 x utility 1/(1 + 0.1 x 10)
  EXPECT_NEAR(product.score(feasibleFactors()), 0.5 * 0.9 * 0.8 * 0.5 * 1.0 * 0.5, 1e-12);
  TaskFactors cheaper = feasibleFactors();
  cheaper.motion.path_cost = 2.0;
  EXPECT_GT(product.score(cheaper), product.score(feasibleFactors())) << "utility falls with path cost";
}

TEST(ProductScorer, TooLittleOverlapToRegisterGivesZero) {
  PluginHost host("task_scorer: {plugin: product}\n");
  TaskFactors f = feasibleFactors();
  f.overlap_voxels = 428;  // 428 / 1428 < 0.3
  EXPECT_EQ(host.get<TaskScorer>().score(f), 0.0);
  f.overlap_voxels = 430;  // 430 / 1430 > 0.3
  EXPECT_GT(host.get<TaskScorer>().score(f), 0.0);
}

TEST(InformationGainScorer, CountsTheRevealedVoxelsWeightedByFeasibility) {
  PluginHost host("task_scorer: {plugin: information_gain}\n");
  EXPECT_NEAR(host.get<TaskScorer>().score(feasibleFactors()), 1000 * 0.9 * 0.8 * 0.5, 1e-9);
  TaskFactors unpushable = feasibleFactors();
  unpushable.pushability = {false, 0.0, "too narrow"};
  EXPECT_EQ(host.get<TaskScorer>().score(unpushable), 0.0);
}

// ---------------------------------------------------------------- one loop of the milk box

// A simulated loop: 24 views of the milk box, 15 deg apart, every cloud and
// camera centre expressed in the frame where the box stands at yaw 0 (the
// truth places them here: this test is about planning, not registration).
struct LoopObservation {
  std::vector<PointCloud> object;     ///< object points per view
  std::vector<PointCloud> table;      ///< table points near the object per view
  std::vector<Eigen::Vector3d> camera;
  Pose3 T_W_camera = Pose3::Identity();
  Intrinsics intrinsics;
};

// The object points come from the segmenter (table_cluster), as in a run.
const LoopObservation& milkBoxLoop() {
  static const LoopObservation loop = [] {
    LoopObservation o;
    PluginHost segmenting("segmenter: {plugin: table_cluster}\n");
    Segmenter& segmenter = segmenting.get<Segmenter>();
    Pose3 T_W_O0 = Pose3::Identity();
    for (int k = 0; k < 24; ++k) {
      const TruthFrame f = frameAtYaw(15.0 * k);
      if (k == 0) T_W_O0 = f.T_W_O, o.T_W_camera = f.frame.T_W_C, o.intrinsics = f.frame.intrinsics;
      const Segmentation segmentation = segmenter.segment(f.frame, {f.T_W_O.translation()});
      if (!segmentation.found) throw Error("frame " + std::to_string(k) + ": " + segmentation.reason);
      const Pose3 T_0_k = T_W_O0 * f.T_W_O.inverse();
      o.object.push_back(perception::transformed(segmentation.object_W, T_0_k));
      o.camera.push_back(T_0_k * f.frame.T_W_C.translation());
      PointCloud table;
      const Intrinsics& K = f.frame.intrinsics;
      for (int v = 0; v < K.height; v += 2)
        for (int u = 0; u < K.width; u += 2) {
          const float z = f.frame.depthAt(u, v);
          if (!std::isfinite(z)) continue;
          const Eigen::Vector3d p = f.frame.T_W_C * K.backProject(u, v, z);
          if (std::abs(p.z()) < 0.004 && (p - segmentation.centroid_W).head<2>().norm() < 0.3)
            table.xyz.push_back((T_0_k * p).cast<float>());
        }
      o.table.push_back(std::move(table));
    }
    return o;
  }();
  return loop;
}

struct ModelAndMap {
  PointCloud model;
  Obb obb;
  std::unique_ptr<VoxelMap> map;
};

ModelAndMap buildModelAndMap(const LoopObservation& loop) {
  ModelAndMap m;
  m.model = perception::removeStatisticalOutliers(perception::fuseVoxelGrid(loop.object, 0.002));
  m.obb = planning::computeObb(m.model);
  planning::VoxelMapSettings settings;
  settings.carve_margin = 0.003;  // about 2 sigma of the Kinect's depth noise at 0.8 m
  m.map = std::make_unique<VoxelMap>(m.obb, settings);
  m.map->markSupport(0.0);
  for (std::size_t k = 0; k < loop.object.size(); ++k) {
    m.map->integrateFreeSpace(loop.camera[k], loop.table[k].xyz);
    m.map->integrate(loop.camera[k], loop.object[k].xyz);
  }
  m.map->labelOcplane();
  return m;
}

std::string judgesYaml() {
  return "grasp_evaluator: {plugin: parallel_jaw}\nstability_checker: {plugin: obb_center}\n"
         "task_scorer: {plugin: product}\n";
}

class MilkBoxAfterOneLoop : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    for (const char* plugin : {"parallel_jaw", "obb_center", "product"})
      if (!PluginHost::available(plugin)) GTEST_SKIP() << plugin << " is not in this build";
    state_ = new ModelAndMap(buildModelAndMap(milkBoxLoop()));
  }
  static void TearDownTestSuite() { delete state_; }
  void SetUp() override {
    if (state_ == nullptr) GTEST_SKIP() << "planning plugins missing";
  }
  static planning::PlanningScene scene() {
    planning::PlanningScene s;
    s.model_W = &state_->model;
    s.obb = state_->obb;
    s.map = state_->map.get();
    s.T_W_camera = milkBoxLoop().T_W_camera;
    s.intrinsics = milkBoxLoop().intrinsics;
    return s;
  }
  static ModelAndMap* state_;
};
ModelAndMap* MilkBoxAfterOneLoop::state_ = nullptr;

TEST_F(MilkBoxAfterOneLoop, TheBoxAndItsMapHaveTheMethodsShape) {
  const Eigen::Vector3d e = state_->obb.extents;
  std::cout << "OBB " << e.transpose() * 1e3 << " mm, map " << state_->map->dims().transpose() << "\n";
  // Measured 136 x 265 x 118 mm: the box holds every point, and the noisiest
  // points at the silhouette's depth edges stand up to 4 mm off each side.
  EXPECT_NEAR(e.x(), 0.128, 0.010);
  EXPECT_NEAR(e.y(), 0.257, 0.010);
  EXPECT_NEAR(e.z(), 0.119, 0.006);
  // The method's Table 1: 45 x 88 x 42 at 3 mm over its OBB; ours adds the margin.
  for (int axis = 0; axis < 3; ++axis)
    EXPECT_EQ(state_->map->dims()[axis], int(std::ceil((e[axis] + 2 * 0.015) / 0.003 - 1e-9))) << "axis " << axis;
}

// The camera looks down on the box from the side: it sees the top and the
// four sides, never the bottom, so the unseen surface is the bottom.
TEST_F(MilkBoxAfterOneLoop, OcplaneVoxelsLieAtTheBottom) {
  const VoxelMap& map = *state_->map;
  const planning::VoxelCounts counts = map.counts();
  std::int64_t bottom = 0;
  for (int z = 0; z < map.dims().z(); ++z)
    for (int y = 0; y < map.dims().y(); ++y)
      for (int x = 0; x < map.dims().x(); ++x)
        if (map.at({x, y, z}) == planning::VoxelState::Ocplane && map.centreOf({x, y, z}).z() < 0.012) ++bottom;
  std::cout << "counts: unlabeled " << counts.unlabeled << ", empty " << counts.empty << ", occupied " << counts.occupied
            << ", occluded " << counts.occluded << ", ocplane " << counts.ocplane << " (" << bottom
            << " within 12 mm of the table)\n";
  const double footprint_voxels = 0.128 * 0.257 / (0.003 * 0.003);
  EXPECT_GT(counts.ocplane, 0.8 * footprint_voxels) << "the whole bottom is unseen";
  // Measured: 3594 of 3604 within 12 mm of the table. Without carve_margin the
  // depth noise carves holes under the top face: 636 more ocplane voxels there.
  EXPECT_GT(double(bottom), 0.95 * double(counts.ocplane));
}

TEST_F(MilkBoxAfterOneLoop, TheChosenTaskBringsTheBottomIntoView) {
  SimHost sim("world: {plugin: mujoco_world}\narm: {plugin: sim_arm}\n");
  PluginHost judges(judgesYaml());
  const planning::PlanningPlugins plugins{&judges.get<GraspEvaluator>(), &judges.get<StabilityChecker>(),
                                          &judges.get<TaskScorer>(), sim.arm().motionCost()};
  const std::vector<CandidateEvaluation> candidates = planning::evaluateCandidates(scene(), plugins);
  ASSERT_EQ(candidates.size(), 21u) << "the method's 17 and the 4 tips";
  for (const auto& c : candidates)
    std::cout << c.factors.task.name() << ": overlap " << c.hits.occupied << ", new " << c.hits.ocplane << ", grasp "
              << c.factors.grasp.score << ", stability " << c.factors.stability.score << ", reachable "
              << c.factors.motion.reachable << ", Θ " << c.theta << "\n";
  const int best = planning::bestCandidate(candidates);
  ASSERT_GE(best, 0) << "some change must be valid";
  const CandidateEvaluation& chosen = candidates[std::size_t(best)];
  std::cout << "chosen: " << chosen.factors.task.name() << "\n";
  EXPECT_NE(chosen.factors.task.support, ObbSide::NegZ);
  EXPECT_GT(chosen.hits.ocplane, state_->map->counts().ocplane / 2) << "the loop after it sees most of the bottom";
  // The 257 mm side does not fit the 150 mm gripper: no task closes across y.
  for (const auto& c : candidates) {
    if (planning::closingAxis(c.factors.task, state_->obb.extents) == 1) {
      EXPECT_EQ(c.theta, 0.0) << c.factors.task.name();
    }
  }
  EXPECT_FALSE(planning::decideTermination(candidates, state_->map->counts(), 1).stop);
}

TEST_F(MilkBoxAfterOneLoop, TheSameSceneGivesTheSameScores) {
  PluginHost judges(judgesYaml());
  const planning::PlanningPlugins plugins{&judges.get<GraspEvaluator>(), &judges.get<StabilityChecker>(),
                                          &judges.get<TaskScorer>(), nullptr};
  const auto first = planning::evaluateCandidates(scene(), plugins);
  const auto second = planning::evaluateCandidates(scene(), plugins);
  for (std::size_t i = 0; i < first.size(); ++i) {
    EXPECT_EQ(first[i].theta, second[i].theta);
    EXPECT_EQ(first[i].hits.ocplane, second[i].hits.ocplane);
  }
}

// ---------------------------------------------------------------- complete map

// Exact points of an axis-aligned box seen from `eye`: one ray per direction
// on a grid, kept where it enters the box.
std::vector<Eigen::Vector3f> observeBox(const Eigen::Vector3d& eye, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
  std::vector<Eigen::Vector3f> points;
  const Eigen::Vector3d centre = (lo + hi) / 2;
  const Eigen::Vector3d forward = (centre - eye).normalized();
  Eigen::Vector3d right = forward.cross(Eigen::Vector3d::UnitZ());
  if (right.norm() < 1e-6) right = Eigen::Vector3d::UnitX();
  right.normalize();
  const Eigen::Vector3d up = right.cross(forward);
  for (int i = -150; i <= 150; ++i)
    for (int j = -150; j <= 150; ++j) {
      const Eigen::Vector3d d = (forward + 0.0015 * (i * right + j * up)).normalized();
      double t_in = 0, t_out = 1e9;
      for (int a = 0; a < 3; ++a) {
        const double t1 = (lo[a] - eye[a]) / d[a], t2 = (hi[a] - eye[a]) / d[a];
        t_in = std::max(t_in, std::min(t1, t2));
        t_out = std::min(t_out, std::max(t1, t2));
      }
      if (t_in < t_out) points.push_back((eye + t_in * d).cast<float>());
    }
  return points;
}

// Seen from every direction, the bottom included (no table), nothing is left
// to discover: no ocplane voxel, every Θ = 0 and the run stops.
TEST(CompleteMap, EveryThetaIsZeroAndTheRunStops) {
  for (const char* plugin : {"parallel_jaw", "obb_center", "product"})
    if (!PluginHost::available(plugin)) GTEST_SKIP() << plugin << " is not in this build";
  const Eigen::Vector3d lo(-0.064, -0.1285, 0.0), hi(0.064, 0.1285, 0.119);
  PointCloud model;
  std::vector<std::pair<Eigen::Vector3d, std::vector<Eigen::Vector3f>>> views;
  for (int elevation = -60; elevation <= 60; elevation += 30)
    for (int azimuth = 0; azimuth < 360; azimuth += 30) {
      const double e = elevation * kDeg, a = azimuth * kDeg;
      const Eigen::Vector3d eye = Eigen::Vector3d(0, 0, 0.06) + 0.8 * Eigen::Vector3d(std::cos(e) * std::cos(a),
                                                                                       std::cos(e) * std::sin(a), std::sin(e));
      views.emplace_back(eye, observeBox(eye, lo, hi));
      model.xyz.insert(model.xyz.end(), views.back().second.begin(), views.back().second.end());
    }
  for (const Eigen::Vector3d& eye : {Eigen::Vector3d(0, 0, 0.9), Eigen::Vector3d(0, 0, -0.8)}) {
    views.emplace_back(eye, observeBox(eye, lo, hi));
    model.xyz.insert(model.xyz.end(), views.back().second.begin(), views.back().second.end());
  }
  const Obb obb = planning::computeObb(model);
  VoxelMap map(obb, {});
  for (const auto& [eye, points] : views) map.integrate(eye, points);
  map.labelOcplane();
  const planning::VoxelCounts counts = map.counts();
  std::cout << "complete box: occupied " << counts.occupied << ", ocplane " << counts.ocplane << "\n";
  EXPECT_EQ(counts.ocplane, 0);

  PluginHost judges(judgesYaml());
  planning::PlanningScene scene;
  scene.model_W = &model;
  scene.obb = obb;
  scene.map = &map;
  scene.T_W_camera.translation() = Eigen::Vector3d(0.8, 0, 0.6);
  const auto candidates = planning::evaluateCandidates(
      scene, {&judges.get<GraspEvaluator>(), &judges.get<StabilityChecker>(), &judges.get<TaskScorer>(), nullptr});
  for (const auto& c : candidates) EXPECT_EQ(c.theta, 0.0) << c.factors.task.name();
  const planning::TerminationDecision decision = planning::decideTermination(candidates, counts, 1);
  EXPECT_TRUE(decision.stop);
  EXPECT_NE(decision.reason.find("complete"), std::string::npos) << decision.reason;
}

// The milk box (128 x 257 x 119 mm) on its +-X side stands 128 mm on a 119 mm
// wide footprint, ratio 1.08: refused above max_height_ratio 1.0, accepted
// once the stance just pushed round was taller (ratio 1.2).
TEST(Pushability, AStanceNoTallerThanTheOnePushedRoundIsAccepted) {
  for (const char* plugin : {"parallel_jaw", "obb_center", "product"})
    if (!PluginHost::available(plugin)) GTEST_SKIP() << plugin << " is not in this build";
  const Eigen::Vector3d lo(-0.064, -0.1285, 0.0), hi(0.064, 0.1285, 0.119);
  PointCloud model;
  for (int azimuth = 0; azimuth < 360; azimuth += 45) {
    const Eigen::Vector3d eye(0.8 * std::cos(azimuth * kDeg), 0.8 * std::sin(azimuth * kDeg), 0.5);
    const std::vector<Eigen::Vector3f> seen = observeBox(eye, lo, hi);
    model.xyz.insert(model.xyz.end(), seen.begin(), seen.end());
  }
  const Obb obb = planning::computeObb(model);
  VoxelMap map(obb, {});
  map.labelOcplane();
  PluginHost judges(judgesYaml());
  planning::PlanningScene scene;
  scene.model_W = &model;
  scene.obb = obb;
  scene.map = &map;
  scene.T_W_camera.translation() = Eigen::Vector3d(0.8, 0, 0.6);
  const auto pushableOnX = [&](double proven_ratio) {
    planning::CandidateSettings settings;
    settings.max_height_ratio = 1.0;
    settings.proven_height_ratio = proven_ratio;
    const auto candidates = planning::evaluateCandidates(
        scene, {&judges.get<GraspEvaluator>(), &judges.get<StabilityChecker>(), &judges.get<TaskScorer>(), nullptr},
        settings);
    for (const auto& c : candidates)
      if (c.factors.task.name() == "+Z+X") return c.factors.pushability;  // lay it on +X
    throw Error("no candidate +Z+X");
  };
  const Feasibility refused = pushableOnX(0.0);
  EXPECT_FALSE(refused.feasible);
  EXPECT_NE(refused.reason.find("max_height_ratio"), std::string::npos) << refused.reason;
  EXPECT_FALSE(pushableOnX(1.05).feasible);
  const Feasibility accepted = pushableOnX(1.2);
  EXPECT_TRUE(accepted.feasible) << accepted.reason;
  EXPECT_NEAR(accepted.score, 1.0 / (0.128 / 0.119), 0.02) << "scored down by max_height_ratio / ratio";
}

// ---------------------------------------------------------------- termination and bad inputs

TEST(Termination, NamesWhichRuleStopped) {
  planning::VoxelCounts counts;
  counts.ocplane = 500;
  counts.empty = 100000;  // 0.5 % of the map unseen: not complete
  CandidateEvaluation valid;
  valid.theta = 0.2;
  EXPECT_FALSE(planning::decideTermination({valid}, counts, 1).stop);
  EXPECT_NE(planning::decideTermination({valid}, counts, 6).reason.find("max_loops"), std::string::npos);
  EXPECT_NE(planning::decideTermination({CandidateEvaluation{}}, counts, 1).reason.find("every Θ is 0"),
            std::string::npos);
  // Why, from the candidates' own reasons: each counted under its first failing factor.
  CandidateEvaluation wide, rolls, gated;
  wide.factors.grasp = {false, 0.0, "0.211 m across the fingers; and more"};
  rolls.factors.grasp = gated.factors.grasp = {true, 0.5, ""};
  rolls.factors.stability = {false, 0.0, "+X is round"};
  gated.factors.stability = gated.factors.pushability = {true, 1.0, ""};
  gated.factors.motion = {true, 1.0, ""};
  counts.occupied = 1500;  // of 1500 + 500 bounded surface voxels: 75 %
  const std::string why = planning::decideTermination({wide, rolls, gated}, counts, 1).reason;
  EXPECT_NE(why.find("the model holds 75 % of the surface the voxel map bounds"), std::string::npos) << why;
  EXPECT_NE(why.find("of the 3 candidates, 1 fail the grasp (+X-Z: 0.211 m across the fingers), 1 fail the stance "
                     "(+X-Z: +X is round), 1 fail the scorer"),
            std::string::npos)
      << why;
  counts.occupied = 0;
  counts.ocplane = 3;
  EXPECT_NE(planning::decideTermination({valid}, counts, 1).reason.find("min_ocplane_voxels"), std::string::npos);
  counts.ocplane = 90;  // 0.09 % of the map
  EXPECT_TRUE(planning::decideTermination({valid}, counts, 1).stop);
  counts.ocplane = 120;  // 0.12 %
  EXPECT_FALSE(planning::decideTermination({valid}, counts, 1).stop);
}

TEST(Candidates, AnEmptyModelIsANamedError) {
  const PointCloud empty;
  Obb obb;
  obb.extents = kMilkBox;
  VoxelMap map(obb, {});
  planning::PlanningScene scene;
  scene.model_W = &empty;
  scene.obb = obb;
  scene.map = &map;
  try {
    planning::evaluateCandidates(scene, {});
    FAIL() << "expected InvalidInputError";
  } catch (const InvalidInputError& error) {
    EXPECT_NE(std::string(error.what()).find("the model is empty"), std::string::npos) << error.what();
  }
}

}  // namespace
}  // namespace aom::test
