// Recording and replay through `aom run`: a short simulated run recorded with
// --record, replayed one for one (mode strict) with the same plugins, and
// replayed with another registration through configs/replay.yaml, whose pose
// errors are computed against the recorded ground truth (metrics.json and
// `aom eval`). The full-size check is the issue's: `aom run
// configs/default.yaml --record`, then configs/replay.yaml on it.
#include <fstream>
#include <map>
#include <sstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "aom/recording/recording.hpp"
#include "test_support.hpp"

namespace aom::test {
namespace {
namespace fs = std::filesystem;

nlohmann::json metricsOf(const fs::path& run) {
  nlohmann::json metrics;
  std::ifstream(run / "metrics.json") >> metrics;
  return metrics;
}

/// poses.csv / truth_poses.csv: (loop, frame) -> pose.
std::map<std::pair<int, int>, Pose3> posesOf(const fs::path& file) {
  std::map<std::pair<int, int>, Pose3> poses;
  const auto rows = lines(readFile(file));
  for (std::size_t i = 1; i < rows.size(); ++i) {
    std::string row = rows[i];
    std::replace(row.begin(), row.end(), ',', ' ');
    std::istringstream in(row);
    int loop = 0, frame = 0;
    double v[12];
    in >> loop >> frame;
    for (double& x : v) in >> x;
    Pose3 pose = Pose3::Identity();
    pose.linear() << v[0], v[1], v[2], v[3], v[4], v[5], v[6], v[7], v[8];
    pose.translation() << v[9], v[10], v[11];
    poses[{loop, frame}] = pose;
  }
  return poses;
}

int pushesIn(const fs::path& loops_csv) {
  const auto rows = lines(readFile(loops_csv));
  std::istringstream header(rows.at(0));
  int column = 0, pushes_column = -1;
  for (std::string name; std::getline(header, name, ',');) {
    if (name == "pushes") pushes_column = column;
    ++column;
  }
  EXPECT_GE(pushes_column, 0) << "loops.csv has no pushes column";
  int total = 0;
  for (std::size_t i = 1; i < rows.size(); ++i) {
    std::istringstream row(rows[i]);
    std::string cell;
    for (int c = 0; c <= pushes_column; ++c) std::getline(row, cell, ',');
    total += std::stoi(cell);
  }
  return total;
}

class RecordReplay : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    folder_ = new TempFolder("record_replay");
    record_ = runAom("run tests/replay/configs/short.yaml --record --out " + recorded().string());
  }
  static void TearDownTestSuite() {
    delete folder_;
    folder_ = nullptr;
  }
  static fs::path recorded() { return folder_->path() / "recorded"; }
  static TempFolder* folder_;
  static CommandResult record_;
};
TempFolder* RecordReplay::folder_ = nullptr;
CommandResult RecordReplay::record_;

TEST_F(RecordReplay, ARunKeepsEveryCaptureAndActionInTheTumLayout) {
  ASSERT_EQ(record_.exit_code, 0) << record_.err;
  const fs::path run = recorded();
  const recording::Reader reader(run.string());
  const nlohmann::json metrics = metricsOf(run);
  // Every capture is kept (the kept frames and any the pipeline dropped), one action per push.
  EXPECT_GE(reader.frameCount(), metrics["frames"].get<std::size_t>());
  EXPECT_EQ(lines(readFile(run / "rgb.txt")).size(), 3 + reader.frameCount());
  EXPECT_EQ(lines(readFile(run / "depth.txt")).size(), 3 + reader.frameCount());
  std::size_t pushes = 0;
  for (const auto& action : reader.actions()) pushes += action.type == recording::RecordedAction::Type::Push;
  EXPECT_EQ(int(pushes), pushesIn(run / "loops.csv"));
  EXPECT_EQ(reader.actions().front().frames_before, 1u);  // the first push follows the first capture
  // camera.yaml holds the sim camera: 0.8 m from (0, 0, 0.06) at 35 degrees, from -x.
  const double e = 35.0 * M_PI / 180.0;
  EXPECT_LT((reader.camera().T_W_C.translation() - Eigen::Vector3d(-0.8 * std::cos(e), 0.0, 0.06 + 0.8 * std::sin(e))).norm(),
            1e-9);
  EXPECT_EQ(reader.intrinsics().width, 640);
  EXPECT_DOUBLE_EQ(reader.intrinsics().fx, 525.0);
  // The ground truth at every capture, and the true mesh.
  ASSERT_TRUE(reader.hasTruth());
  EXPECT_EQ(reader.objectName(), "milk_box_blue");
  ASSERT_TRUE(reader.objectMesh());
  EXPECT_FALSE(reader.objectMesh()->faces.empty());
  // The truth when a frame was kept (truth_poses.csv) is the truth recorded at its capture.
  const auto kept_truth = posesOf(run / "truth_poses.csv");
  ASSERT_FALSE(kept_truth.empty());
  for (const auto& [key, pose] : kept_truth) {
    double nearest = 1e9;
    for (std::size_t i = 0; i < reader.frameCount(); ++i)
      nearest = std::min(nearest, (reader.truth(i).matrix() - pose.matrix()).cwiseAbs().maxCoeff());
    EXPECT_LT(nearest, 1e-7) << "loop " << key.first << " frame " << key.second;
  }
  EXPECT_NE(readFile(run / "aom.log").find("recorded " + std::to_string(reader.frameCount()) + " frames"),
            std::string::npos);
}

