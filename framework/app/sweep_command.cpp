#include "sweep_command.hpp"

#include <fcntl.h>
#include <stdlib.h>
#include <sys/file.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <set>
#include <sstream>

#include <aom/errors.hpp>
#include <aom/version.hpp>

#include "aom/core/plugin_registry.hpp"
#include "aom/sweep/cell_record.hpp"
#include "aom/sweep/plan.hpp"
#include "aom/sweep/results.hpp"
#include "aom/sweep/revision.hpp"
#include "aom/sweep/runner.hpp"
#include "aom/sweep/sweep_file.hpp"
#include "commands.hpp"

namespace aom::app {
namespace fs = std::filesystem;

namespace {

void printProblems(const core::Problems& problems) {
  for (const auto& line : problems.formatted()) std::cerr << line << "\n";
  std::cerr << problems.size() << (problems.size() == 1 ? " problem" : " problems") << " found\n";
}

std::string commandText(const std::vector<std::string>& arguments) {
  std::string text = "aom";
  for (const auto& a : arguments)
    text += " " + (a.find_first_of(" '\"$\\*?[]{}()<>|&;") == std::string::npos ? a : sweep::shellQuote(a));
  return text;
}

/// The running aom, so that cells run the same build as the sweep.
std::string thisBinary() {
  std::error_code error;
  const fs::path self = fs::read_symlink("/proc/self/exe", error);
  if (error) throw Error("cannot find the running aom binary (/proc/self/exe): " + error.message());
  return self.string();
}

sweep::RunnerOptions runnerOptions(const fs::path& out, int jobs) {
  sweep::RunnerOptions options;
  options.out = out;
  options.aom_binary = thisBinary();
  options.jobs = jobs;
  options.console = &std::cerr;
  options.console_is_tty = ::isatty(STDERR_FILENO) == 1;
  options.git_revision = sweep::buildRevision();
  options.aom_version = AOM_VERSION_STRING;
  return options;
}

/// Cells record the revision aom was built from; say so when the tree has moved on since.
void warnWhenTheBuildIsBehind() {
  const std::string built = sweep::buildRevision(), now = sweep::sourceTreeRevision();
  if (std::getenv("AOM_GIT_REVISION") == nullptr && now != "unknown" && built != now)
    std::cerr << "aom sweep: warning: this aom was built at revision " << built << ", the source tree is at " << now
              << " now; the cells record " << built << " (rebuild to run the newer code)\n";
}

/// One sweep (local, or submitting to Slurm) per output folder at a time;
/// released when the process ends.
void lockOutput(const fs::path& out) {
  const fs::path path = out / ".sweep.lock";
  const int fd = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd < 0) throw Error("cannot open " + path.string() + ": check that the sweep folder is writable");
  if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
    std::ifstream in(path);
    std::string holder;
    std::getline(in, holder);
    throw Error("another aom sweep is running in " + out.string() + " (" + holder +
                "); wait for it, stop it, or give this one another --out");
  }
  const std::string holder = "pid " + std::to_string(::getpid());
  [[maybe_unused]] const int truncated = ::ftruncate(fd, 0);
  [[maybe_unused]] const auto written = ::write(fd, holder.data(), holder.size());
  // fd stays open (and locked) for the life of the process.
}

/// Four significant digits for the console; the CSVs keep every digit.
std::string brief(double value) {
  std::ostringstream out;
  out.precision(4);
  out << value;
  return out.str();
}

void printOutcome(const sweep::SweepPlan& plan, const sweep::Collected& c, const fs::path& out) {
  std::cout << "sweep " << plan.name << ": " << c.cells.size() << " cells: " << c.ok << " ok, " << c.failed << " failed, "
            << c.timed_out << " timed out, " << c.not_finished << " not finished\n"
            << "mean [95% bootstrap CI] over every object; paired difference with the baseline, Wilcoxon p:\n";
  for (const auto& warning : c.warnings) std::cout << "  warning: " << warning << "\n";
  for (const auto& metric : plan.metrics) {
    std::ostringstream line;
    line << "  " << metric << ":";
    for (const auto& row : c.summary)
      if (row.metric == metric && row.object == sweep::kAllObjects && row.n > 0)
        line << "  " << row.variant << " " << brief(row.mean) << " [" << brief(row.ci_low) << ", " << brief(row.ci_high)
             << "]";
    for (const auto& row : c.comparisons)
      if (row.metric == metric && row.object == sweep::kAllObjects && row.pairs > 0)
        line << "; " << row.variant << " − " << row.baseline << " " << brief(row.mean_difference) << " ["
             << brief(row.ci_low) << ", " << brief(row.ci_high) << "], p " << brief(row.wilcoxon.p_value) << " ("
             << row.pairs << " pairs)";
    std::cout << line.str() << "\n";
  }
  std::cout << "wrote " << (out / "results.csv").string() << ", summary.csv, comparison.csv, sweep_report.html\n";
}

int collectAndReport(const sweep::SweepPlan& plan, const fs::path& out) {
  const sweep::Collected collected = sweep::collectAndWrite(plan, out);
  printOutcome(plan, collected, out);
  return collected.ok == collected.cells.size() ? kExitOk : kExitFailure;
}

