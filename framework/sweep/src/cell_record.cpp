#include "aom/sweep/cell_record.hpp"

#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

namespace aom::sweep {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

const std::vector<std::pair<CellStatus, const char*>> kStatusNames{
    {CellStatus::NotRun, "not_run"}, {CellStatus::Running, "running"},  {CellStatus::Ok, "ok"},
    {CellStatus::Failed, "failed"},  {CellStatus::Timeout, "timeout"}, {CellStatus::Interrupted, "interrupted"}};

}  // namespace

std::string toString(CellStatus status) {
  for (const auto& [value, name] : kStatusNames)
    if (value == status) return name;
  return "?";
}

CellStatus cellStatusFromString(const std::string& text) {
  for (const auto& [value, name] : kStatusNames)
    if (text == name) return value;
  return CellStatus::Failed;
}

std::string toString(CellState state) {
  switch (state) {
    case CellState::ToRun: return "to run";
    case CellState::Finished: return "finished";
    case CellState::Failed: return "failed";
    case CellState::Stale: return "stale";
  }
  return "?";
}

void writeCellRecord(const fs::path& cell_folder, const CellRecord& r) {
  const json j{{"id", r.id},
               {"index", r.index},
               {"status", toString(r.status)},
               {"exit_code", r.exit_code},
               {"signal", r.signal},
               {"wall_s", r.wall_s},
               {"started", r.started},
               {"finished", r.finished},
               {"arguments", r.arguments},
               {"command", r.command},
               {"workdir", r.workdir},
               {"git_revision", r.git_revision},
               {"aom_version", r.aom_version},
               {"host", r.host},
               {"seed", r.seed},
               {"attempt", r.attempt},
               {"pid", r.pid},
               {"slurm_task", r.slurm_task},
               {"note", r.note},
               {"log_tail", r.log_tail}};
  writeFileAtomically(recordPath(cell_folder), j.dump(2) + "\n");
}

std::optional<CellRecord> readCellRecord(const fs::path& cell_folder) {
  std::ifstream in(recordPath(cell_folder));
  if (!in) return std::nullopt;
  CellRecord r;
  try {
    const json j = json::parse(in);
    r.id = j.value("id", "");
    r.index = j.value("index", std::size_t(0));
    r.status = cellStatusFromString(j.value("status", "failed"));
    r.exit_code = j.value("exit_code", -1);
    r.signal = j.value("signal", "");
    r.wall_s = j.value("wall_s", 0.0);
    r.started = j.value("started", "");
    r.finished = j.value("finished", "");
    r.arguments = j.value("arguments", std::vector<std::string>{});
    r.command = j.value("command", std::vector<std::string>{});
    r.workdir = j.value("workdir", "");
    r.git_revision = j.value("git_revision", "");
    r.aom_version = j.value("aom_version", "");
    r.host = j.value("host", "");
    r.seed = j.value("seed", std::uint64_t(0));
    r.attempt = j.value("attempt", 1);
    r.pid = j.value("pid", 0);
    r.slurm_task = j.value("slurm_task", "");
    r.note = j.value("note", "");
    r.log_tail = j.value("log_tail", std::vector<std::string>{});
  } catch (const json::exception& e) {
    r.status = CellStatus::Failed;
    r.note = recordPath(cell_folder).string() + " is damaged (" + e.what() + ")";
  }
  return r;
}

CellState cellState(const fs::path& out, const Cell& cell) {
  const fs::path folder = cellFolder(out, cell);
  const auto record = readCellRecord(folder);
  if (!record) return CellState::ToRun;
  const bool ended = record->status == CellStatus::Ok || record->status == CellStatus::Failed ||
                     record->status == CellStatus::Timeout;
  if (!ended) return CellState::ToRun;  // running (the sweep died), interrupted or never started
  if (record->arguments != cell.arguments) return CellState::Stale;
  const bool finished = record->status == CellStatus::Ok && record->exit_code == 0 &&
                        fs::exists(runFolder(folder) / "metrics.json");
  if (finished) return CellState::Finished;
  return record->status == CellStatus::Ok ? CellState::ToRun : CellState::Failed;  // ok without metrics: damaged
}

std::vector<std::string> logTail(const fs::path& log, std::size_t lines) {
  std::ifstream in(log, std::ios::binary);
  if (!in) return {};
  in.seekg(0, std::ios::end);
  const std::streamoff size = in.tellg();
  const std::streamoff start = std::max<std::streamoff>(0, size - 65536);
  in.seekg(start);
  std::stringstream text;
  text << in.rdbuf();
  std::vector<std::string> all;
  for (std::string line; std::getline(text, line);) all.push_back(line);
  if (start > 0 && !all.empty()) all.erase(all.begin());  // a partial first line
  if (all.size() > lines) all.erase(all.begin(), all.end() - long(lines));
  return all;
}

}  // namespace aom::sweep
