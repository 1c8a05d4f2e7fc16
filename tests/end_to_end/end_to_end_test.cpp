// The whole method through `aom run`, small and fast: the simulated milk box
// with ORB keypoints and a 6 mm voxel map, until the model is complete. The
// figures come from metrics.json, computed against the simulation's truth
// after the run (the pipeline never sees it). The full-size run is `make run`.
#include <fstream>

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
      "run configs/default.yaml --set features.plugin=orb --set pipeline.map_voxel=0.006 "
      "--set pipeline.max_loops=3 --set mesher.plugin=cgal_advancing_front --out " + out.string());
  ASSERT_EQ(result.exit_code, 0) << result.err;
  nlohmann::json metrics;
  std::ifstream(out / "metrics.json") >> metrics;
  std::cout << "loops " << metrics["loops"] << ", frames " << metrics["frames"] << ", complete " << metrics["complete"]
            << " (" << metrics["stop_reason"] << "), completeness at 3 mm " << metrics["completeness_3mm"]
            << ", F-score " << metrics["fscore_3mm"] << ", accuracy " << metrics["accuracy_mm"] << " mm, wall "
            << metrics["wall_s"] << " s\n";
  EXPECT_TRUE(metrics["complete"].get<bool>()) << metrics["stop_reason"];
  EXPECT_GE(metrics["completeness_3mm"].get<double>(), 0.95);
  for (const char* file : {"model.ply", "mesh.ply", "loops.csv", "tasks.csv", "report.html", "obb.json",
                           "registration_quality.csv", "model_view_-z.png"})
    EXPECT_TRUE(fs::exists(out / file)) << file;
}

}  // namespace
}  // namespace aom::test