TEST_F(RecordReplay, AStrictReplayWithTheSamePluginsGoesThroughTheSameCapturesAndActions) {
  ASSERT_EQ(record_.exit_code, 0) << record_.err;
  const fs::path replayed = folder_->path() / "strict";
  const CommandResult replay = runAom("run tests/replay/configs/short_replay.yaml --set camera.recording=" +
                                      recorded().string() + " --out " + replayed.string());
  ASSERT_EQ(replay.exit_code, 0) << replay.err;
  const nlohmann::json original = metricsOf(recorded()), again = metricsOf(replayed);
  // Strict mode would have stopped the run at the first capture or action out of step.
  const auto rule = [](const nlohmann::json& m) {  // the reason without its voxel count
    const std::string reason = m["stop_reason"].get<std::string>();
    return reason.substr(0, reason.find(':'));
  };
  EXPECT_EQ(rule(again), rule(original));
  EXPECT_EQ(again["complete"], original["complete"]);
  EXPECT_EQ(again["loops"], original["loops"]);
  EXPECT_EQ(again["frames"], original["frames"]);
  EXPECT_EQ(readFile(replayed / "aom.log").find("replay (mode strict)"), std::string::npos);
  // The same ground truth (the recorded one) and, from frames equal up to the 0.2 mm depth
  // step, nearly the same estimated poses: the quantised depth moves single registrations by
  // hundredths of a degree, loop optimisation spreads that over the loop (largest gap measured:
  // 0.3 deg on one machine, 0.52 deg on a fresh clone of another).
  const auto truth = posesOf(recorded() / "truth_poses.csv"), replay_truth = posesOf(replayed / "truth_poses.csv");
  ASSERT_EQ(replay_truth.size(), truth.size());
  for (const auto& [key, pose] : truth)
    EXPECT_LT((replay_truth.at(key).matrix() - pose.matrix()).cwiseAbs().maxCoeff(), 1e-7);
  const auto poses = posesOf(recorded() / "poses.csv"), replay_poses = posesOf(replayed / "poses.csv");
  ASSERT_EQ(replay_poses.size(), poses.size());
  double worst_deg = 0, worst_mm = 0;
  for (const auto& [key, pose] : poses) {
    const Pose3 gap = pose.inverse() * replay_poses.at(key);
    worst_deg = std::max(worst_deg, Eigen::AngleAxisd(gap.linear()).angle() * 180 / M_PI);
    worst_mm = std::max(worst_mm, gap.translation().norm() * 1e3);
  }
  std::cout << "strict replay: " << poses.size() << " poses, largest difference to the recorded run " << worst_deg
            << " deg, " << worst_mm << " mm\n";
  EXPECT_LT(worst_deg, 1.0);
  EXPECT_LT(worst_mm, 2.0);
}

TEST_F(RecordReplay, AnotherRegistrationReplayedIsEvaluatedAgainstTheRecordedTruth) {
  ASSERT_EQ(record_.exit_code, 0) << record_.err;
  const fs::path variant = folder_->path() / "colored_icp";
  const CommandResult replay = runAom(
      "run configs/replay.yaml --set camera.recording=" + recorded().string() +
      " --set registration.plugin=colored_icp --set features.plugin=orb --set pipeline.map_voxel=0.006"
      " --set pipeline.loop_degrees=120 --set pipeline.max_loops=2 --set mesher.plugin=cgal_advancing_front --out " +
      variant.string());
  ASSERT_EQ(replay.exit_code, 0) << replay.err;
  const nlohmann::json metrics = metricsOf(variant);
  ASSERT_TRUE(metrics.contains("frame_errors")) << "no pose errors: the replay world gave no ground truth";
  EXPECT_EQ(metrics["frame_errors"].size(), metrics["frames"].get<std::size_t>());
  const double rotation = metrics["frame_rotation_deg_median"].get<double>();
  const double translation = metrics["frame_translation_mm_median"].get<double>();
  std::cout << "colored_icp on the recording: " << metrics["frames"] << " frames, median pose error " << rotation
            << " deg, " << translation << " mm (recorded run with icp_color_point_to_plane: "
            << metricsOf(recorded())["frame_rotation_deg_median"] << " deg, "
            << metricsOf(recorded())["frame_translation_mm_median"] << " mm)\n";
  EXPECT_LT(rotation, 3.0);
  EXPECT_LT(translation, 10.0);
  EXPECT_TRUE(metrics.contains("completeness_3mm"));
  EXPECT_NE(readFile(variant / "versions.yaml").find("colored_icp"), std::string::npos);
  // `aom eval` recomputes the same figures from the replay's folder and the recorded truth.
  const CommandResult eval = runAom("eval " + variant.string());
  ASSERT_EQ(eval.exit_code, 0) << eval.err;
  std::ostringstream expected;
  expected << "frame_rotation_deg_median: " << rotation;
  EXPECT_NE(eval.out.find(expected.str()), std::string::npos) << eval.out;
}

