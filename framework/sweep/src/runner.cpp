#include "aom/sweep/runner.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <optional>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstring>
#include <ctime>
#include <deque>
#include <fstream>
#include <iostream>
#include <sstream>
#include <thread>

#include <aom/errors.hpp>

namespace aom::sweep {
namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

namespace {

volatile std::sig_atomic_t g_stop_signal = 0;
volatile std::sig_atomic_t g_stop_count = 0;

extern "C" void onStopSignal(int signal) {
  g_stop_signal = signal;
  g_stop_count = g_stop_count + 1;
}

/// Installs the stop handlers for the runner's lifetime and restores the old ones.
class StopSignals {
 public:
  StopSignals() {
    g_stop_signal = 0;
    g_stop_count = 0;
    struct sigaction action {};
    action.sa_handler = onStopSignal;
    sigemptyset(&action.sa_mask);
    for (std::size_t i = 0; i < kSignals.size(); ++i) sigaction(kSignals[i], &action, &previous_[i]);
  }
  ~StopSignals() {
    for (std::size_t i = 0; i < kSignals.size(); ++i) sigaction(kSignals[i], &previous_[i], nullptr);
  }
  StopSignals(const StopSignals&) = delete;
  StopSignals& operator=(const StopSignals&) = delete;

 private:
  static constexpr std::array<int, 3> kSignals{SIGINT, SIGTERM, SIGHUP};
  std::array<struct sigaction, 3> previous_{};
};

std::string signalName(int signal) {
  const char* abbreviation = sigabbrev_np(signal);
  return abbreviation ? std::string("SIG") + abbreviation : "signal " + std::to_string(signal);
}

std::string localTime() {
  const std::time_t now = std::time(nullptr);
  std::tm local{};
  localtime_r(&now, &local);
  char text[40];
  std::strftime(text, sizeof text, "%Y-%m-%dT%H:%M:%S%z", &local);
  return text;
}

std::string hostName() {
  char name[256] = {};
  ::gethostname(name, sizeof name - 1);
  return name;
}

std::string slurmTask() {
  const char* job = std::getenv("SLURM_ARRAY_JOB_ID");
  const char* task = std::getenv("SLURM_ARRAY_TASK_ID");
  return job && task ? std::string(job) + "_" + task : "";
}

/// Moves an earlier attempt (record, log, run folder) to previous/attempt-N
/// so that nothing of it is lost; returns the number of the next attempt.
int archivePreviousAttempt(const fs::path& folder) {
  const auto record = readCellRecord(folder);
  const bool any = record || fs::exists(logPath(folder)) || fs::exists(runFolder(folder));
  if (!any) return 1;
  int attempt = record ? record->attempt : 1;
  fs::path target = folder / "previous" / ("attempt-" + std::to_string(attempt));
  while (fs::exists(target)) target = folder / "previous" / ("attempt-" + std::to_string(++attempt));
  fs::create_directories(target);
  for (const fs::path& item : {recordPath(folder), logPath(folder), runFolder(folder)})
    if (fs::exists(item)) fs::rename(item, target / item.filename());
  return attempt + 1;
}

/// One running `aom run` process in its own process group.
struct RunningCell {
  const Cell* cell = nullptr;
  fs::path folder;
  CellRecord record;
  pid_t pid = 0;
  Clock::time_point start;
  std::optional<Clock::time_point> terminated_at;  ///< SIGTERM sent
  bool timed_out = false;
  bool interrupted = false;
  bool killed = false;
};

std::vector<std::string> fullCommand(const std::string& binary, const Cell& cell, const fs::path& run) {
  std::vector<std::string> command{binary};
  command.insert(command.end(), cell.arguments.begin(), cell.arguments.end());
  command.push_back("--out");
  command.push_back(run.string());
  return command;
}

/// After fork: only async-signal-safe calls until exec.
[[noreturn]] void execChild(const std::vector<char*>& argv, const char* log, const char* workdir, pid_t parent) {
  ::prctl(PR_SET_PDEATHSIG, SIGKILL);  // the cell dies with the sweep, even a SIGKILLed one
  if (::getppid() != parent) ::_exit(127);
  ::setpgid(0, 0);
  struct sigaction action {};
  action.sa_handler = SIG_DFL;
  for (const int s : {SIGINT, SIGTERM, SIGHUP, SIGPIPE}) ::sigaction(s, &action, nullptr);
  sigset_t none;
  sigemptyset(&none);
  ::sigprocmask(SIG_SETMASK, &none, nullptr);
  const int in = ::open("/dev/null", O_RDONLY);
  const int out = ::open(log, O_WRONLY | O_CREAT | O_TRUNC, 0644);
  if (in < 0 || out < 0) ::_exit(126);
  ::dup2(in, 0);
  ::dup2(out, 1);
  ::dup2(out, 2);
  if (::chdir(workdir) != 0) {
    const char message[] = "aom sweep: cannot enter the sweep's working folder\n";
    [[maybe_unused]] auto ignored = ::write(2, message, sizeof message - 1);
    ::_exit(126);
  }
  ::execv(argv[0], argv.data());
  const char message[] = "aom sweep: cannot execute the aom binary\n";
  [[maybe_unused]] auto ignored = ::write(2, message, sizeof message - 1);
  ::_exit(127);
}

/// Prints events and the status line (done / running / failed / left, ETA);
/// every line also goes to OUT/sweep.log with a time stamp.
class Progress {
 public:
  /// `durations`: wall times of cells that ran before, for the first ETA.
  Progress(const RunnerOptions& options, std::size_t total, std::size_t done, std::size_t failed,
           std::vector<double> durations)
      : options_(options), total_(total), done_(done), failed_(failed), start_(Clock::now()),
        durations_(std::move(durations)) {
    log_.open(options.out / "sweep.log", std::ios::app);
  }
  ~Progress() {
    if (options_.console && options_.console_is_tty && drawn_) *options_.console << "\n";
  }

