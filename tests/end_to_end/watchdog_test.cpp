// The watchdog on plugin calls (pipeline.plugin_timeout_s) through `aom run`:
// an arm that stops answering at its 3rd push ends the run within its limit,
// by name, with metrics.json and a checkpoint that `--resume` goes on from.
#include <chrono>
#include <fstream>
#include <iterator>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "test_support.hpp"

namespace aom::test {
namespace {
namespace fs = std::filesystem;

std::string fileText(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

TEST(Watchdog, AStalledArmCallStopsTheRunByNameAndTheRunResumes) {
  TempFolder folder("watchdog");
  const fs::path run = folder.path() / "run", flag = folder.path() / "stall";
  std::ofstream(flag) << "the arm stalls while this file exists\n";
  const auto started = std::chrono::steady_clock::now();
  const CommandResult stalled = runAom("run tests/end_to_end/configs/stalling_arm.yaml --set arm.stall_while=" +
                                       flag.string() + " --out " + run.string());
  const double took_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  ASSERT_EQ(stalled.exit_code, 3) << stalled.err;
  EXPECT_LT(took_s, 60.0) << "the stalled push gives up by itself after 300 s; the watchdog had 5 s";
  const std::string named = "arm 'arm' (plugin stalling_arm) call push did not return within 5 s "
                            "(pipeline.plugin_timeout_s.arm)";
  EXPECT_NE(stalled.err.find(named), std::string::npos) << stalled.err;
  EXPECT_NE(fileText(run / "aom.log").find(named), std::string::npos);
  nlohmann::json metrics;
  std::ifstream(run / "metrics.json") >> metrics;
  EXPECT_NE(metrics["stop_reason"].get<std::string>().find(named), std::string::npos) << metrics["stop_reason"];
  EXPECT_FALSE(metrics["complete"].get<bool>());
  EXPECT_EQ(metrics["plugin_timeout"]["call"], "push");
  EXPECT_EQ(metrics["plugin_timeout"]["instance"], "arm");
  EXPECT_TRUE(fs::exists(run / "model.ply")) << "the frames the first loop kept";
  EXPECT_TRUE(fs::exists(run / "report.html"));
  ASSERT_TRUE(fs::exists(run / "checkpoint" / "state.bin"));
  EXPECT_NE(fileText(run / "config.yaml").find("plugin_timeout_s: {"), std::string::npos)
      << "config.yaml keeps the limits as a map";

  fs::remove(flag);  // the arm answers again
  const CommandResult resumed = runAom("run --resume " + run.string());
  ASSERT_EQ(resumed.exit_code, 0) << resumed.err;
  std::ifstream(run / "metrics.json") >> metrics;
  EXPECT_EQ(metrics["stop_reason"].get<std::string>().find("did not return"), std::string::npos);
  EXPECT_FALSE(metrics.contains("plugin_timeout"));
  EXPECT_GE(metrics["frames"].get<int>(), 4);
  EXPECT_FALSE(fs::exists(run / "checkpoint"));
}

// The arm's motion estimates (what the push planner and the candidates ask
// before an action) are the arm's calls too, under the same limit.
TEST(Watchdog, AStalledMotionEstimateStopsTheRunByName) {
  TempFolder folder("watchdog_estimate");
  const fs::path run = folder.path() / "run";
  const CommandResult stalled = runAom("run tests/end_to_end/configs/stalling_arm.yaml --set arm.stall_from_push=0 "
                                       "--set arm.stall_estimates=true --out " + run.string());
  ASSERT_EQ(stalled.exit_code, 3) << stalled.err;
  const std::string named = "arm 'arm' (plugin stalling_arm) call estimate_";
  EXPECT_NE(stalled.err.find(named), std::string::npos) << stalled.err;
  EXPECT_NE(stalled.err.find("did not return within 5 s (pipeline.plugin_timeout_s.arm)"), std::string::npos)
      << stalled.err;
  nlohmann::json metrics;
  std::ifstream(run / "metrics.json") >> metrics;
  EXPECT_EQ(metrics["plugin_timeout"]["call"].get<std::string>().rfind("estimate_", 0), 0u) << metrics["plugin_timeout"];
  EXPECT_TRUE(fs::exists(run / "checkpoint" / "state.bin"));
}

TEST(Watchdog, AnInstanceThatStallsWhileConfiguredStopsTheRunByName) {
  TempFolder folder("watchdog_configure");
  const auto started = std::chrono::steady_clock::now();
  const CommandResult stalled = runAom("run tests/end_to_end/configs/stalling_arm.yaml --set arm.stall_in_configure=true "
                                       "--out " + (folder.path() / "run").string());
  const double took_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  ASSERT_EQ(stalled.exit_code, 3) << stalled.err;
  EXPECT_LT(took_s, 60.0) << "the stalled configure gives up by itself after 300 s; the watchdog had 5 s";
  EXPECT_NE(stalled.err.find("stopped while the instances were configured: arm 'arm' (plugin stalling_arm) call "
                             "configure did not return within 5 s (pipeline.plugin_timeout_s.arm)"),
            std::string::npos)
      << stalled.err;
}

TEST(Watchdog, TheLimitsAreCheckedAsSettingsAre) {
  const CommandResult negative =
      runAom("validate tests/end_to_end/configs/stalling_arm.yaml --set pipeline.plugin_timeout_s.arm=-1");
  EXPECT_EQ(negative.exit_code, 2);
  EXPECT_NE(negative.err.find("pipeline.plugin_timeout_s.arm"), std::string::npos) << negative.err;
  EXPECT_NE(negative.err.find("-1"), std::string::npos) << negative.err;
  const CommandResult unknown =
      runAom("validate tests/end_to_end/configs/stalling_arm.yaml --set pipeline.plugin_timeout_s.armm=1");
  EXPECT_EQ(unknown.exit_code, 2);
  EXPECT_NE(unknown.err.find("pipeline.plugin_timeout_s.armm: unknown key; did you mean 'plugin_timeout_s.arm'?"),
            std::string::npos)
      << unknown.err;
}

}  // namespace
}  // namespace aom::test