void printCells(const sweep::SweepPlan& plan, const fs::path& out) {
  std::map<sweep::CellState, std::size_t> counts;
  for (const auto& cell : plan.cells) {
    const sweep::CellState state = sweep::cellState(out, cell);
    ++counts[state];
    std::cout << cell.index << "  " << cell.id << "  [" << sweep::toString(state) << "]  " << commandText(cell.arguments)
              << " --out " << sweep::runFolder(sweep::cellFolder(out, cell)).string() << "\n";
  }
  std::set<std::uint64_t> seeds;
  int repeats = 1;
  for (const auto& cell : plan.cells) {
    seeds.insert(cell.seed);
    repeats = std::max(repeats, cell.repeat);
  }
  std::cout << plan.cells.size() << " cells (" << plan.variants.size() << " variants × " << plan.objects.size()
            << " objects × " << seeds.size() << " seeds × " << repeats << (repeats == 1 ? " repeat" : " repeats") << ") in "
            << out.string() << ": " << counts[sweep::CellState::Finished]
            << " finished, " << counts[sweep::CellState::Failed] << " failed (re-run with --retry-failed), "
            << counts[sweep::CellState::ToRun] + counts[sweep::CellState::Stale] << " to run";
  if (counts[sweep::CellState::Stale]) std::cout << " (" << counts[sweep::CellState::Stale] << " of them because the sweep file changed)";
  std::cout << "\n";
}

/// Writes the plan and a copy of the sweep file, so that --cell and --collect
/// see exactly what was planned.
void prepareOutput(const sweep::SweepPlan& plan, const fs::path& out) {
  if (fs::exists(out / "sweep.json")) {
    const sweep::SweepPlan earlier = sweep::readPlan(out);
    if (earlier.name != plan.name)
      throw Error(out.string() + " holds the sweep '" + earlier.name + "' (" + earlier.source + "), not '" + plan.name +
                  "'; give this one another --out");
  }
  fs::create_directories(out / "cells");
  sweep::writePlan(out, plan);
  std::ifstream in(plan.source);
  std::stringstream text;
  text << in.rdbuf();
  sweep::writeFileAtomically(out / "sweep.yaml", text.str());
}

int runSlurm(const SweepOptions& options, const sweep::SweepPlan& plan, const fs::path& out) {
  const auto cells = sweep::cellsToRun(plan, out, options.retry_failed);
  if (cells.empty()) {
    std::cout << "nothing to submit: every cell of " << out.string() << " is finished"
              << " (failed ones re-run with --retry-failed)\n";
    return collectAndReport(plan, out);
  }
  sweep::SlurmJob job{fs::absolute(out).lexically_normal(), thisBinary(), {}};
  for (const auto& path : options.plugin_paths) job.plugin_paths.push_back(fs::absolute(path).lexically_normal().string());
  const fs::path script = sweep::writeSlurmScript(plan, cells, job, options.slurm_options);
  if (options.emit_only) {
    std::cout << "wrote " << script.string() << " (" << cells.size() << " array tasks); submit it with: sbatch "
              << script.string() << "\nwhen the tasks are done: aom sweep --collect " << out.string() << "\n";
    return kExitOk;
  }
  const std::string id = sweep::submitSlurmScript(script);
  std::ofstream(out / "slurm" / "submitted.txt", std::ios::app)
      << "job " << id << ": " << cells.size() << " tasks, " << script.string() << "\n";
  std::cout << "submitted Slurm job " << id << ": " << cells.size() << " array tasks (" << script.string()
            << "); task logs in " << (out / "slurm" / "logs").string() << "\nwhen they are done: aom sweep --collect "
            << out.string() << "\n";
  return kExitOk;
}

/// An array task: run cell K of the plan written at submission.
int runOneCell(const SweepOptions& options, const sweep::SweepSpec& spec) {
  const sweep::SweepPlan current = sweep::planSweep(spec, options.plugin_paths);
  const fs::path out = options.out.empty() ? sweep::defaultOutputFolder(current) : fs::path(options.out);
  const sweep::SweepPlan plan = sweep::readPlan(out);
  if (options.cell < 0 || std::size_t(options.cell) >= plan.cells.size()) {
    std::cerr << "aom sweep: --cell " << options.cell << ": the plan in " << out.string() << " has cells 0 to "
              << plan.cells.size() << " - 1\n";
    return kExitInvalid;
  }
  const sweep::Cell& cell = plan.cells[std::size_t(options.cell)];
  const sweep::Cell* now = current.find(cell.id);
  if (now == nullptr || now->arguments != cell.arguments)
    throw Error(spec.source + " changed since " + (out / "sweep.json").string() + " was written (cell " + cell.id +
                " differs); submit again with aom sweep " + spec.source + " --slurm");
  if (sweep::cellState(out, cell) == sweep::CellState::Finished) {  // e.g. a requeued task
    std::cout << "cell " << cell.id << " has finished already; nothing to do\n";
    return kExitOk;
  }
  const sweep::RunReport report = sweep::runCells(plan, {&cell}, runnerOptions(out, 1));
  if (report.stop_signal != 0) return 128 + report.stop_signal;
  return report.ok == 1 ? kExitOk : kExitFailure;
}

