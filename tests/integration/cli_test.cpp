// The aom program as a user runs it.
#include <filesystem>
#include <fstream>
#include <regex>

#include <gtest/gtest.h>

#include <aom/version.hpp>

#include "test_support.hpp"

namespace fs = std::filesystem;
using aom::test::runAom;

namespace {

TEST(Cli, PrintsItsVersionAndAbi) {
  const auto result = runAom("--version");
  EXPECT_EQ(result.exit_code, 0);
  EXPECT_EQ(result.out, std::string("aom ") + AOM_VERSION_STRING + " (plugin SDK ABI " +
                            std::to_string(AOM_SDK_ABI_VERSION) + ")\n");
}

TEST(Cli, PluginsListsTheFixturesAndTheExampleWithTheirKinds) {
  const auto result = runAom("plugins");
  ASSERT_EQ(result.exit_code, 0) << result.err;
  for (const std::string kind : {"world", "camera", "arm", "segmenter", "features", "registration", "loop_optimizer",
                                 "push_planner", "grasp_evaluator", "stability_checker", "task_scorer", "mesher"})
    EXPECT_TRUE(std::regex_search(result.out, std::regex("\nfixture_" + kind + " +" + kind + " +"))) << kind;
  EXPECT_TRUE(std::regex_search(result.out, std::regex("\nlogging_arm +arm +1\\.0\\.0 +")));
}

TEST(Cli, PluginsNamePrintsTheParameterTable) {
  const auto result = runAom("plugins fixture_camera");
  ASSERT_EQ(result.exit_code, 0) << result.err;
  EXPECT_NE(result.out.find("fixture_camera (camera plugin, version"), std::string::npos);
  EXPECT_TRUE(std::regex_search(result.out, std::regex("KEY +TYPE +DEFAULT +UNIT +RANGE +DESCRIPTION\n")));
  EXPECT_TRUE(std::regex_search(result.out, std::regex("\nwidth +int +160 +px +\\[16, 4096\\] px +image width\n")));
  EXPECT_TRUE(std::regex_search(result.out, std::regex("\nbackground +string +table +- +one of: table, none +")));
}

TEST(Cli, PluginsWithAnUnknownNameSuggestsAndExitsTwo) {
  const auto result = runAom("plugins fixture_camra");
  EXPECT_EQ(result.exit_code, 2);
  EXPECT_NE(result.err.find("no plugin named 'fixture_camra'; did you mean 'fixture_camera'?"), std::string::npos);
}

TEST(Cli, ADryRunOfTheEmbeddedDefaultConfiguresEveryInstanceAndWritesTheRunFolder) {
  aom::test::TempFolder folder("run_default");
  const fs::path out = folder.path() / "run";
  const auto result = runAom("run --dry-run --out " + out.string());
  ASSERT_EQ(result.exit_code, 0) << result.err;
  for (const char* file : {"config.yaml", "versions.yaml", "command.txt", "aom.log"})
    EXPECT_TRUE(fs::exists(out / file)) << file;
  const std::string log = aom::test::readFile(out / "aom.log");
  EXPECT_NE(log.find("constructed and configured 12 instances"), std::string::npos);
  EXPECT_NE(log.find("dry run: every instance constructed and configured"), std::string::npos);
  const std::string versions = aom::test::readFile(out / "versions.yaml");
  EXPECT_NE(versions.find("plugin: sim_kinect_v1"), std::string::npos);
  EXPECT_NE(versions.find("libaom_sim.so"), std::string::npos);
  const std::string config = aom::test::readFile(out / "config.yaml");
  EXPECT_NE(config.find("seed: 7"), std::string::npos);
  EXPECT_NE(config.find("elevation_deg: 35"), std::string::npos);  // defaults are written out
}

TEST(Cli, RunIsDeterministicAndSeedOverridesTheConfig) {
  aom::test::TempFolder folder("run_seed");
  ASSERT_EQ(runAom("run --dry-run configs/default.yaml --out " + (folder.path() / "a").string()).exit_code, 0);
  ASSERT_EQ(runAom("run --dry-run configs/default.yaml --out " + (folder.path() / "b").string()).exit_code, 0);
  ASSERT_EQ(runAom("run --dry-run configs/default.yaml --seed 42 --out " + (folder.path() / "c").string()).exit_code, 0);
  const auto a = aom::test::readFile(folder.path() / "a" / "config.yaml");
  EXPECT_EQ(a, aom::test::readFile(folder.path() / "b" / "config.yaml"));
  EXPECT_NE(aom::test::readFile(folder.path() / "c" / "config.yaml").find("seed: 42"), std::string::npos);
}

TEST(Cli, RunRefusesANonEmptyOutputFolder) {
  aom::test::TempFolder folder("run_exists");
  std::ofstream(folder.path() / "keep.txt") << "data";
  const auto result = runAom("run --dry-run --out " + folder.path().string());
  EXPECT_EQ(result.exit_code, 2);  // the command line's problem, as an unwritable --out is
  EXPECT_NE(result.err.find("exists and is not empty; choose another --out or remove it"), std::string::npos);
}

TEST(Cli, SetOverridesAreValidatedAndNamedInMessages) {
  const auto result = runAom("validate configs/default.yaml --set camera.width=8 --set camera.elevaton_deg=30");
  EXPECT_EQ(result.exit_code, 2);
  EXPECT_NE(result.err.find("--set camera.width=8: camera.width: 8 is out of range [16, 4096] px\n"), std::string::npos)
      << result.err;
  EXPECT_NE(result.err.find("--set camera.elevaton_deg=30: camera.elevaton_deg: unknown key; did you mean 'elevation_deg'?"),
            std::string::npos)
      << result.err;
  EXPECT_EQ(runAom("validate configs/default.yaml --set camera.width=320").exit_code, 0);
}

TEST(Cli, APluginWhoseConfigureThrowsFailsTheRunWithItsMessage) {
  aom::test::TempFolder folder("run_throws");
  std::ofstream(folder.path() / "c.yaml") << "task_scorer: {plugin: picky_scorer}\n";
  const auto result = runAom("run " + (folder.path() / "c.yaml").string() + " --plugin-path " AOM_BROKEN_PLUGIN_DIR
                             "/configure_throws --out " + (folder.path() / "run").string());
  EXPECT_EQ(result.exit_code, 1);
  EXPECT_NE(result.err.find("c.yaml:1: task_scorer: instance 'task_scorer' (plugin picky_scorer"), std::string::npos)
      << result.err;
  EXPECT_NE(result.err.find("configure failed: high: must exceed low"), std::string::npos) << result.err;
}

TEST(Cli, ValidateWithoutAConfigIsAUsageError) {
  EXPECT_EQ(runAom("validate").exit_code, 2);
  EXPECT_EQ(runAom("frobnicate").exit_code, 2);
}

}  // namespace
