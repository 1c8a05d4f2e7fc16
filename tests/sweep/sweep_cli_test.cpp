// `aom sweep` end to end on tiny real runs (tests/sweep/sweeps/tiny.yaml,
// about 3 s a cell): it runs, resumes without re-running finished cells,
// survives being killed half way, records a crashing cell while the others
// finish, and gives the same numbers twice (timings aside).
#include <fcntl.h>
#include <signal.h>
#include <sys/file.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <thread>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "aom/sweep/cell_record.hpp"
#include "aom/sweep/revision.hpp"
#include "sweep_test_support.hpp"

namespace aom::test {
namespace {
namespace fs = std::filesystem;

const std::string kTiny = "tests/sweep/sweeps/tiny.yaml";
const std::string kCrash = "tests/sweep/sweeps/crash.yaml";
const std::vector<std::string> kTinyCells{"virtual_mate__milk_box_blue__s1", "virtual_mate__milk_box_blue__s2",
                                          "chained__milk_box_blue__s1", "chained__milk_box_blue__s2"};

std::size_t count(const std::string& text, const std::string& word) {
  std::size_t n = 0;
  for (std::size_t at = text.find(word); at != std::string::npos; at = text.find(word, at + 1)) ++n;
  return n;
}

std::optional<sweep::CellRecord> record(const fs::path& out, const std::string& id) {
  return sweep::readCellRecord(out / "cells" / id);
}

bool processGone(int pid) {
  if (::kill(pid, 0) != 0 && errno == ESRCH) return true;
  const std::string stat = readFile("/proc/" + std::to_string(pid) + "/stat");
  const auto paren = stat.rfind(')');
  return paren != std::string::npos && paren + 2 < stat.size() && stat[paren + 2] == 'Z';
}

/// `aom ARGS...` in the background from the source folder, output to files.
pid_t startAom(const std::vector<std::string>& arguments, const fs::path& log) {
  const pid_t pid = ::fork();
  if (pid != 0) return pid;
  ::chdir(AOM_SOURCE_DIR);
  ::unsetenv("AOM_PLUGIN_PATH");
  const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  ::dup2(fd, 1);
  ::dup2(fd, 2);
  std::vector<std::string> copy{AOM_BINARY};
  copy.insert(copy.end(), arguments.begin(), arguments.end());
  std::vector<char*> argv;
  for (auto& a : copy) argv.push_back(a.data());
  argv.push_back(nullptr);
  ::execv(argv[0], argv.data());
  ::_exit(127);
}

TEST(SweepCli, DryRunPrintsEveryCellAndRunsNothing) {
  TempFolder folder("sweep_cli_dry");
  const fs::path out = folder.path() / "out";
  const auto result = runAom("sweep " + kTiny + " --dry-run --out " + out.string());
  EXPECT_EQ(result.exit_code, 0) << result.err;
  EXPECT_EQ(count(result.out, "[to run]  aom run configs/default.yaml --seed "), 4u) << result.out;
  for (const auto& id : kTinyCells) EXPECT_NE(result.out.find(id), std::string::npos) << id;
  EXPECT_NE(result.out.find("4 cells"), std::string::npos);
  EXPECT_FALSE(fs::exists(out));
}

TEST(SweepCli, UsageErrorsExitTwo) {
  EXPECT_EQ(runAom("sweep").exit_code, 2);
  EXPECT_EQ(runAom("sweep " + kTiny + " --cell 0 --slurm").exit_code, 2);
  EXPECT_EQ(runAom("sweep --collect /no/such/folder").exit_code, 2);
  const auto missing = runAom("sweep no/such/sweep.yaml");
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_NE(missing.err.find("no/such/sweep.yaml: cannot read the sweep file: no such file"), std::string::npos) << missing.err;
}

TEST(SweepCli, RunsResumesSurvivesAKillAndRepeatsTheSameNumbers) {
  TempFolder folder("sweep_cli_resume");
  const fs::path a = folder.path() / "a", b = folder.path() / "b";

  // A whole sweep, two cells at a time.
  const auto first = runAom("sweep " + kTiny + " --jobs 2 --out " + a.string());
  ASSERT_EQ(first.exit_code, 0) << first.err;
  for (const char* file : {"results.csv", "summary.csv", "comparison.csv", "sweep_report.html", "sweep.json", "sweep.yaml"})
    EXPECT_TRUE(fs::exists(a / file)) << file;
  const auto rows = readCsv(a / "results.csv");
  ASSERT_EQ(rows.size(), 5u);
  for (std::size_t r = 1; r < rows.size(); ++r) EXPECT_EQ(rows[r][6], "ok") << rows[r][1];
  const auto cell = record(a, kTinyCells[0]);
  ASSERT_TRUE(cell);
  EXPECT_EQ(cell->git_revision, sweep::buildRevision());
  EXPECT_EQ(cell->seed, 1u);
  for (const char* file : {"config.yaml", "versions.yaml", "command.txt", "metrics.json"})
    EXPECT_TRUE(fs::exists(a / "cells" / kTinyCells[0] / "run" / file)) << file;
  EXPECT_NE(first.out.find("frame_rotation_deg_median:"), std::string::npos) << first.out;

  // The same command again: nothing to run, the same files.
  const std::string results = readFile(a / "results.csv");
  const auto again = runAom("sweep " + kTiny + " --jobs 2 --out " + a.string());
  EXPECT_EQ(again.exit_code, 0) << again.err;
  EXPECT_NE(again.err.find("4 finished before, 0 failed before, 0 to run"), std::string::npos) << again.err;
  EXPECT_EQ(count(again.err, "start   "), 0u);
  EXPECT_EQ(readFile(a / "results.csv"), results);
  const auto collected = runAom("sweep --collect " + a.string());
  EXPECT_EQ(collected.exit_code, 0) << collected.err;
  EXPECT_EQ(readFile(a / "results.csv"), results);

  // Another folder, killed (SIGKILL) once its first cell has finished.
  const pid_t sweep = startAom({"sweep", kTiny, "--jobs", "1", "--out", b.string()}, folder.path() / "killed.log");
  bool first_done = false;
  for (int i = 0; i < 1200 && !first_done; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    const auto r = record(b, kTinyCells[0]);
    first_done = r && r->status == sweep::CellStatus::Ok;
  }
  ASSERT_TRUE(first_done) << readFile(folder.path() / "killed.log");
  ::kill(sweep, SIGKILL);
  ::waitpid(sweep, nullptr, 0);
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  if (const auto second = record(b, kTinyCells[1]); second && second->pid != 0) {
    EXPECT_TRUE(processGone(second->pid)) << "the running cell outlived its killed sweep";
  }

  const auto resumed = runAom("sweep " + kTiny + " --jobs 2 --out " + b.string());
  EXPECT_EQ(resumed.exit_code, 0) << resumed.err;
  EXPECT_NE(resumed.err.find("1 finished before, 0 failed before, 3 to run"), std::string::npos) << resumed.err;
  EXPECT_EQ(count(resumed.err, "start   "), 3u) << resumed.err;
  EXPECT_EQ(count(resumed.err, "start   " + kTinyCells[0]), 0u);

  // The same numbers as the uninterrupted sweep, timings aside.
  EXPECT_EQ(resultsWithoutTimings(b / "results.csv"), resultsWithoutTimings(a / "results.csv"));
  EXPECT_EQ(readFile(b / "summary.csv").empty(), false);
}

TEST(SweepCli, ACrashingCellIsRecordedAndTheOthersFinish) {
  TempFolder folder("sweep_cli_crash");
  const fs::path out = folder.path() / "out";
  const auto result = runAom("sweep " + kCrash + " --jobs 2 --out " + out.string());
  EXPECT_EQ(result.exit_code, 1) << result.err;
  EXPECT_NE(result.err.find("FAILED  crashes__config__s1"), std::string::npos) << result.err;
  EXPECT_NE(result.out.find("2 cells: 1 ok, 1 failed"), std::string::npos) << result.out;
  const auto crashed = record(out, "crashes__config__s1");
  ASSERT_TRUE(crashed);
  EXPECT_EQ(crashed->status, sweep::CellStatus::Failed);
  EXPECT_EQ(crashed->exit_code, 1);
  ASSERT_FALSE(crashed->log_tail.empty());
  EXPECT_NE(crashed->log_tail.back().find("unknown generated object 'no_such_object'"), std::string::npos)
      << crashed->log_tail.back();
  EXPECT_EQ(record(out, "works__config__s1")->status, sweep::CellStatus::Ok);
  const auto rows = readCsv(out / "results.csv");
  ASSERT_EQ(rows.size(), 3u);
  EXPECT_EQ(rows[1][6], "ok");
  EXPECT_EQ(rows[2][6], "failed");
  EXPECT_EQ(rows[2][7], "1");
  EXPECT_NE(readFile(out / "sweep_report.html").find("Cells that did not finish"), std::string::npos);

  // Failed cells stay failed when the sweep runs again, and run again on request.
  const auto again = runAom("sweep " + kCrash + " --out " + out.string());
  EXPECT_NE(again.err.find("1 finished before, 1 failed before, 0 to run"), std::string::npos) << again.err;
  const auto retried = runAom("sweep " + kCrash + " --retry-failed --out " + out.string());
  EXPECT_NE(retried.err.find("1 finished before, 0 failed before, 1 to run"), std::string::npos) << retried.err;
  EXPECT_EQ(record(out, "crashes__config__s1")->attempt, 2);
  EXPECT_TRUE(fs::exists(out / "cells" / "crashes__config__s1" / "previous" / "attempt-1" / "cell.log"));
}

TEST(SweepCli, ASecondSweepOnTheSameFolderIsRefused) {
  TempFolder folder("sweep_cli_lock");
  const fs::path out = folder.path() / "out";
  fs::create_directories(out);
  const int fd = ::open((out / ".sweep.lock").c_str(), O_RDWR | O_CREAT, 0644);
  ASSERT_EQ(::flock(fd, LOCK_EX | LOCK_NB), 0);
  const auto result = runAom("sweep " + kTiny + " --out " + out.string());
  ::close(fd);
  EXPECT_EQ(result.exit_code, 1);
  EXPECT_NE(result.err.find("another aom sweep is running in " + out.string()), std::string::npos) << result.err;
  EXPECT_FALSE(fs::exists(out / "cells" / kTinyCells[0] / "cell.json"));
}

TEST(SweepCli, AFolderOfAnotherSweepIsRefused) {
  TempFolder folder("sweep_cli_other");
  const fs::path out = folder.path() / "out";
  ASSERT_EQ(runAom("sweep " + kCrash + " --slurm --emit-only --out " + out.string()).exit_code, 0);  // plans, runs nothing
  const auto result = runAom("sweep " + kTiny + " --slurm --emit-only --out " + out.string());
  EXPECT_EQ(result.exit_code, 1);
  EXPECT_NE(result.err.find(out.string() + " holds the sweep 'crash' (" + kCrash + "), not 'tiny'"), std::string::npos)
      << result.err;
}

/// A recording as the objects axis: each cell replays it (configs/replay.yaml
/// with --set camera.recording=...) with its variant's registration.
TEST(SweepCli, SweepsTwoVariantsOverOneRecording) {
  TempFolder folder("sweep_cli_replay");
  const fs::path recorded = folder.path() / "recorded", out = folder.path() / "out";
  // tiny.yaml's settings, recorded (about 3 s).
  const auto recording_run = runAom(
      "run configs/default.yaml --record --seed 1 --out " + recorded.string() +
      " --set features.plugin=orb --set camera.width=320 --set camera.height=240 --set camera.fx=262.5"
      " --set camera.fy=262.5 --set camera.cx=159.5 --set camera.cy=119.5 --set pipeline.max_loops=1"
      " --set pipeline.loop_degrees=90 --set pipeline.max_pushes_per_loop=4 --set pipeline.map_voxel=0.006"
      " --set pipeline.model_voxel=0.006 --set pipeline.model_smoothing_radius=0 --set world.timestep=0.004"
      " --set mesher.plugin=cgal_advancing_front");
  ASSERT_EQ(recording_run.exit_code, 0) << recording_run.err;
  ASSERT_TRUE(fs::exists(recorded / "rgb.txt"));

  ::setenv("AOM_SWEEP_TEST_RECORDING", recorded.c_str(), 1);  // inherited by aom sweep and its cells
  const auto sweep = runAom("sweep tests/sweep/sweeps/replay_tiny.yaml --out " + out.string());
  ::unsetenv("AOM_SWEEP_TEST_RECORDING");
  ASSERT_EQ(sweep.exit_code, 0) << sweep.err;
  const std::vector<std::string> cells{"icp_color_point_to_plane__recorded__s1", "colored_icp__recorded__s1"};
  for (const auto& id : cells) {
    const auto cell = record(out, id);
    ASSERT_TRUE(cell) << id;
    EXPECT_EQ(cell->status, sweep::CellStatus::Ok) << id;
    // The cell's command names the recording as written; its resolved config, the folder itself.
    const std::string command = readFile(out / "cells" / id / "run" / "command.txt");
    EXPECT_NE(command.find("--set camera.recording=${AOM_SWEEP_TEST_RECORDING}"), std::string::npos) << command;
    EXPECT_NE(readFile(out / "cells" / id / "run" / "config.yaml").find(recorded.string()), std::string::npos) << id;
    EXPECT_NE(readFile(out / "cells" / id / "run" / "aom.log").find("replay"), std::string::npos) << id;
  }
  const auto rows = readCsv(out / "results.csv");
  ASSERT_EQ(rows.size(), 3u);
  const auto column = std::find(rows[0].begin(), rows[0].end(), "frame_rotation_deg_median") - rows[0].begin();
  ASSERT_LT(std::size_t(column), rows[0].size()) << "results.csv has no frame_rotation_deg_median";
  for (std::size_t r = 1; r < rows.size(); ++r) {
    EXPECT_EQ(rows[r][6], "ok") << rows[r][1];
    EXPECT_FALSE(rows[r][column].empty()) << rows[r][1];  // errors against the recorded ground truth
    EXPECT_NE(std::find(cells.begin(), cells.end(), rows[r][1]), cells.end()) << rows[r][1];
  }
}

}  // namespace
}  // namespace aom::test
