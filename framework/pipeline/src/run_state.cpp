// What a checkpoint holds: the run state, saved and restored by one list of
// fields (runState, and state_codec.hpp for the records). See pipeline_impl.hpp.
#include "pipeline_impl.hpp"

namespace aom::pipeline {

template <class Archive>
void Pipeline::Impl::runState(Archive& a) {
  a(loop_, prior_T_M_L_, stopped_, result_.complete, result_.stop_reason, result_.ocplane_fraction, result_.T_W_M);
  a(loops_, edges_, quality_loops_written_, model_merges_, current_);
}

/// Everything the loops need to go on, after the step just done.
void Pipeline::Impl::checkpoint() {
  finishQuality(false);
  if (!checkpoints_.enabled) return;
  const PhaseTimer timer(phases_, "checkpoint");
  const auto started = Clock::now();
  // The model before the state that refers to it: a kill in between leaves
  // the old state with its own model file.
  const bool new_model = model_merges_ != model_merges_written_;
  if (new_model) store_.writeModel(model_merges_, model_M_);
  model_merges_written_ = model_merges_;
  StateWriter out;
  // Twice the last state: a step that keeps a second frame doubles it, and
  // capacity never touched costs no memory.
  out.reserve(2 * state_bytes_ + (std::size_t(1) << 20));
  codec::Saving saving(out);
  runState(saving);
  std::vector<std::string> appended = Outputs::appendedFiles();
  if (checkpoints_.host != nullptr)
    for (auto& name : checkpoints_.host->appendedFiles()) appended.push_back(std::move(name));
  std::string host = checkpoints_.host != nullptr ? checkpoints_.host->save() : "";
  state_bytes_ = out.size();
  const std::size_t host_bytes = host.size();
  store_.writeState(out.take(), std::move(host), appended, new_model ? model_merges_ : 0);
  log_.debug("checkpoint: " + fixed(double(state_bytes_) / 1e6, 1) + " MB of pipeline state, " +
             fixed(double(host_bytes) / 1e6, 1) + " MB of host state, encoded in " +
             fixed(seconds(started) * 1e3, 0) + " ms (written in the background)");
  if (checkpoints_.halt_after_steps > 0 && ++steps_checkpointed_ == checkpoints_.halt_after_steps) {
    store_.waitForWrites();
    log_.warn("halting after checkpoint " + std::to_string(steps_checkpointed_) + " (halt_after_steps, a test hook)");
    std::_Exit(kHaltExitCode);
  }
}

void Pipeline::Impl::restoreCheckpoint() {
  const CheckpointStore::Saved saved = store_.readState();
  StateReader in(saved.pipeline_state, "the pipeline in '" + store_.folder() + "'");
  codec::Loading loading(in);
  runState(loading);
  in.expectEnd();
  model_merges_written_ = model_merges_;
  model_M_ = {};
  if (model_merges_ > 0) store_.readModel(model_merges_, model_M_);
  for (LoopRecord& loop : loops_)
    for (FrameRecord& frame : loop.frames) store_.readFramePoints(frame);
  if (current_)
    for (FrameRecord& frame : current_->record.frames) store_.readFramePoints(frame);
  if (checkpoints_.host != nullptr) checkpoints_.host->restore(saved.host_state);
  log_.info("resumed from " + store_.folder() + ": " +
            (stopped_ ? std::string("the loops had ended; finishing the model")
                      : "loop " + std::to_string(loop_ + 1) + ", " +
                            (current_ ? std::to_string(current_->record.frames.size()) + " frames and " +
                                            std::to_string(current_->record.pushes) + " pushes done"
                                      : std::string("not started"))));
}

}  // namespace aom::pipeline
