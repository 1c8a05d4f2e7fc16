#pragma once
// `aom run`: the modelling pipeline over the configured instances, then, when
// the world has ground truth, the evaluation and metrics.json.
#include <string>

namespace aom::core {
class InstanceSet;
class RunLog;
struct ResolvedConfig;
}  // namespace aom::core

namespace aom::app {

struct ModellingOptions {
  bool resume = false;       ///< continue from the run folder's checkpoint
  int halt_after_steps = 0;  ///< test hook (pipeline::CheckpointOptions)
  bool record = false;       ///< keep every frame and action (TUM RGB-D layout, aom/recording)
};

/// Returns an exit code: 0 when the run ended (complete or not, the reason is
/// logged and in metrics.json), 1 when it could not run at all. A checkpoint
/// is kept in RUN/checkpoint while the run is going and removed at the end.
int runModelling(const core::ResolvedConfig& config, core::InstanceSet& instances, core::RunLog& log,
                 const std::string& run_directory, const ModellingOptions& options = {});

}  // namespace aom::app
