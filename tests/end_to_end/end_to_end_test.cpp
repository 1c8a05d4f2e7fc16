// The whole method through `aom run`, small and fast (kFastDefaultRun): the
// simulated milk box until the model is complete. The
// figures come from metrics.json, computed against the simulation's truth
// after the run (the pipeline never sees it). The full-size run is `make run`.
#include <fstream>
#include <iterator>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "test_support.hpp"

namespace aom::test {
namespace {
namespace fs = std::filesystem;

TEST(EndToEnd, TheMilkBoxIsModelledCompletely) {
  TempFolder folder("end_to_end");
  const fs::path out = folder.path() / "run";
  const CommandResult result = runAom(
      kFastDefaultRun + "--set pipeline.max_loops=3 --out " + out.string());
  ASSERT_EQ(result.exit_code, 0) << result.err;
  nlohmann::json metrics;
  std::ifstream(out / "metrics.json") >> metrics;
  std::cout << "loops " << metrics["loops"] << ", frames " << metrics["frames"] << ", complete " << metrics["complete"]
            << " (" << metrics["stop_reason"] << "), completeness at 3 mm " << metrics["completeness_3mm"]
            << ", F-score " << metrics["fscore_3mm"] << ", accuracy " << metrics["accuracy_mm"] << " mm, wall "
            << metrics["wall_s"] << " s\n";
  EXPECT_TRUE(metrics["complete"].get<bool>()) << metrics["stop_reason"];
  EXPECT_GE(metrics["completeness_3mm"].get<double>(), 0.95);
  for (const char* file : {"model.ply", "mesh.ply", "model_loops.ply", "loops.csv", "tasks.csv", "report.html",
                           "obb.json", "registration_quality.csv", "model_view_-z.png"})
    EXPECT_TRUE(fs::exists(out / file)) << file;
}

std::string contents(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

nlohmann::json metricsWithoutTimes(const fs::path& run) {
  nlohmann::json metrics;
  std::ifstream(run / "metrics.json") >> metrics;
  for (const char* key : {"wall_s", "compute_s", "stage_seconds", "framework_seconds"}) metrics.erase(key);
  return metrics;
}

/// How many checkpoints a finished run wrote (its log has a debug line for each).
int checkpointsIn(const fs::path& run) {
  const std::string log = contents(run / "aom.log");
  int count = 0;
  for (std::size_t at = log.find("] checkpoint: "); at != std::string::npos; at = log.find("] checkpoint: ", at + 1))
    ++count;
  return count;
}

// A short loop (a third of a turn) that ends the run (no support change is
// valid after it), killed twice right after a checkpoint, as a kill would
// leave it: in the loop, and at the last checkpoint, while the loop's Fig. 6
// figures are still being computed on their own thread (the resumed run
// computes them again).
TEST(EndToEnd, AKilledRunResumesToTheResultOfAnUninterruptedOne) {
  TempFolder folder("resume");
  const std::string settings =
      kFastDefaultRun + "--set pipeline.loop_degrees=120 --set pipeline.max_loops=2 ";
  const fs::path whole = folder.path() / "whole", killed = folder.path() / "killed";
  const CommandResult reference = runAom(settings + "--out " + whole.string());
  ASSERT_EQ(reference.exit_code, 0) << reference.err;
  ASSERT_FALSE(fs::exists(whole / "checkpoint")) << "a finished run keeps no checkpoint";

  const CommandResult first = runAom(settings + "--halt-after-steps 4 --out " + killed.string());
  ASSERT_EQ(first.exit_code, 75) << first.err;
  ASSERT_TRUE(fs::exists(killed / "checkpoint" / "state.bin"));
  ASSERT_FALSE(fs::exists(killed / "metrics.json"));
  // The resumed process counts its own checkpoints: the whole run's last is its (total - 4)-th.
  const int last_checkpoint = checkpointsIn(whole) - 4;
  ASSERT_GT(last_checkpoint, 1) << "the reference run wrote too few checkpoints (see " << (whole / "aom.log") << ")";
  const CommandResult second =
      runAom("run --resume " + killed.string() + " --halt-after-steps " + std::to_string(last_checkpoint));
  ASSERT_EQ(second.exit_code, 75) << "no halt at the reference run's last checkpoint " << last_checkpoint << ": "
                                  << second.err;
  const CommandResult last = runAom("run --resume " + killed.string());
  ASSERT_EQ(last.exit_code, 0) << last.err;

  for (const char* file : {"model.ply", "model_loops.ply", "loops.csv", "tasks.csv", "registration_quality.csv",
                           "poses.csv", "truth_poses.csv", "obb.json", "voxel_map_loop1.bin"})
    EXPECT_TRUE(contents(whole / file) == contents(killed / file)) << file << " differs after resuming";
  // mesh.ply is meshed from that same model.ply, but not byte for byte: CGAL's
  // advancing front breaks ties between equal candidate radii by the address
  // of a std::list node (its ordered border), which the address-ordered memory
  // (plugins/meshers/address_ordered_memory.hpp) does not serve, so a process
  // whose heap differs (a longer run-folder path) can mesh a few triangles
  // apart. Both meshes must exist and agree in size within 1 %.
  const auto vertices = [](const fs::path& mesh) {
    const std::string text = contents(mesh);
    const std::size_t at = text.find("element vertex ");
    return at == std::string::npos ? 0L : std::stol(text.substr(at + 15));
  };
  const long whole_vertices = vertices(whole / "mesh.ply"), killed_vertices = vertices(killed / "mesh.ply");
  ASSERT_GT(whole_vertices, 1000);
  EXPECT_NEAR(double(killed_vertices), double(whole_vertices), 0.01 * double(whole_vertices));
  EXPECT_EQ(metricsWithoutTimes(whole), metricsWithoutTimes(killed));
  EXPECT_FALSE(fs::exists(killed / "checkpoint"));
  const std::string log = contents(killed / "aom.log");
  EXPECT_NE(log.find("resumed from"), std::string::npos);
  EXPECT_NE(log.find("loop 1: computing the registration quality figures again"), std::string::npos)
      << "the last checkpoint was expected before loop 1's Fig. 6 figures were ready";
}

TEST(EndToEnd, ResumeRefusesAFolderWithoutCheckpointByName) {
  TempFolder folder("resume_refused");
  const CommandResult none = runAom("run --resume " + (folder.path() / "absent").string());
  EXPECT_EQ(none.exit_code, 2);
  EXPECT_NE(none.err.find("not a run folder"), std::string::npos) << none.err;
  const CommandResult mixed = runAom("run configs/default.yaml --resume " + folder.path().string());
  EXPECT_EQ(mixed.exit_code, 2);
  EXPECT_NE(mixed.err.find("drop CONFIG"), std::string::npos) << mixed.err;
}

}  // namespace
}  // namespace aom::test