  /// `with_status`: the status line follows (after a cell ended; a log
  /// would otherwise repeat it after every start too).
  void event(const std::string& line, bool with_status = true) {
    log_ << localTime() << " " << line << "\n" << std::flush;
    if (!options_.console) return;
    if (options_.console_is_tty) *options_.console << "\r\33[K";
    *options_.console << line << "\n";
    if (with_status || options_.console_is_tty) draw(true);
  }
  void cellEnded(bool ok, double wall_s) {
    (ok ? done_ : failed_) += 1;
    durations_.push_back(wall_s);
  }
  void setRunning(const std::vector<RunningCell>& running) {
    running_elapsed_.clear();
    for (const auto& r : running) running_elapsed_.push_back(std::chrono::duration<double>(Clock::now() - r.start).count());
  }
  void tick() { draw(false); }
  std::string statusLine() const {
    const std::size_t running = running_elapsed_.size();
    const std::size_t left = total_ - std::min(total_, done_ + failed_ + running);
    std::ostringstream line;
    line << "[" << done_ + failed_ << "/" << total_ << "] " << done_ << " done · " << running << " running · " << failed_
         << " failed · " << left << " left · " << formatDuration(elapsed()) << " elapsed · ETA " << eta(left);
    return line.str();
  }

 private:
  double elapsed() const { return std::chrono::duration<double>(Clock::now() - start_).count(); }
  std::string eta(std::size_t left) const {
    if (left + running_elapsed_.size() == 0) return "0s";
    if (durations_.empty()) return "after the first cell";
    double mean = 0;
    for (const double d : durations_) mean += d;
    mean /= double(durations_.size());
    double work = double(left) * mean;
    for (const double e : running_elapsed_) work += std::max(0.0, mean - e);
    return formatDuration(work / std::max(1, options_.jobs));
  }
  void draw(bool after_event) {
    if (!options_.console) return;
    const double now = elapsed();
    if (options_.console_is_tty) {
      if (!after_event && now - last_draw_ < 1.0) return;
      *options_.console << "\r\33[K" << statusLine() << std::flush;
      drawn_ = true;
    } else {
      // A log, not a terminal: after each event, else every five minutes.
      if (!after_event && now - last_draw_ < 300) return;
      *options_.console << statusLine() << "\n" << std::flush;
    }
    last_draw_ = now;
  }

  const RunnerOptions& options_;
  std::size_t total_, done_, failed_;
  Clock::time_point start_;
  std::vector<double> durations_;
  std::vector<double> running_elapsed_;
  std::ofstream log_;
  double last_draw_ = -1e9;
  bool drawn_ = false;
};

class CellRunner {
 public:
  CellRunner(const SweepPlan& plan, const RunnerOptions& options, Progress& progress)
      : plan_(plan), options_(options), progress_(progress) {}

