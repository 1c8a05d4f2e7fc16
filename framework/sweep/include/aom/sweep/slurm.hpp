#pragma once
// Slurm: a job-array script with one array task per cell to run, each task
// `aom sweep SWEEP --out OUT --cell K`; cells write only their own folder,
// so a filesystem shared by the nodes is all it needs. `aom sweep --collect
// OUT` aggregates once the tasks are done.
#include <filesystem>
#include <string>
#include <vector>

#include "aom/sweep/plan.hpp"

namespace aom::sweep {

struct SlurmOptions {
  std::string partition;             ///< --partition; empty: the cluster's default
  std::string time;                  ///< --time; empty: from the sweep's time_limit, else the partition's default
  std::string mem;                   ///< --mem
  std::vector<std::string> extra;    ///< more #SBATCH options, e.g. --account=x
  int max_parallel = 0;              ///< array throttle (%N); 0: none
};

struct SlurmJob {
  std::filesystem::path out;         ///< absolute
  std::string aom_binary;            ///< absolute
  std::vector<std::string> plugin_paths;  ///< passed on to every task
};

/// "0-3,5,7-9" (indices sorted, runs of consecutive ones joined).
std::string arraySpec(std::vector<std::size_t> indices);

/// Slurm's --time from seconds: the cell's time limit plus a margin for
/// starting up, so that the cell's own limit (recorded as timeout) comes first.
std::string slurmTime(double time_limit_s);

std::string slurmScript(const SweepPlan& plan, const std::vector<const Cell*>& cells, const SlurmJob& job,
                        const SlurmOptions& options);

/// Writes OUT/slurm/sweep.sbatch (executable) and makes OUT/slurm/logs.
std::filesystem::path writeSlurmScript(const SweepPlan& plan, const std::vector<const Cell*>& cells, const SlurmJob& job,
                                       const SlurmOptions& options);

/// Runs `sbatch --parsable SCRIPT`; returns the job id. Throws aom::Error
/// with sbatch's own message when it is missing or refuses the job.
std::string submitSlurmScript(const std::filesystem::path& script);

/// 'text' for a POSIX shell.
std::string shellQuote(const std::string& text);

}  // namespace aom::sweep
