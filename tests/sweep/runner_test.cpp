// The local runner with a stand-in for `aom run` (fake_aom.sh) whose cells
// succeed, fail, crash, hang or write nothing on purpose: each ending is
// recorded and never stops the others; re-running starts only what is not
// finished; a stopped or killed sweep takes its cells with it.
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <sstream>
#include <thread>

#include <gtest/gtest.h>

#include "aom/sweep/runner.hpp"
#include "test_support.hpp"

namespace aom::sweep {
namespace {
namespace fs = std::filesystem;

const std::string kFakeAom = std::string(AOM_SOURCE_DIR) + "/tests/sweep/fake_aom.sh";

SweepPlan planOf(const std::vector<std::string>& modes, double time_limit_s = 0) {
  SweepPlan plan;
  plan.name = "fake";
  plan.workdir = AOM_SOURCE_DIR;
  plan.variants = {"fake"};
  plan.objects = {"none"};
  plan.time_limit_s = time_limit_s;
  for (std::size_t i = 0; i < modes.size(); ++i) {
    Cell c;
    c.index = i;
    c.id = modes[i] + "__none__s" + std::to_string(i + 1);
    c.variant = modes[i];
    c.object = "none";
    c.seed = i + 1;
    c.arguments = {"run", "fake.yaml", "--seed", std::to_string(i + 1), "--set", "fake.mode=" + modes[i]};
    plan.cells.push_back(c);
  }
  return plan;
}

RunnerOptions optionsFor(const fs::path& out, int jobs, std::ostream* console = nullptr) {
  RunnerOptions options;
  options.out = out;
  options.aom_binary = kFakeAom;
  options.jobs = jobs;
  options.console = console;
  options.git_revision = "test-revision";
  options.kill_grace_s = 1;
  return options;
}

std::vector<const Cell*> all(const SweepPlan& plan) {
  std::vector<const Cell*> cells;
  for (const auto& c : plan.cells) cells.push_back(&c);
  return cells;
}

CellRecord recordOf(const fs::path& out, const Cell& cell) { return *readCellRecord(cellFolder(out, cell)); }

/// Gone, or a zombie waiting for a parent that no longer exists to reap it.
bool processGone(int pid) {
  if (::kill(pid, 0) != 0 && errno == ESRCH) return true;
  const std::string stat = test::readFile("/proc/" + std::to_string(pid) + "/stat");
  const auto paren = stat.rfind(')');
  return paren != std::string::npos && paren + 2 < stat.size() && stat[paren + 2] == 'Z';
}

TEST(SweepRunner, RecordsEveryEndingAndRunsTheOtherCells) {
  test::TempFolder out("sweep_runner_endings");
  const SweepPlan plan = planOf({"ok", "fail", "segv", "hang", "no_metrics", "ok"}, 1.5);
  std::ostringstream console;
  const auto start = std::chrono::steady_clock::now();
  const RunReport report = runCells(plan, all(plan), optionsFor(out.path(), 3, &console));
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), 10.0);
  EXPECT_EQ(report.started, 6u);
  EXPECT_EQ(report.ok, 2u);
  EXPECT_EQ(report.failed, 3u);
  EXPECT_EQ(report.timed_out, 1u);

  const CellRecord ok = recordOf(out.path(), plan.cells[0]);
  EXPECT_EQ(ok.status, CellStatus::Ok);
  EXPECT_EQ(ok.exit_code, 0);
  EXPECT_EQ(ok.git_revision, "test-revision");
  EXPECT_EQ(ok.seed, 1u);
  EXPECT_EQ(ok.arguments, plan.cells[0].arguments);
  EXPECT_EQ(ok.command.front(), kFakeAom);
  EXPECT_EQ(ok.command.back(), fs::absolute(runFolder(cellFolder(out.path(), plan.cells[0]))).string());
  EXPECT_GT(ok.wall_s, 0);
  EXPECT_EQ(cellState(out.path(), plan.cells[0]), CellState::Finished);

  const CellRecord fail = recordOf(out.path(), plan.cells[1]);
  EXPECT_EQ(fail.status, CellStatus::Failed);
  EXPECT_EQ(fail.exit_code, 3);
  ASSERT_FALSE(fail.log_tail.empty());
  EXPECT_EQ(fail.log_tail.back(), "fake aom: the run failed on purpose");

  const CellRecord segv = recordOf(out.path(), plan.cells[2]);
  EXPECT_EQ(segv.status, CellStatus::Failed);
  EXPECT_EQ(segv.signal, "SIGSEGV");
  EXPECT_EQ(segv.exit_code, -1);

  const CellRecord hang = recordOf(out.path(), plan.cells[3]);
  EXPECT_EQ(hang.status, CellStatus::Timeout);
  EXPECT_NE(hang.note.find("time limit"), std::string::npos) << hang.note;
  EXPECT_LT(hang.wall_s, 5.0);

