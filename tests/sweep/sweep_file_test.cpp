// Sweep files: the bad ones under tests/sweep/bad each list in `# expect:`
// lines exactly the problems they must produce (through the library and
// through `aom sweep`), the examples in configs/sweeps are valid, and a
// sweep expands into the cells, ids and `aom run` commands it should.
#include <algorithm>
#include <stdlib.h>

#include <fstream>
#include <iterator>

#include <gtest/gtest.h>

#include <aom/errors.hpp>

#include "aom/sweep/plan.hpp"
#include "aom/sweep/sweep_file.hpp"
#include "test_support.hpp"
#include "../support/shared_data.hpp"

namespace aom::sweep {
namespace {
namespace fs = std::filesystem;

const char* const kBad = "tests/sweep/bad";

std::vector<std::string> yamlFiles(const std::string& folder) {
  std::vector<std::string> files;
  for (const auto& entry : fs::directory_iterator(fs::path(AOM_SOURCE_DIR) / folder))
    if (entry.path().extension() == ".yaml") files.push_back(entry.path().filename().string());
  std::sort(files.begin(), files.end());
  return files;
}

std::vector<std::string> expectedLines(const std::string& file) {
  std::vector<std::string> expected;
  for (auto line : test::lines(test::readFile(fs::path(AOM_SOURCE_DIR) / kBad / file))) {
    const std::string tag = "# expect: ";
    if (line.rfind(tag, 0) != 0) continue;
    line = line.substr(tag.size());
    for (std::size_t at; (at = line.find("{dir}")) != std::string::npos;) line.replace(at, 5, kBad);
    expected.push_back(line);
  }
  return expected;
}

/// What `aom sweep` checks before it runs anything, from the source folder.
std::vector<std::string> problemsOf(const std::string& path) {
  const fs::path previous = fs::current_path();
  fs::current_path(AOM_SOURCE_DIR);
  core::Problems problems;
  const SweepSpec spec = loadSweepFile(path, problems);
  if (problems.empty()) {
    core::PluginRegistry registry;
    validateCellConfigs(spec, {}, registry, problems);
  }
  fs::current_path(previous);
  return problems.formatted();
}

class BadSweep : public ::testing::TestWithParam<std::string> {};

TEST_P(BadSweep, ReportsExactlyTheExpectedProblems) {
  const auto expected = expectedLines(GetParam());
  ASSERT_FALSE(expected.empty()) << GetParam() << " has no '# expect:' line";
  EXPECT_EQ(problemsOf(std::string(kBad) + "/" + GetParam()), expected);
}

TEST_P(BadSweep, AomSweepExitsTwoAndPrintsEveryExpectedLine) {
  const auto result = test::runAom("sweep " + std::string(kBad) + "/" + GetParam() + " --dry-run");
  EXPECT_EQ(result.exit_code, 2) << result.err;
  for (const auto& line : expectedLines(GetParam())) EXPECT_NE(result.err.find(line + "\n"), std::string::npos) << line;
}

INSTANTIATE_TEST_SUITE_P(Corpus, BadSweep, ::testing::ValuesIn(yamlFiles(kBad)),
                         [](const auto& info) { return fs::path(info.param).stem().string(); });

class ExampleSweep : public ::testing::TestWithParam<std::string> {};

TEST_P(ExampleSweep, IsValidWithEveryCellsConfig) {
  // replay_registration.yaml replays ${AOM_RECORDING}: the recording kept in the tests.
  ::setenv("AOM_RECORDING", (fs::path(AOM_SOURCE_DIR) / "tests/replay/data/conformance_recording").c_str(), 1);
  const std::vector<std::string> problems = problemsOf("configs/sweeps/" + GetParam());
  ::unsetenv("AOM_RECORDING");
  // A sweep over the YCB meshes of ../shared/data cannot validate without them (mesh files are checked).
  const fs::path shared = test::sharedDataFolder();
  if (!problems.empty() && !fs::is_directory(shared) && (problems.front().find("shared/data") != std::string::npos || problems.front().find(shared.string()) != std::string::npos))
    GTEST_SKIP() << "../shared/data absent (" << shared.string() << "), which configs/sweeps/" << GetParam()
                 << " needs: set AOM_SHARED_DATA to run this test (" << problems.front() << ")";
  EXPECT_EQ(problems, std::vector<std::string>{});
}

INSTANTIATE_TEST_SUITE_P(ConfigsSweeps, ExampleSweep, ::testing::ValuesIn(yamlFiles("configs/sweeps")),
                         [](const auto& info) { return fs::path(info.param).stem().string(); });

// The example sweeps, the replay one, and the three whose figures the README quotes.
TEST(SweepFile, TheExamplesAreTheFourOfTheIssueTheReplayOneAndTheMeasuredOnes) {
  EXPECT_EQ(yamlFiles("configs/sweeps"),
            (std::vector<std::string>{"acceptance.yaml", "acceptance_sigma.yaml", "asift_vs_orb.yaml", "faults.yaml", "loop_optimizers.yaml", "object_configs.yaml",
                                      "registration.yaml", "replay_registration.yaml", "robustness.yaml",
                                      "stability_checks.yaml"}));
}

SweepSpec specOf(const std::string& text, test::TempFolder& folder) {
  fs::create_directories(folder.path() / "sweeps");
  std::ofstream(folder.path() / "base.yaml") << "seed: 1\n";
  const fs::path path = folder.path() / "sweeps" / "s.yaml";
  std::ofstream(path) << text;
  core::Problems problems;
  SweepSpec spec = loadSweepFile(path.string(), problems);
  EXPECT_EQ(problems.formatted(), std::vector<std::string>{});
  return spec;
}

TEST(SweepFile, ExpandsVariantsObjectsSeedsAndRepeatsInOrder) {
  test::TempFolder folder("sweep_file_expand");
  fs::create_directories(folder.path() / "meshes");
  std::ofstream(folder.path() / "meshes" / "null.obj") << "v 0 0 0\n";
  ::setenv("AOM_SWEEP_TEST_MESHES", (folder.path() / "meshes").c_str(), 1);
  const SweepSpec spec = specOf(R"(
base: ../base.yaml
set: {pipeline.max_loops: 1}
variants:
  - label: a
  - label: b
    set: [camera.width=320, "camera.look_at=[0, 0, 0.1]"]
objects: [milk_box_blue, "mesh:${AOM_SWEEP_TEST_MESHES}/null.obj", {label: can, object: soup_can}]
seeds: {from: 3, to: 4}
repeat: 2
time_limit: 1.5m
)", folder);
  EXPECT_EQ(spec.name, "s");
  EXPECT_DOUBLE_EQ(spec.time_limit_s, 90);
  EXPECT_EQ(spec.baseline, "a");  // the first variant unless named
  EXPECT_EQ(spec.metrics, defaultMetrics());
  ASSERT_EQ(spec.objects.size(), 3u);
  EXPECT_EQ(spec.objects[1].label, "null");
  EXPECT_EQ(spec.objects[2].label, "can");

  const SweepPlan plan = planSweep(spec);
  ASSERT_EQ(plan.cells.size(), 2u * 3 * 2 * 2);
  EXPECT_EQ(plan.cells[0].id, "a__milk_box_blue__s3__r1");
  EXPECT_EQ(plan.cells[1].id, "a__milk_box_blue__s3__r2");
  EXPECT_EQ(plan.cells[2].id, "a__milk_box_blue__s4__r1");
  EXPECT_EQ(plan.cells[4].id, "a__null__s3__r1");
  EXPECT_EQ(plan.cells[12].id, "b__milk_box_blue__s3__r1");
  const std::string base = (folder.path() / "base.yaml").lexically_normal().string();
  // The sweep's set, then the variant's, then the object; the seed from the axis.
  EXPECT_EQ(plan.cells[23].arguments,
            (std::vector<std::string>{"run", base, "--seed", "4", "--set", "pipeline.max_loops=1", "--set", "camera.width=320",
                                      "--set", "camera.look_at=[0, 0, 0.1]", "--set", "world.object=soup_can"}));
  EXPECT_EQ(plan.cells[23].index, 23u);
}

// An object entry may describe the rest of its world (mass, friction): its
// `set` comes after the object itself.
TEST(SweepFile, AnObjectsOwnSetFollowsTheObject) {
  test::TempFolder folder("sweep_file_object_set");
  const SweepSpec spec = specOf(R"(
base: ../base.yaml
variants: [{label: a, set: {pipeline.max_loops: 2}}]
objects: [milk_box_blue, {label: heavy_can, object: soup_can, set: {world.mass: 0.349, world.object_friction: 0.6}}]
seeds: [1]
)", folder);
  const SweepPlan plan = planSweep(spec);
  ASSERT_EQ(plan.cells.size(), 2u);
  const std::string base = (folder.path() / "base.yaml").lexically_normal().string();
  EXPECT_EQ(plan.cells[0].arguments, (std::vector<std::string>{"run", base, "--seed", "1", "--set", "pipeline.max_loops=2",
                                                               "--set", "world.object=milk_box_blue"}));
  EXPECT_EQ(plan.cells[1].id, "a__heavy_can__s1");
  EXPECT_EQ(plan.cells[1].arguments,
            (std::vector<std::string>{"run", base, "--seed", "1", "--set", "pipeline.max_loops=2", "--set",
                                      "world.object=soup_can", "--set", "world.mass=0.349", "--set",
                                      "world.object_friction=0.6"}));
}

TEST(SweepFile, ARecordingOnTheObjectsAxisSetsTheReplayCamerasRecording) {
  test::TempFolder folder("sweep_file_recording");
  for (const char* name : {"lab_milk", "lab_box"}) {
    fs::create_directories(folder.path() / "recordings" / name);
    for (const char* file : {"rgb.txt", "depth.txt"}) std::ofstream(folder.path() / "recordings" / name / file) << "# empty\n";
  }
  ::setenv("AOM_SWEEP_TEST_RECORDINGS", (folder.path() / "recordings").c_str(), 1);
  const SweepSpec spec = specOf(R"(
base: ../base.yaml
variants: [{label: a}]
objects:
  - recording: ${AOM_SWEEP_TEST_RECORDINGS}/lab_milk/
  - "recording:${AOM_SWEEP_TEST_RECORDINGS}/lab_box"
  - {label: again, recording: "${AOM_SWEEP_TEST_RECORDINGS}/lab_milk"}
seeds: [5]
)", folder);
  ::unsetenv("AOM_SWEEP_TEST_RECORDINGS");
  ASSERT_EQ(spec.objects.size(), 3u);
  EXPECT_EQ(spec.objects[0].label, "lab_milk");  // the folder's name
  EXPECT_EQ(spec.objects[1].label, "lab_box");
  EXPECT_EQ(spec.objects[2].label, "again");
  const SweepPlan plan = planSweep(spec);
  ASSERT_EQ(plan.cells.size(), 3u);
  EXPECT_EQ(plan.cells[0].id, "a__lab_milk__s5");
  // As written: aom run expands ${VAR} itself, as for mesh: objects.
  EXPECT_EQ(plan.cells[0].arguments.back(), "camera.recording=${AOM_SWEEP_TEST_RECORDINGS}/lab_milk/");
  EXPECT_EQ(plan.cells[0].arguments[plan.cells[0].arguments.size() - 2], "--set");
}

TEST(SweepFile, ARecordingWithASimulationConfigPointsToAReplayConfig) {
  test::TempFolder folder("sweep_file_recording_config");
  const fs::path path = folder.path() / "s.yaml";
  std::ofstream(path) << "base: " << AOM_SOURCE_DIR << "/configs/default.yaml\nvariants: [{label: a}]\n"
                      << "objects:\n  - recording: tests/replay/data/conformance_recording\nseeds: [1]\n";
  const auto problems = problemsOf(path.string());
  ASSERT_EQ(problems.size(), 1u);
  EXPECT_EQ(problems[0].rfind(path.string() + ":4: camera.recording: unknown key", 0), 0u) << problems[0];
  const std::string hint = "(as --set camera.recording=tests/replay/data/conformance_recording); a recording is replayed "
                           "by replay_camera: use a replay config (e.g. base: configs/replay.yaml)";
  EXPECT_EQ(problems[0].substr(problems[0].size() - hint.size()), hint);
}

TEST(SweepFile, MapOverridesBecomeYamlValues) {
  test::TempFolder folder("sweep_file_values");
  const SweepSpec spec = specOf(R"(
base: ../base.yaml
variants:
  - label: a
    set: {camera.look_at: [0, 0, 0.1], run.name: "with: colon", pipeline.max_loops: 2}
seeds: [1]
)", folder);
  ASSERT_EQ(spec.variants[0].overrides.size(), 3u);
  EXPECT_EQ(spec.variants[0].overrides[0].text, "camera.look_at=[0, 0, 0.1]");
  EXPECT_EQ(spec.variants[0].overrides[1].text, "run.name=\"with: colon\"");
  EXPECT_EQ(spec.variants[0].overrides[2].text, "pipeline.max_loops=2");
  EXPECT_EQ(spec.variants[0].overrides[2].location.line, 5);  // the raw string starts with a line break
  EXPECT_EQ(spec.objects.size(), 1u);  // no objects axis: the config's own object
  EXPECT_EQ(spec.objects[0].value, "");
  EXPECT_EQ(planSweep(spec).cells[0].id, "a__config__s1");
}

TEST(SweepFile, ThePlanRoundTripsThroughSweepJson) {
  test::TempFolder folder("sweep_file_plan");
  const SweepPlan plan = planSweep(specOf("base: ../base.yaml\nvariants: [{label: a}, {label: b}]\nseeds: [1, 2]\n", folder));
  writePlan(folder.path(), plan);
  const SweepPlan read = readPlan(folder.path());
  ASSERT_EQ(read.cells.size(), 4u);
  EXPECT_EQ(read.cells[3].id, plan.cells[3].id);
  EXPECT_EQ(read.cells[3].arguments, plan.cells[3].arguments);
  EXPECT_EQ(read.variants, plan.variants);
  EXPECT_EQ(read.workdir, fs::current_path().string());
  std::ofstream(folder.path() / "sweep.json") << "{\"format\": 1}";
  EXPECT_THROW(readPlan(folder.path()), Error);
}

}  // namespace
}  // namespace aom::sweep