int runLocal(const SweepOptions& options, const sweep::SweepPlan& plan, const fs::path& out) {
  const auto cells = sweep::cellsToRun(plan, out, options.retry_failed);
  const sweep::RunReport report = sweep::runCells(plan, cells, runnerOptions(out, options.jobs));
  const int code = collectAndReport(plan, out);
  if (report.stop_signal != 0) {
    const std::size_t left = report.interrupted + (cells.size() - report.started);
    std::cerr << "aom sweep: stopped; run the same command again to finish the " << left << " cells left\n";
    return 128 + report.stop_signal;
  }
  return code;
}

}  // namespace

SweepCommand::SweepCommand(CLI::App& app) {
  command_ = app.add_subcommand("sweep", "run a sweep: variants x objects x seeds, each cell its own aom run; statistics");
  auto& c = *command_;
  c.add_option("sweep", options_.sweep_file, "sweep file (YAML; see configs/sweeps/)");
  c.add_option("--out", options_.out, "sweep folder (default: runs/sweeps/NAME; the same folder resumes)");
  jobs_ = c.add_option("-j,--jobs", options_.jobs, "cells run at the same time (with --slurm: the array's throttle)")
              ->check(CLI::Range(1, 4096));
  c.add_flag("--retry-failed", options_.retry_failed, "also run cells that failed or timed out before");
  c.add_flag("--dry-run", options_.dry_run, "print the cells and their state; run nothing");
  c.add_flag("--slurm", options_.slurm, "write a Slurm job-array script (one task per cell to run) and submit it");
  c.add_option("--partition", options_.slurm_options.partition, "with --slurm: the partition");
  c.add_option("--time", options_.slurm_options.time, "with --slurm: time limit per task (default: from time_limit)");
  c.add_option("--mem", options_.slurm_options.mem, "with --slurm: memory per task, e.g. 8G");
  c.add_option("--sbatch-option", options_.slurm_options.extra, "with --slurm: another #SBATCH line, e.g. --account=x")
      ->allow_extra_args(false);
  c.add_flag("--emit-only", options_.emit_only, "with --slurm: write the script, do not submit it");
  c.add_option("--cell", options_.cell, "run only cell K of the plan in --out (what a Slurm array task runs)");
  c.add_option("--collect", options_.collect, "aggregate the sweep folder DIR: results.csv, summary.csv, ...");
  c.add_option("--plugin-path", options_.plugin_paths, "also search this folder for plugins (repeatable; passed to cells)")
      ->allow_extra_args(false);
}

int SweepCommand::run() const {
  SweepOptions o = options_;
  if (o.slurm && jobs_->count() > 0) o.slurm_options.max_parallel = o.jobs;
  if (!o.collect.empty()) {
    if (!o.sweep_file.empty() || o.slurm || o.cell >= 0 || o.dry_run) {
      std::cerr << "aom sweep: --collect DIR reads the plan in DIR; it takes no sweep file, --slurm, --cell or --dry-run\n";
      return kExitInvalid;
    }
    if (!fs::exists(fs::path(o.collect) / "sweep.json")) {
      std::cerr << "aom sweep --collect: " << o.collect << " holds no sweep.json: is it the folder of an aom sweep?\n";
      return kExitInvalid;
    }
    return collectAndReport(sweep::readPlan(o.collect), o.collect);
  }
  if (o.sweep_file.empty()) {
    std::cerr << "aom sweep: a sweep file is required (or --collect DIR); see configs/sweeps/\n";
    return kExitInvalid;
  }
  if (o.cell >= 0 && (o.slurm || o.dry_run)) {
    std::cerr << "aom sweep: --cell runs one cell; it does not combine with --slurm or --dry-run\n";
    return kExitInvalid;
  }
  core::Problems problems;
  const sweep::SweepSpec spec = sweep::loadSweepFile(o.sweep_file, problems);
  if (!problems.empty()) {
    printProblems(problems);
    return kExitInvalid;
  }
  if (o.cell >= 0) return runOneCell(o, spec);

  core::PluginRegistry registry;
  sweep::validateCellConfigs(spec, o.plugin_paths, registry, problems);
  if (!problems.empty()) {
    printProblems(problems);
    return kExitInvalid;
  }
  const sweep::SweepPlan plan = sweep::planSweep(spec, o.plugin_paths);
  const fs::path out = o.out.empty() ? sweep::defaultOutputFolder(plan) : fs::path(o.out);
  if (o.dry_run) {
    printCells(plan, out);
    return kExitOk;
  }
  fs::create_directories(out);
  lockOutput(out);  // before anything in the folder changes
  warnWhenTheBuildIsBehind();
  prepareOutput(plan, out);
  return o.slurm ? runSlurm(o, plan, out) : runLocal(o, plan, out);
}

}  // namespace aom::app