  RunReport run(std::deque<const Cell*> queue) {
    StopSignals signals;
    while (!running_.empty() || (!queue.empty() && g_stop_signal == 0)) {
      if (g_stop_signal != 0) stopAll();
      while (g_stop_signal == 0 && !queue.empty() && int(running_.size()) < std::max(1, options_.jobs)) {
        start(*queue.front());
        queue.pop_front();
      }
      reap();
      enforceLimits();
      progress_.setRunning(running_);
      progress_.tick();
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
    report_.stop_signal = g_stop_signal;
    if (report_.stop_signal != 0)
      progress_.event("stopped by " + signalName(report_.stop_signal) + ": " + std::to_string(queue.size()) +
                      " cells not started; running cells were stopped and run again next time");
    return report_;
  }

 private:
  void start(const Cell& cell) {
    RunningCell r;
    r.cell = &cell;
    r.folder = cellFolder(options_.out, cell);
    fs::create_directories(r.folder);
    const int attempt = archivePreviousAttempt(r.folder);
    r.record = newRecord(cell, r.folder, attempt);
    std::vector<char*> argv;
    for (auto& a : r.record.command) argv.push_back(a.data());
    argv.push_back(nullptr);
    const std::string log = logPath(r.folder).string();
    const pid_t parent = ::getpid();
    r.start = Clock::now();
    const pid_t pid = ::fork();
    if (pid < 0) throw Error(std::string("cannot start a process for cell ") + cell.id + ": " + std::strerror(errno));
    if (pid == 0) execChild(argv, log.c_str(), plan_.workdir.c_str(), parent);
    ::setpgid(pid, pid);  // also here: whichever runs first
    r.pid = pid;
    r.record.pid = pid;
    writeCellRecord(r.folder, r.record);
    ++report_.started;
    running_.push_back(std::move(r));
    progress_.setRunning(running_);
    progress_.event("start   " + cell.id + " (pid " + std::to_string(pid) + ")", false);
  }

  CellRecord newRecord(const Cell& cell, const fs::path& folder, int attempt) const {
    CellRecord record;
    record.id = cell.id;
    record.index = cell.index;
    record.status = CellStatus::Running;
    record.started = localTime();
    record.arguments = cell.arguments;
    record.command = fullCommand(options_.aom_binary, cell, fs::absolute(runFolder(folder)));
    record.workdir = plan_.workdir;
    record.git_revision = options_.git_revision;
    record.aom_version = options_.aom_version;
    record.host = hostName();
    record.seed = cell.seed;
    record.attempt = attempt;
    record.slurm_task = slurmTask();
    return record;
  }

  void reap() {
    for (auto it = running_.begin(); it != running_.end();) {
      int status = 0;
      const pid_t done = ::waitpid(it->pid, &status, WNOHANG);
      if (done == 0 || (done < 0 && errno == EINTR)) {
        ++it;
        continue;
      }
      RunningCell ended = std::move(*it);
      it = running_.erase(it);
      progress_.setRunning(running_);
      finish(ended, status);
    }
  }

  void signalGroup(RunningCell& r, int signal) { ::kill(-r.pid, signal); }

  void enforceLimits() {
    const auto now = Clock::now();
    for (auto& r : running_) {
      const double elapsed = std::chrono::duration<double>(now - r.start).count();
      if (plan_.time_limit_s > 0 && !r.terminated_at && elapsed > plan_.time_limit_s) {
        r.timed_out = true;
        r.terminated_at = now;
        signalGroup(r, SIGTERM);
      }
      const bool hurry = g_stop_count > 1;  // a second Ctrl-C: no grace
      if (r.terminated_at && !r.killed &&
          (hurry || std::chrono::duration<double>(now - *r.terminated_at).count() > options_.kill_grace_s)) {
        r.killed = true;
        signalGroup(r, SIGKILL);
      }
    }
  }

  void stopAll() {
    for (auto& r : running_)
      if (!r.terminated_at) {
        r.interrupted = true;
        r.terminated_at = Clock::now();
        signalGroup(r, SIGTERM);
      }
  }

  void finish(RunningCell& r, int status) {
    CellRecord& record = r.record;
    record.wall_s = std::chrono::duration<double>(Clock::now() - r.start).count();
    record.finished = localTime();
    if (WIFEXITED(status)) record.exit_code = WEXITSTATUS(status);
    if (WIFSIGNALED(status)) record.signal = signalName(WTERMSIG(status));
    const bool has_metrics = fs::exists(runFolder(r.folder) / "metrics.json");
    if (r.interrupted) {
      record.status = CellStatus::Interrupted;
      record.note = "stopped when the sweep was stopped; runs again next time";
    } else if (r.timed_out) {
      record.status = CellStatus::Timeout;
      record.note = "exceeded the time limit of " + formatDuration(plan_.time_limit_s) + "; stopped";
    } else if (record.exit_code == 0 && has_metrics) {
      record.status = CellStatus::Ok;
    } else {
      record.status = CellStatus::Failed;
      if (record.exit_code == 0) record.note = "exited 0 but wrote no metrics.json";
    }
    if (record.status != CellStatus::Ok) record.log_tail = logTail(logPath(r.folder));
    writeCellRecord(r.folder, record);
    count(record.status);
    if (record.status != CellStatus::Interrupted)
      progress_.cellEnded(record.status == CellStatus::Ok, record.wall_s);
    progress_.event(describeEnd(r));
  }

  void count(CellStatus status) {
    switch (status) {
      case CellStatus::Ok: ++report_.ok; break;
      case CellStatus::Timeout: ++report_.timed_out; break;
      case CellStatus::Interrupted: ++report_.interrupted; break;
      default: ++report_.failed; break;
    }
  }

  std::string describeEnd(const RunningCell& r) const {
    const CellRecord& record = r.record;
    std::ostringstream line;
    const char* word = record.status == CellStatus::Ok        ? "ok     "
                       : record.status == CellStatus::Timeout ? "TIMEOUT"
                       : record.status == CellStatus::Interrupted ? "stopped"
                                                                  : "FAILED ";
    line << word << " " << r.cell->id << " after " << formatDuration(record.wall_s);
    if (record.status == CellStatus::Ok) return line.str();
    if (!record.signal.empty()) line << ", killed by " << record.signal;
    else line << ", exit " << record.exit_code;
    if (!record.note.empty()) line << " (" << record.note << ")";
    if (!record.log_tail.empty()) line << ": " << record.log_tail.back();
    line << "\n        log: " << logPath(r.folder).string();
    return line.str();
  }

  const SweepPlan& plan_;
  const RunnerOptions& options_;
  Progress& progress_;
  std::vector<RunningCell> running_;
  RunReport report_;
};

}  // namespace

std::string formatDuration(double seconds) {
  if (!std::isfinite(seconds) || seconds < 0) return "?";
  if (seconds < 10) {
    std::ostringstream out;
    out.precision(1);
    out << std::fixed << seconds << "s";
    return out.str();
  }
  const long s = std::lround(seconds);
  char text[32];
  if (s < 60) std::snprintf(text, sizeof text, "%lds", s);
  else if (s < 3600) std::snprintf(text, sizeof text, "%ldm%02lds", s / 60, s % 60);
  else std::snprintf(text, sizeof text, "%ldh%02ldm", s / 3600, (s % 3600) / 60);
  return text;
}

std::vector<const Cell*> cellsToRun(const SweepPlan& plan, const fs::path& out, bool retry_failed) {
  std::vector<const Cell*> cells;
  for (const auto& cell : plan.cells) {
    const CellState state = cellState(out, cell);
    if (state == CellState::ToRun || state == CellState::Stale || (retry_failed && state == CellState::Failed))
      cells.push_back(&cell);
  }
  return cells;
}

RunReport runCells(const SweepPlan& plan, const std::vector<const Cell*>& cells, const RunnerOptions& options) {
  fs::create_directories(options.out / "cells");
  std::size_t done = 0, failed = 0;
  std::vector<double> durations;
  for (const auto& cell : plan.cells) {
    if (std::find(cells.begin(), cells.end(), &cell) != cells.end()) continue;
    const CellState state = cellState(options.out, cell);
    if (state == CellState::Finished) ++done;
    if (state == CellState::Failed) ++failed;
    if (state == CellState::Finished || state == CellState::Failed) durations.push_back(readCellRecord(cellFolder(options.out, cell))->wall_s);
  }
  Progress progress(options, plan.cells.size(), done, failed, std::move(durations));
  progress.event("sweep " + plan.name + ": " + std::to_string(plan.cells.size()) + " cells, " + std::to_string(done) +
                 " finished before, " + std::to_string(failed) + " failed before" + ", " + std::to_string(cells.size()) +
                 " to run, " + std::to_string(std::max(1, options.jobs)) + " at a time");
  CellRunner runner(plan, options, progress);
  return runner.run(std::deque<const Cell*>(cells.begin(), cells.end()));
}

}  // namespace aom::sweep