// Killed after its 4th checkpoint and resumed, a recording run ends with the
// recording an uninterrupted one writes: the appended lists are cut back to the
// checkpoint, the frames after it are captured and written again.
TEST_F(RecordReplay, AKilledRecordingResumesToTheRecordingOfAnUninterruptedRun) {
  ASSERT_EQ(record_.exit_code, 0) << record_.err;
  const fs::path killed = folder_->path() / "killed";
  const CommandResult first =
      runAom("run tests/replay/configs/short.yaml --record --halt-after-steps 4 --out " + killed.string());
  ASSERT_EQ(first.exit_code, 75) << first.err;
  const CommandResult rest = runAom("run --resume " + killed.string());
  ASSERT_EQ(rest.exit_code, 0) << rest.err;
  // The lists without their comment lines (the header names the folder) and the actions
  // without call_s (the wall time an arm call took).
  const auto content = [](const fs::path& file) {
    std::string kept;
    for (std::string line : lines(readFile(file))) {
      if (!line.empty() && line[0] == '#') continue;
      if (const auto at = line.find("\"call_s\":"); at != std::string::npos)
        line.erase(at, line.find(',', at) + 1 - at);
      kept += line + "\n";
    }
    return kept;
  };
  for (const char* file : {"rgb.txt", "depth.txt", "associations.txt", "actions.jsonl", "groundtruth.txt",
                           "motion_estimates.jsonl", "camera.yaml", "object_mesh.ply", "poses.csv"})
    EXPECT_EQ(content(killed / file), content(recorded() / file)) << file << " differs after resuming";
  EXPECT_EQ(lines(readFile(killed / "actions.jsonl")).size(), lines(readFile(recorded() / "actions.jsonl")).size());
  const recording::Reader reader(killed.string());
  for (std::size_t i = 0; i < reader.frameCount(); ++i) {
    char name[32];
    std::snprintf(name, sizeof name, "%06zu.png", i);
    EXPECT_EQ(readFile(killed / "rgb" / name), readFile(recorded() / "rgb" / name)) << name;
    EXPECT_EQ(readFile(killed / "depth" / name), readFile(recorded() / "depth" / name)) << name;
  }
}

TEST_F(RecordReplay, AReplayWithoutARecordingIsRefusedBeforeAnythingRuns) {
  const fs::path absent = folder_->path() / "absent";
  const CommandResult none = runAom("run configs/replay.yaml --set camera.recording=" + absent.string() + " --out " +
                                    (folder_->path() / "refused").string());
  EXPECT_EQ(none.exit_code, 1);
  EXPECT_NE(none.err.find("camera: instance 'camera' (plugin replay_camera from "), std::string::npos) << none.err;
  EXPECT_NE(none.err.find("configure failed: recording: recording '" + absent.string() +
                          "' is not a folder; give the run folder of `aom run --record`"),
            std::string::npos)
      << none.err;
  EXPECT_FALSE(fs::exists(folder_->path() / "refused" / "metrics.json"));
}

/// `record: true` in the config records as --record does (and is kept in the run's config.yaml).
TEST(RecordKey, RecordTrueInTheConfigWritesTheTumLayout) {
  TempFolder folder("record_key");
  const fs::path run = folder.path() / "run";
  const CommandResult result = runAom("run tests/replay/configs/short_recorded.yaml --out " + run.string());
  ASSERT_EQ(result.exit_code, 0) << result.err;
  for (const char* file : {"rgb.txt", "depth.txt", "associations.txt", "camera.yaml", "actions.jsonl", "groundtruth.txt"})
    EXPECT_TRUE(fs::is_regular_file(run / file)) << file;
  const recording::Reader reader(run.string());
  EXPECT_GE(reader.frameCount(), metricsOf(run)["frames"].get<std::size_t>());
  EXPECT_FALSE(fs::is_empty(run / "rgb"));
  EXPECT_FALSE(fs::is_empty(run / "depth"));
  EXPECT_NE(readFile(run / "config.yaml").find("\nrecord: true\n"), std::string::npos);
}

}  // namespace
}  // namespace aom::test
