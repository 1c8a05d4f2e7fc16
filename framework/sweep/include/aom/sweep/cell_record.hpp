#pragma once
// cell.json: what happened to one cell, written when it starts (status
// running) and again when it ends. A cell is finished only when its process
// exited 0 and its run folder holds metrics.json.
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "aom/sweep/plan.hpp"

namespace aom::sweep {

enum class CellStatus { NotRun, Running, Ok, Failed, Timeout, Interrupted };

std::string toString(CellStatus status);
CellStatus cellStatusFromString(const std::string& text);

struct CellRecord {
  std::string id;
  std::size_t index = 0;
  CellStatus status = CellStatus::NotRun;
  int exit_code = -1;           ///< -1: none (killed by a signal, or not ended)
  std::string signal;           ///< "SIGSEGV" when a signal ended it
  double wall_s = 0;
  std::string started;          ///< local time, ISO 8601
  std::string finished;
  std::vector<std::string> arguments;  ///< as planned (Cell::arguments)
  std::vector<std::string> command;    ///< the full argv as executed
  std::string workdir;
  std::string git_revision;
  std::string aom_version;
  std::string host;
  std::uint64_t seed = 0;
  int attempt = 1;
  int pid = 0;
  std::string slurm_task;       ///< JOBID_TASK under Slurm
  std::string note;             ///< why it failed, when the exit code does not say
  std::vector<std::string> log_tail;
};

/// The record's folder layout.
inline std::filesystem::path recordPath(const std::filesystem::path& cell_folder) { return cell_folder / "cell.json"; }
inline std::filesystem::path logPath(const std::filesystem::path& cell_folder) { return cell_folder / "cell.log"; }
inline std::filesystem::path runFolder(const std::filesystem::path& cell_folder) { return cell_folder / "run"; }

void writeCellRecord(const std::filesystem::path& cell_folder, const CellRecord& record);
/// nullopt when there is no cell.json; a damaged one (a crash while writing
/// is excluded by the atomic write, but not an editor) reads as Failed with a note.
std::optional<CellRecord> readCellRecord(const std::filesystem::path& cell_folder);

/// What a cell's folder says about it now.
enum class CellState {
  ToRun,     ///< never started, or started and not ended (the sweep was killed)
  Finished,  ///< exited 0 with metrics.json, with the planned arguments
  Failed,    ///< failed or timed out: re-run only with --retry-failed
  Stale,     ///< finished or failed with other arguments than planned now (the sweep file changed)
};
CellState cellState(const std::filesystem::path& out, const Cell& cell);
std::string toString(CellState state);

/// The last `lines` lines of a log file (at most 64 KB read from its end).
std::vector<std::string> logTail(const std::filesystem::path& log, std::size_t lines = 20);

}  // namespace aom::sweep
