// The run and the outer loop's control: loops until the planner stops or a support change fails, then the final model. See pipeline_impl.hpp.
#include "pipeline_impl.hpp"

namespace aom::pipeline {

Result Pipeline::Impl::run() {
  start_ = Clock::now();
  if (checkpoints_.resume) {
    restoreCheckpoint();
    resumeQuality();
  }
  if (!stopped_) runLoops();
  Result result = resultSoFar();
  finishModel(result);
  finishQuality(true);  // the last loop's figures were computed while the model was meshed
  result.framework_seconds = phases_;
  log_.info("done in " + fixed(seconds(start_), 1) + " s: " + result.stop_reason);
  return result;
}

// Nothing else runs on the pipeline's state now: its thread is blocked in
// a plugin call that the watchdog does not let return.
Result Pipeline::Impl::stopAfterOverrun(const std::string& reason) {
  if (stopped_) {  // the mesher: the loops' own stop reason stands
    result_.stop_reason += "; then " + reason;
  } else {
    result_.stop_reason = "stopped in loop " + std::to_string(loop_ + 1) + ": " + reason;
    keepFramesOfFirstLoop();
  }
  Result result = resultSoFar();
  outputs_.writeModel(result.model_M);
  outputs_.writeObb(loops_.empty() ? Obb{} : loops_.back().obb);
  if (checkpoints_.enabled) {
    try {
      store_.waitForWrites();
    } catch (const Error& error) {
      log_.warn(std::string("the last checkpoint was not written: ") + error.what());
    }
  }
  result.framework_seconds = phases_;
  return result;
}

void Pipeline::Impl::discardCheckpoint() {
  if (!checkpoints_.enabled) return;
  try {
    store_.waitForWrites();
  } catch (const Error& error) {  // the run is over: the checkpoint that failed is not needed any more
    log_.warn(std::string("the last checkpoint was not written: ") + error.what());
  }
  store_.remove();
}

/// The outer loop, from wherever the run stands (loop_, current_).
void Pipeline::Impl::runLoops() {
  for (;;) {
    try {
      if (!current_) {
        current_ = startLoop(loop_);
        checkpoint();
      }
      turn(*current_);
      camera_pose_ = current_->latest.rgbd.T_W_C;
      camera_intrinsics_ = current_->latest.rgbd.intrinsics;
      LoopRecord record = std::move(current_->record);
      current_.reset();
      closeLoop(record);
      mergeLoop(record, prior_T_M_L_);
      const Pose3 T_M_last = record.T_M_L * record.frames.back().T_L;
      result_.T_W_M = T_M_last.inverse();
      outputs_.writeModel(model_M_);
      const bool stop = plan(record, result_);
      loops_.push_back(std::move(record));
      LoopRecord& done = loops_.back();
      ActionResult change;
      if (!stop) change = changeSupport(done, result_);
      startQuality(done);  // computed while the next loop turns, or while the model is meshed
      outputs_.writeLoopRow(done);
      if (observer_) observer_->onLoopDone(done);
      if (stop || !change.success) break;
      prior_T_M_L_ = T_M_last * change.intended_motion_W.inverse();
      ++loop_;
      current_ = startLoop(loop_, std::move(*after_change_));  // the view that checked the change is its first frame
      after_change_.reset();
      checkpoint();
    } catch (const Error& error) {
      result_.stop_reason = "stopped in loop " + std::to_string(loop_ + 1) + ": " + error.what();
      keepFramesOfFirstLoop();
      log_.error(result_.stop_reason + " (the partial model is kept)");
      break;
    }
  }
  stopped_ = true;
  checkpoint();
}

/// The loops' result and the smoothed model, before meshing.
Result Pipeline::Impl::resultSoFar() {
  Result result = result_;
  result.loops = loops_;
  const PhaseTimer timer(phases_, "smoothing");
  result.model_M = perception::smoothSurface(model_M_, s_.model_smoothing_radius, 1, s_.model_smoothing_max_normal_deg);
  return result;
}

/// A run that stops before its first loop is merged still has the frames
/// it kept: model.ply holds them (fused as registered so far), and the stop
/// reason says so. Later loops' frames are not merged unregistered.
void Pipeline::Impl::keepFramesOfFirstLoop() {
  if (!model_M_.empty() || !current_ || current_->record.frames.empty()) return;
  const LoopRecord& record = current_->record;
  std::vector<PointCloud> clouds;
  for (const auto& f : record.frames) clouds.push_back(perception::transformed(f.object_W, f.T_L_odometry));
  model_M_ = perception::fuseVoxelGrid(clouds, s_.model_voxel);
  result_.T_W_M = record.frames.back().T_L_odometry.inverse();
  ++model_merges_;
  result_.stop_reason += "; model.ply holds the " + std::to_string(record.frames.size()) +
                         " frame(s) that loop kept (" + std::to_string(model_M_.size()) + " points)";
}

void Pipeline::Impl::finishModel(Result& result) {
  if (p_.mesher != nullptr && result.model_M.size() >= 100) {
    try {
      result.mesh = p_.mesher->reconstruct(result.model_M);
      outputs_.writeMesh(*result.mesh);
    } catch (const Error& error) {
      log_.warn(std::string("meshing failed: ") + error.what() + "; model.ply is still written");
    }
  }
  outputs_.writeModel(result.model_M);
  writeModelLoops(result.model_M);
  outputs_.writeObb(loops_.empty() ? Obb{} : loops_.back().obb);
}

/// model_loops.ply: the merged loop whose frames first saw each model point
/// (a frame point within two model voxels, in the model frame).
void Pipeline::Impl::writeModelLoops(const PointCloud& model_M) const {
  std::vector<std::vector<Eigen::Vector3f>> seen_M;
  for (const LoopRecord& loop : loops_) seen_M.push_back(framePointsInM(loop.frames, loop.T_M_L, false));
  if (loops_.empty() && current_ && !model_M.empty())  // keepFramesOfFirstLoop: loop 1 as registered so far
    seen_M.push_back(framePointsInM(current_->record.frames, Pose3::Identity(), true));
  const double radius = 2 * s_.model_voxel;
  outputs_.writeModelLoops(perception::firstLoopLabels(model_M.xyz, seen_M, radius), radius);
}

Pipeline::Pipeline(const Plugins& plugins, const Settings& settings, core::RunLog& log, std::string run_directory,
                   Observer* observer, const CheckpointOptions& checkpoints)
    : impl_(std::make_unique<Impl>(plugins, settings, log, std::move(run_directory), observer, checkpoints)) {}
Pipeline::~Pipeline() = default;
Result Pipeline::run() { return impl_->run(); }
void Pipeline::discardCheckpoint() { impl_->discardCheckpoint(); }
Result Pipeline::stopAfterOverrun(const std::string& reason) { return impl_->stopAfterOverrun(reason); }

}  // namespace aom::pipeline
