// The sweep as a Slurm job array, for real: a one-node cluster on localhost
// (slurm_cluster.sh: munged, slurmctld, slurmd, all state in a temporary
// folder) runs tests/sweep/sweeps/tiny.yaml through `aom sweep --slurm`;
// `aom sweep --collect` must then give the numbers a local `--jobs 2` run
// gives (timings aside). Skips where no cluster can start (not root, no
// slurm-wlm or munge: scripts/install-deps.sh installs them). Labelled slurm.
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <regex>
#include <thread>

#include <gtest/gtest.h>

#include "aom/sweep/cell_record.hpp"
#include "sweep_test_support.hpp"

namespace aom::test {
namespace {
namespace fs = std::filesystem;

const std::string kTiny = "tests/sweep/sweeps/tiny.yaml";
const std::string kCluster = std::string(AOM_SOURCE_DIR) + "/tests/sweep/slurm_cluster.sh";

int shell(const std::string& command, std::string* output = nullptr) {
  const std::string file = (fs::temp_directory_path() / ("aom_slurm_test_" + std::to_string(::getpid()) + ".out")).string();
  const int status = std::system((command + " >'" + file + "' 2>&1").c_str());
  if (output) *output = readFile(file);
  fs::remove(file);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

class SlurmSweep : public ::testing::Test {
 protected:
  void SetUp() override {
    if (::geteuid() != 0) GTEST_SKIP() << "needs root: slurmd runs the array tasks as their user";
    std::string output;
    // With this process's pid, a watchdog stops the daemons even if the test crashes.
    const int code = shell("bash '" + kCluster + "' start '" + state_.path().string() + "' " + std::to_string(::getpid()),
                           &output);
    if (code == 77) GTEST_SKIP() << output;
    ASSERT_EQ(code, 0) << output;
    started_ = true;
    ::setenv("SLURM_CONF", (state_.path() / "slurm.conf").c_str(), 1);  // for sbatch, squeue and the tasks
  }
  void TearDown() override {
    if (started_) shell("bash '" + kCluster + "' stop '" + state_.path().string() + "'");
    ::unsetenv("SLURM_CONF");
  }

  /// Polls squeue until the job has left the queue.
  bool waitForJob(const std::string& job, double timeout_s) {
    const auto start = std::chrono::steady_clock::now();
    while (std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() < timeout_s) {
      std::string queue;
      if (shell("squeue -h -j " + job, &queue) == 0 && queue.find_first_not_of(" \n") == std::string::npos) return true;
      std::this_thread::sleep_for(std::chrono::milliseconds(500));
    }
    return false;
  }

  TempFolder state_{"slurm_state"};
  TempFolder work_{"slurm_work"};
  bool started_ = false;
};

TEST_F(SlurmSweep, AJobArrayGivesTheNumbersOfALocalRun) {
  const fs::path on_slurm = work_.path() / "slurm", local = work_.path() / "local";

  const auto emitted = runAom("sweep " + kTiny + " --slurm --emit-only --time 00:10:00 --out " + on_slurm.string());
  ASSERT_EQ(emitted.exit_code, 0) << emitted.err;
  const std::string script = readFile(on_slurm / "slurm" / "sweep.sbatch");
  EXPECT_NE(script.find("#SBATCH --array=0-3\n"), std::string::npos) << script;
  EXPECT_NE(script.find("#SBATCH --time=00:10:00\n"), std::string::npos) << script;
  EXPECT_NE(script.find(" --cell \"$SLURM_ARRAY_TASK_ID\""), std::string::npos) << script;

  const auto submitted = runAom("sweep " + kTiny + " --slurm --out " + on_slurm.string());
  ASSERT_EQ(submitted.exit_code, 0) << submitted.err << submitted.out;
  std::smatch match;
  ASSERT_TRUE(std::regex_search(submitted.out, match, std::regex("submitted Slurm job (\\d+): 4 array tasks")))
      << submitted.out;
  const std::string job = match[1];
  ASSERT_TRUE(waitForJob(job, 600)) << "job " << job << " still queued after 10 minutes";

  const auto collected = runAom("sweep --collect " + on_slurm.string());
  EXPECT_EQ(collected.exit_code, 0) << collected.err << collected.out;
  const auto cell = sweep::readCellRecord(on_slurm / "cells" / "chained__milk_box_blue__s2");
  ASSERT_TRUE(cell);
  EXPECT_EQ(cell->status, sweep::CellStatus::Ok);
  EXPECT_EQ(cell->slurm_task, job + "_3");  // ran as array task 3, the cell's index
  EXPECT_TRUE(fs::exists(on_slurm / "slurm" / "logs" / ("task-" + job + "_3.out")));

  const auto ran_locally = runAom("sweep " + kTiny + " --jobs 2 --out " + local.string());
  ASSERT_EQ(ran_locally.exit_code, 0) << ran_locally.err;
  const auto a = resultsWithoutTimings(on_slurm / "results.csv");
  const auto b = resultsWithoutTimings(local / "results.csv");
  ASSERT_EQ(a.size(), 5u);
  EXPECT_EQ(a, b);

  // Submitting again finds nothing to run.
  const auto again = runAom("sweep " + kTiny + " --slurm --out " + on_slurm.string());
  EXPECT_NE(again.out.find("nothing to submit"), std::string::npos) << again.out;
}

}  // namespace
}  // namespace aom::test
