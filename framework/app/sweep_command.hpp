#pragma once
// `aom sweep`: runs a sweep file's cells locally (--jobs N) or as a Slurm job
// array (--slurm), one cell (--cell K, what an array task runs), or only
// aggregates a sweep's folder (--collect DIR). See README.md, "Sweeps".
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "aom/sweep/slurm.hpp"

namespace aom::app {

struct SweepOptions {
  std::string sweep_file;
  std::string out;
  int jobs = 1;
  bool retry_failed = false;
  bool dry_run = false;
  bool slurm = false;
  bool emit_only = false;
  sweep::SlurmOptions slurm_options;
  long cell = -1;
  std::string collect;
  std::vector<std::string> plugin_paths;
};

/// Registers the subcommand and its options on `app`; run() after parsing.
class SweepCommand {
 public:
  explicit SweepCommand(CLI::App& app);
  bool selected() const { return command_->parsed(); }
  int run() const;

 private:
  CLI::App* command_ = nullptr;
  CLI::Option* jobs_ = nullptr;  ///< given explicitly: with --slurm, the array's throttle
  SweepOptions options_;
};

}  // namespace aom::app