  const CellRecord nothing = recordOf(out.path(), plan.cells[4]);
  EXPECT_EQ(nothing.status, CellStatus::Failed);
  EXPECT_EQ(nothing.exit_code, 0);
  EXPECT_EQ(nothing.note, "exited 0 but wrote no metrics.json");

  const std::string text = console.str();
  for (const char* word : {"done", "running", "failed", "left", "ETA", "FAILED  segv__none__s3", "TIMEOUT hang__none__s4"})
    EXPECT_NE(text.find(word), std::string::npos) << word << " in\n" << text;
  EXPECT_NE(test::readFile(out.path() / "sweep.log").find("killed by SIGSEGV"), std::string::npos);
}

TEST(SweepRunner, ReRunningStartsOnlyUnfinishedCellsAndFailedOnesOnRequest) {
  test::TempFolder out("sweep_runner_rerun");
  const SweepPlan plan = planOf({"ok", "fail", "ok"});
  runCells(plan, all(plan), optionsFor(out.path(), 2));
  EXPECT_TRUE(cellsToRun(plan, out.path(), false).empty());
  const auto retry = cellsToRun(plan, out.path(), true);
  ASSERT_EQ(retry.size(), 1u);
  EXPECT_EQ(retry[0]->id, "fail__none__s2");

  runCells(plan, retry, optionsFor(out.path(), 2));
  const fs::path folder = cellFolder(out.path(), plan.cells[1]);
  EXPECT_EQ(recordOf(out.path(), plan.cells[1]).attempt, 2);
  EXPECT_TRUE(fs::exists(folder / "previous" / "attempt-1" / "cell.json"));  // nothing of the first attempt is lost
  EXPECT_TRUE(fs::exists(folder / "previous" / "attempt-1" / "cell.log"));

  // A planned cell whose arguments changed (the sweep file was edited) runs again.
  SweepPlan edited = plan;
  edited.cells[2].arguments.push_back("--set");
  edited.cells[2].arguments.push_back("pipeline.max_loops=1");
  EXPECT_EQ(cellState(out.path(), edited.cells[2]), CellState::Stale);
  const auto stale = cellsToRun(edited, out.path(), false);
  ASSERT_EQ(stale.size(), 1u);
  EXPECT_EQ(stale[0]->id, "ok__none__s3");
}

TEST(SweepRunner, AStopSignalStopsRunningCellsWhichRunAgainNextTime) {
  test::TempFolder out("sweep_runner_stop");
  const SweepPlan plan = planOf({"slow", "slow", "slow", "slow"});
  std::thread stopper([] {
    std::this_thread::sleep_for(std::chrono::milliseconds(800));
    ::kill(::getpid(), SIGTERM);
  });
  const RunReport report = runCells(plan, all(plan), optionsFor(out.path(), 2));
  stopper.join();
  EXPECT_EQ(report.stop_signal, SIGTERM);
  EXPECT_EQ(report.started, 2u);
  EXPECT_EQ(report.interrupted, 2u);
  for (std::size_t i = 0; i < 2; ++i) {
    const CellRecord record = recordOf(out.path(), plan.cells[i]);
    EXPECT_EQ(record.status, CellStatus::Interrupted);
    EXPECT_TRUE(processGone(record.pid));
  }
  EXPECT_EQ(cellsToRun(plan, out.path(), false).size(), 4u);
}

TEST(SweepRunner, AKilledSweepTakesItsCellsWithItAndTheyRunAgain) {
  test::TempFolder out("sweep_runner_killed");
  const SweepPlan plan = planOf({"hang", "hang"});
  const pid_t sweep = ::fork();
  ASSERT_GE(sweep, 0);
  if (sweep == 0) {
    runCells(plan, all(plan), optionsFor(out.path(), 2));
    ::_exit(0);
  }
  int cell_pid = 0;
  for (int i = 0; i < 100 && cell_pid == 0; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    if (const auto record = readCellRecord(cellFolder(out.path(), plan.cells[0]))) cell_pid = record->pid;
  }
  ASSERT_NE(cell_pid, 0) << "the sweep did not start its first cell";
  ::kill(sweep, SIGKILL);
  ::waitpid(sweep, nullptr, 0);
  bool gone = false;
  for (int i = 0; i < 40 && !gone; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    gone = processGone(cell_pid);
  }
  EXPECT_TRUE(gone) << "cell process " << cell_pid << " outlived its sweep";
  EXPECT_EQ(recordOf(out.path(), plan.cells[0]).status, CellStatus::Running);  // as it was left
  EXPECT_EQ(cellState(out.path(), plan.cells[0]), CellState::ToRun);
}

TEST(SweepRunner, DurationsReadWell) {
  EXPECT_EQ(formatDuration(2.345), "2.3s");
  EXPECT_EQ(formatDuration(59.6), "1m00s");
  EXPECT_EQ(formatDuration(125), "2m05s");
  EXPECT_EQ(formatDuration(7260), "2h01m");
}

}  // namespace
}  // namespace aom::sweep
