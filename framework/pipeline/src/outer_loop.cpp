// The outer loop's steps between two rotations: merging the loop into the model, planning the next support, and changing it. See pipeline_impl.hpp.
#include "pipeline_impl.hpp"

namespace aom::pipeline {

/// The outlier removal after a loop is merged (pipeline.model_merge_outlier_filter).
PointCloud Pipeline::Impl::removeMergeOutliers(const PointCloud& cloud) const {
  return s_.model_merge_outlier_filter == "local" ? perception::removeLocalOutliers(cloud)
                                                  : perception::removeStatisticalOutliers(cloud);
}

void Pipeline::Impl::mergeLoop(LoopRecord& record, const Pose3& prior_T_M_L) {
  std::vector<PointCloud> clouds;
  for (const auto& f : record.frames) clouds.push_back(perception::transformed(f.object_W, f.T_L));
  PointCloud partial;
  {
    const PhaseTimer timer(phases_, "merge");
    partial = perception::removeStatisticalOutliers(perception::fuseVoxelGrid(clouds, s_.model_voxel));
  }
  if (record.loop == 0) {
    record.T_M_L = Pose3::Identity();
    model_M_ = std::move(partial);
    ++model_merges_;
    return;
  }
  perception::InterLoopOptions options;
  options.min_fitness = s_.inter_loop_min_fitness;
  const perception::InterLoopResult r =
      perception::registerLoop(partial, model_M_, prior_T_M_L, *p_.registration, options);
  record.T_M_L = r.registration.T_target_source;
  record.inter_loop_global = r.used_global;
  record.inter_loop_fitness = r.registration.fitness;
  log_.info("loop " + std::to_string(record.loop + 1) + " registered to the model: fitness " +
            fixed(r.registration.fitness, 2) + (r.used_global ? " (global registration fallback)" : "") +
            (r.succeeded ? "" : " - below inter_loop_min_fitness, kept anyway"));
  levelOnTable(record);
  const PhaseTimer timer(phases_, "merge");
  model_M_ = removeMergeOutliers(
      perception::fuseVoxelGrid({model_M_, perception::transformed(partial, record.T_M_L)}, s_.model_voxel));
  ++model_merges_;
}

/// Why a step's registration is not kept: too little overlap, or a fit the
/// plugin does not trust (it said so even with enough overlap).
std::string Pipeline::Impl::registrationProblem(const RegistrationResult& reg) const {
  if (reg.fitness < s_.min_step_fitness)
    return "registration fitness " + fixed(reg.fitness, 2) + " < " + fixed(s_.min_step_fitness, 2) +
           " (min_step_fitness)";
  return "registration did not converge (fitness " + fixed(reg.fitness, 2) + " after " +
         std::to_string(reg.iterations) + " iterations: the points leave a slide or turn free, or the iterations ran out)";
}

/// The object rests on the table in every loop: a registered model whose
/// support face stands off the table (ICP slid along a direction the
/// loops' overlap does not fix) is moved onto it.
void Pipeline::Impl::levelOnTable(LoopRecord& record) {
  if (!s_.inter_loop_table_contact) return;
  const double height = perception::supportHeightAboveTable(model_M_, record.T_M_L);
  if (std::abs(height) <= s_.inter_loop_table_tolerance) return;
  record.T_M_L = perception::levelledOnTable(record.T_M_L, height);
  record.inter_loop_levelled_mm = -height * 1e3;
  log_.info("loop " + std::to_string(record.loop + 1) + ": the model's support face stood " + fixed(height * 1e3, 1) +
            " mm " + (height > 0 ? "above" : "below") + " the table after registration; moved onto it " +
            "(pipeline.inter_loop_table_tolerance " + fixed(s_.inter_loop_table_tolerance * 1e3, 1) + " mm)");
}

/// Height over the narrower footprint side of the OBB as it stands (its
/// axis nearest the table normal is the height).
double Pipeline::Impl::heightRatio(const Obb& obb) {
  int up = 0;
  for (int i = 1; i < 3; ++i)
    if (std::abs(obb.T_W_B.linear()(2, i)) > std::abs(obb.T_W_B.linear()(2, up))) up = i;
  return obb.extents[up] / std::min(obb.extents[(up + 1) % 3], obb.extents[(up + 2) % 3]);
}

/// OBB, voxel map, candidates and the decision to stop. True = stop.
bool Pipeline::Impl::plan(LoopRecord& record, Result& result) {
  const PointCloud model_W = perception::transformed(model_M_, result.T_W_M);
  planning::ObbOptions obb_options;
  obb_options.method = s_.obb_method;
  record.obb = planning::computeObb(model_W, obb_options);
  std::optional<PhaseTimer> timer(std::in_place, phases_, "voxel_map");
  planning::VoxelMap map = buildMap(record, result.T_W_M);
  record.map_dims = map.dims();
  record.counts = map.counts();
  result.ocplane_fraction = double(record.counts.ocplane) / double(std::max<std::int64_t>(1, record.counts.total()));
  outputs_.writeMap(record.loop, map);
  timer.emplace(phases_, "candidates");

  planning::PlanningScene scene;
  scene.model_W = &model_W;
  scene.obb = record.obb;
  scene.map = &map;
  scene.T_W_camera.linear() = camera_pose_.linear();  // the camera's view, for where a tip lands
  scene.T_W_camera.translation() = record.frames.back().camera_W;
  scene.intrinsics = camera_intrinsics_;
  scene.quality = meanFitness(record);
  planning::CandidateSettings candidates = s_.candidates;
  candidates.expected_push_deg = std::clamp(std::abs(record.turned_deg) / std::max(1, int(record.frames.size()) - 1),
                                            1.0, 90.0);
  if (std::abs(record.turned_deg) >= s_.loop_degrees) candidates.proven_height_ratio = heightRatio(record.obb);
  record.candidates = planning::evaluateCandidates(
      scene, {p_.grasp_evaluator, p_.stability_checker, p_.task_scorer, p_.arm->motionCost()}, candidates);
  outputs_.writeTasks(record.loop, record.candidates);
  timer.reset();
  const planning::TerminationDecision decision =
      planning::decideTermination(record.candidates, record.counts, record.loop + 1, s_.termination);
  const int best = planning::bestCandidate(record.candidates);
  log_.info("loop " + std::to_string(record.loop + 1) + " map " + std::to_string(map.dims().x()) + " x " +
            std::to_string(map.dims().y()) + " x " + std::to_string(map.dims().z()) + ": " +
            std::to_string(record.counts.ocplane) + " ocplane voxels left (" +
            fixed(100 * result.ocplane_fraction, 2) + " %), " + std::to_string(record.counts.occupied) +
            " occupied" +
            (best >= 0 ? "; best task " + record.candidates[std::size_t(best)].factors.task.name() + " with Θ " +
                             fixed(record.candidates[std::size_t(best)].theta, 4)
                       : "; no valid task"));
  if (!decision.stop) return false;
  result.stop_reason = decision.reason;
  result.complete = planning::isComplete(record.counts, s_.termination);
  return true;
}

double Pipeline::Impl::meanFitness(const LoopRecord& record) const {
  double sum = 0;
  for (std::size_t i = 1; i < record.frames.size(); ++i) sum += record.frames[i].fitness;
  return std::clamp(sum / double(std::max<std::size_t>(1, record.frames.size() - 1)), 0.0, 1.0);
}

/// Every kept frame of every loop, in the table frame now.
planning::VoxelMap Pipeline::Impl::buildMap(const LoopRecord& current, const Pose3& T_W_M) const {
  planning::VoxelMap map(current.obb, s_.map);
  map.markSupport(0.0);
  const auto integrateLoop = [&](const LoopRecord& loop) {
    for (const FrameRecord& f : loop.frames) {
      const Pose3 T = T_W_M * loop.T_M_L * f.T_L;
      std::vector<Eigen::Vector3f> object, around;
      for (const auto& p : f.object_W.xyz) object.push_back((T * p.cast<double>()).cast<float>());
      for (const auto& p : f.surroundings_W) around.push_back((T * p.cast<double>()).cast<float>());
      map.integrateFreeSpace(T * f.camera_W, around);
      map.integrate(T * f.camera_W, object);
    }
  };
  for (const auto& loop : loops_) integrateLoop(loop);
  integrateLoop(current);  // not in loops_ yet
  map.labelOcplane();
  return map;
}

/// Tries the candidates in attemptOrder() (grasps by falling Θ, then tips)
/// until a support change is done and the camera recognises the stance.
ActionResult Pipeline::Impl::changeSupport(LoopRecord& record, Result& result) {
  const std::vector<std::size_t> order = planning::attemptOrder(record.candidates);
  ActionResult last;
  Obb obb = record.obb;                  // where the object stands now, as the camera last saw it
  Pose3 T_W_M = result.T_W_M;
  Pose3 moved = Pose3::Identity();       // by attempts that left it on the same side
  for (int attempt = 0; attempt < s_.max_support_change_attempts && attempt < int(order.size()); ++attempt) {
    const planning::CandidateEvaluation& c = record.candidates[order[std::size_t(attempt)]];
    if (c.theta <= 0) break;
    log_.info("support change " + c.factors.task.name() + " (Θ " + fixed(c.theta, 4) + ")");
    const SupportChangeAction action{c.factors.task, obb};
    const auto change_start = Clock::now();
    last = armCall("support change", [&] { return p_.arm->changeSupport(action); });
    if (observer_) {
      ActionRecord done;
      done.type = ActionRecord::Type::SupportChange;
      done.loop = record.loop;
      done.attempt = attempt;
      done.support_change = action;
      done.result = last;
      done.call_s = seconds(change_start);
      observer_->onAction(done);
    }
    const std::string task = "support change " + c.factors.task.name();
    const bool arm_failed = !last.success;
    if (arm_failed) {
      // The camera, not the arm, says where the object is after a failed
      // call: a grasp that dropped it or a call that broke off mid-motion
      // moves it (fault campaign, grasp_drop), so the next task is planned
      // on the object where it now stands.
      writeVerdict(record.loop, task, last, "arm failed", "");
      log_.warn(task + " failed: " + last.message + "; the camera looks where the object stands");
      last.intended_motion_W = Pose3::Identity();
    }
    const auto look = [&](const Capture& view) {
      const PhaseTimer timer(phases_, "stance_check");
      checks::Stance stance = checks::recogniseStance(s_, *p_.registration, model_M_, T_W_M, obb, c.factors.task, last,
                                                      view.rgbd, view.segmentation.object_W);
      stance.verdict.loop = record.loop;
      outputs_.writeVerdict(stance.verdict);
      return stance;
    };
    Capture view = captureAfter(task, last, record.loop, std::nullopt);
    checks::Stance stance = look(view);
    if (stance.verdict.verdict == "unrecognised") {
      // One view can be a bad one (an exposure shift, depth missing; fault
      // campaign, exposure): a second look before the run gives up on it.
      log_.warn(task + ": " + stance.verdict.note + "; looking again");
      view = captureAfter(task, last, record.loop, std::nullopt);
      stance = look(view);
    }
    const std::string& verdict = stance.verdict.verdict;
    if (arm_failed && verdict == "unrecognised") {
      log_.warn(task + ": after the failed call " + stance.verdict.note + "; trying the next task on the last OBB");
      continue;
    }
    if (verdict == "ok" || verdict == "landed on another side") {
      if (arm_failed) {
        log_.warn(task + " failed (" + last.message + "), but the camera sees the object on another side: " +
                  stance.verdict.note);
        last.success = true;
        last.message = "the arm reported a failure (" + last.message + ")";
      } else if (verdict == "ok") {
        log_.info("support change done: " + last.message + "; the camera sees " + stance.verdict.note);
      } else {
        log_.warn(task + " done, but the camera sees " + stance.verdict.note);
      }
      // The arm's intended motion stays the prior when ICP from it fitted; else the camera's.
      if (arm_failed || !stance.as_intended || verdict != "ok") last.intended_motion_W = stance.motion_W;
      last.intended_motion_W = last.intended_motion_W * moved;
      record.chosen_task = c.factors.task.name();
      record.chosen_theta = c.theta;
      record.support_change = last.message + "; camera: " + stance.verdict.note;
      after_change_ = std::move(view);
      return last;
    }
    if (!arm_failed) {  // a failed call keeps its own message for the stop reason
      last.success = false;
      last.message = stance.verdict.note;
    }
    if (verdict == "unrecognised") {
      log_.warn(task + ": " + stance.verdict.note + "; no plan from the last model fits");
      break;
    }
    log_.warn(task + ": " + stance.verdict.note + "; trying the next task where it stands");
    obb.T_W_B = stance.motion_W * obb.T_W_B;
    T_W_M = stance.motion_W * T_W_M;
    moved = stance.motion_W * moved;
  }
  result.stop_reason = "no support change succeeded (last: " + last.message + "); the partial model is kept";
  record.support_change = last.message;
  return last;
}

}  // namespace aom::pipeline
