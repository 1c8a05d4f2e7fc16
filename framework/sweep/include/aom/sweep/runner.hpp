#pragma once
// Runs cells as their own `aom run` processes, N at a time, on this machine.
// A crash, a non-zero exit or a time-out of one cell is recorded in its
// cell.json and never stops the others. SIGINT/SIGTERM stop the running
// cells (recorded as interrupted, so they run again next time); a SIGKILLed
// sweep takes its cells with it (PR_SET_PDEATHSIG) and leaves their records
// at "running", which also run again next time.
#include <filesystem>
#include <iosfwd>
#include <string>
#include <vector>

#include "aom/sweep/cell_record.hpp"
#include "aom/sweep/plan.hpp"

namespace aom::sweep {

struct RunnerOptions {
  std::filesystem::path out;  ///< the sweep's output folder
  std::string aom_binary;     ///< the program each cell runs (`aom run ...`)
  int jobs = 1;
  std::ostream* console = nullptr;  ///< progress and events; nullptr: quiet
  bool console_is_tty = false;      ///< redraw one status line in place
  std::string git_revision;
  std::string aom_version;
  double kill_grace_s = 10;  ///< SIGTERM, then SIGKILL after this long
};

struct RunReport {
  std::size_t started = 0, ok = 0, failed = 0, timed_out = 0, interrupted = 0;
  int stop_signal = 0;  ///< the signal that stopped the sweep, 0 if none
};

/// The cells a run starts: never run, unfinished (interrupted, killed), or
/// run with other arguments than now; failed ones too with `retry_failed`.
std::vector<const Cell*> cellsToRun(const SweepPlan& plan, const std::filesystem::path& out, bool retry_failed);

/// Runs `cells` (in order, `jobs` at a time) and returns when all ended or a
/// stop signal arrived. Earlier attempts of a cell move to its previous/ folder.
RunReport runCells(const SweepPlan& plan, const std::vector<const Cell*>& cells, const RunnerOptions& options);

/// "1m05s", "2h03m": for progress lines.
std::string formatDuration(double seconds);

}  // namespace aom::sweep
