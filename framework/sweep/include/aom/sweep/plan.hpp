#pragma once
// The sweep expanded into cells (variant x object x seed x repeat, in that
// nesting order), each one `aom run` command. The plan is written to
// OUT/sweep.json so that `--cell K` (a Slurm array task) and `--collect` see
// exactly the cells that were planned, without re-reading configs.
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "aom/sweep/statistics.hpp"
#include "aom/sweep/sweep_file.hpp"

namespace aom::sweep {

struct Cell {
  std::size_t index = 0;  ///< position in the plan; the Slurm array task id
  std::string id;         ///< VARIANT__OBJECT__sSEED[__rN]: the cell's folder name
  std::string variant;
  std::string object;
  std::uint64_t seed = 0;
  int repeat = 1;  ///< 1-based
  /// After the aom binary: run CONFIG --seed S --set ...; the run folder
  /// (--out) is added when the cell runs.
  std::vector<std::string> arguments;
};

struct SweepPlan {
  std::string name;
  std::string source;       ///< the sweep file as named
  std::string description;
  std::string workdir;      ///< cells run here (relative config paths are relative to it)
  std::vector<std::string> variants;  ///< labels in file order
  std::vector<std::string> objects;   ///< labels in file order
  std::vector<std::string> metrics;
  std::string baseline;
  BootstrapSettings bootstrap;
  double time_limit_s = 0;
  std::vector<Cell> cells;

  const Cell* find(const std::string& id) const;
};

/// `plugin_paths` are passed on to every cell as --plugin-path.
SweepPlan planSweep(const SweepSpec& spec, const std::vector<std::string>& plugin_paths = {});

/// runs/sweeps/NAME (stable, so that running the same command again resumes).
std::filesystem::path defaultOutputFolder(const SweepPlan& plan);
std::filesystem::path cellFolder(const std::filesystem::path& out, const Cell& cell);

/// OUT/sweep.json, written atomically.
void writePlan(const std::filesystem::path& out, const SweepPlan& plan);
/// Throws aom::Error naming the file when it is missing or malformed.
SweepPlan readPlan(const std::filesystem::path& out);

/// Writes `text` to `path` through a temporary file and a rename, so that a
/// crash leaves either the old file or the new one, never half of one.
void writeFileAtomically(const std::filesystem::path& path, const std::string& text);

}  // namespace aom::sweep
