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

/// Returns an exit code: 0 when the run ended (complete or not, the reason is
/// logged and in metrics.json), 1 when it could not run at all.
int runModelling(const core::ResolvedConfig& config, core::InstanceSet& instances, core::RunLog& log,
                 const std::string& run_directory);

}  // namespace aom::app
