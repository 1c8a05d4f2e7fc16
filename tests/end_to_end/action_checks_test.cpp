// The camera's verdicts on the arm's actions, through `aom run`, with the
// physics doing the damage: mujoco_world's test_disturbance moves the object
// behind the arm's back while the arm reports its action as done. The arm
// senses only contact and grip, so every verdict here comes from the camera
// (verdicts.csv); the figures come from metrics.json, computed against the
// truth after the run.
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "test_support.hpp"

namespace aom::test {
namespace {
namespace fs = std::filesystem;


std::string fileText(const fs::path& file) {
  std::ifstream in(file);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

nlohmann::json metricsOf(const fs::path& run) {
  nlohmann::json metrics;
  std::ifstream(run / "metrics.json") >> metrics;
  return metrics;
}

/// The verdicts.csv rows whose verdict column is `verdict`.
std::vector<std::string> rowsWithVerdict(const fs::path& run, const std::string& verdict) {
  std::vector<std::string> rows;
  std::istringstream lines(fileText(run / "verdicts.csv"));
  for (std::string line; std::getline(lines, line);)
    if (line.find("," + verdict + ",") != std::string::npos) rows.push_back(line);
  return rows;
}

TEST(ActionChecks, AnObjectTippedBetweenTwoPushesIsSeenByTheCameraWhileTheArmReportsPushed) {
  TempFolder folder("tipped");
  const fs::path out = folder.path() / "run";
  const CommandResult result = runAom(kFastDefaultRun +
                                      "--set pipeline.max_loops=1 --set world.test_disturbance=tip "
                                      "--set world.test_disturbance_after=5 --out " + out.string());
  ASSERT_EQ(result.exit_code, 0) << result.err;
  const std::vector<std::string> tipped = rowsWithVerdict(out, "tipped");
  ASSERT_EQ(tipped.size(), 1u) << fileText(out / "verdicts.csv");
  EXPECT_EQ(tipped[0].rfind("1,push 5,tipped,", 0), 0u) << tipped[0];
  EXPECT_NE(tipped[0].find(",pushed,"), std::string::npos) << "the arm reported the push as done: " << tipped[0];
  EXPECT_EQ(rowsWithVerdict(out, "ok").size(), 4u) << "the four pushes before it were judged sound";
  EXPECT_NE(fileText(out / "aom.log").find("the camera sees that the push tipped"), std::string::npos);
}

TEST(ActionChecks, AnObjectPushedOutOfTheWorkspaceIsLostToTheSegmenter) {
  TempFolder folder("lost");
  const fs::path out = folder.path() / "run";
  const CommandResult result = runAom(kFastDefaultRun +
                                      "--set world.test_disturbance=off_table --set world.test_disturbance_after=3 "
                                      "--out " + out.string());
  ASSERT_EQ(result.exit_code, 0) << result.err;
  const nlohmann::json metrics = metricsOf(out);
  EXPECT_FALSE(metrics["complete"].get<bool>());
  EXPECT_NE(metrics["stop_reason"].get<std::string>().find("object lost"), std::string::npos) << metrics["stop_reason"];
  const std::vector<std::string> lost = rowsWithVerdict(out, "object lost");
  ASSERT_EQ(lost.size(), 1u) << fileText(out / "verdicts.csv");
  EXPECT_EQ(lost[0].rfind("1,push 3,", 0), 0u) << lost[0];
}

// A first loop that ends before it could be closed still leaves its model
// judged against the truth: the frames it kept have their true poses in
// truth_poses.csv, and no frame error stands in for the poses never estimated.
TEST(ActionChecks, AFirstLoopLostEarlyIsStillEvaluatedAgainstTheTruth) {
  TempFolder folder("lost_early");
  const fs::path out = folder.path() / "run";
  const CommandResult result = runAom(kFastDefaultRun +
                                      "--set world.test_disturbance=off_table --set world.test_disturbance_after=1 "
                                      "--out " + out.string());
  ASSERT_EQ(result.exit_code, 0) << result.err;
  const nlohmann::json metrics = metricsOf(out);
  EXPECT_NE(metrics["stop_reason"].get<std::string>().find("stopped in loop 1"), std::string::npos)
      << metrics["stop_reason"];
  ASSERT_TRUE(metrics.contains("completeness_3mm")) << metrics.dump();
  EXPECT_GT(metrics["completeness_3mm"].get<double>(), 0.1) << "one view of the box";
  EXPECT_LT(metrics["completeness_3mm"].get<double>(), 0.9);
  EXPECT_GT(metrics["precision_3mm"].get<double>(), 0.9) << "what it saw lies on the box";
  EXPECT_TRUE(metrics["frame_errors"].empty());
  EXPECT_FALSE(metrics.contains("frame_rotation_deg_median"));
  EXPECT_NE(fileText(out / "truth_poses.csv").find("\n1,0,"), std::string::npos) << fileText(out / "truth_poses.csv");
}

// After the arm has put the box on the side it was asked for, the world turns
// it a quarter turn about the table's x axis: it stands on its end. The
// camera finds that the intended stance cannot be (it would fill space the
// camera sees through), finds the one it is in, the next loop goes on from
// there, and the model is still complete.
TEST(ActionChecks, ASupportChangeThatLandsOnAnotherSideIsRecognisedAndTheModelIsStillComplete) {
  TempFolder folder("other_side");
  const fs::path out = folder.path() / "run";
  const CommandResult result = runAom(kFastDefaultRun +
                                      "--set pipeline.max_loops=3 --set world.test_disturbance=tip "
                                      "--set world.test_disturbance_axis=x --set world.test_disturbance_on=support_change "
                                      "--out " + out.string());
  ASSERT_EQ(result.exit_code, 0) << result.err;
  const std::vector<std::string> landed = rowsWithVerdict(out, "landed on another side");
  ASSERT_EQ(landed.size(), 1u) << fileText(out / "verdicts.csv");
  EXPECT_NE(landed[0].find("+Y is down"), std::string::npos) << "the quarter turn about x stands the box on its end: "
                                                             << landed[0];
  const nlohmann::json metrics = metricsOf(out);
  std::cout << "loops " << metrics["loops"] << ", complete " << metrics["complete"] << ", completeness at 3 mm "
            << metrics["completeness_3mm"] << ", F-score " << metrics["fscore_3mm"] << "\n";
  EXPECT_TRUE(metrics["complete"].get<bool>()) << metrics["stop_reason"];
  EXPECT_GE(metrics["completeness_3mm"].get<double>(), 0.95);
  EXPECT_GE(metrics["fscore_3mm"].get<double>(), 0.95);
}

// faulty_arm drops every grasp (drop_rate 1) from a random height: the arm
// reports only what its load cell felt ("grasp slipped"). After each failed
// call the camera looks where the object now stands, so the next task is
// planned on the object where it fell, and a drop that turned it onto another
// face is taken as the support change. Loop 1 alone models about half of the
// box (completeness ~0.5 at 3 mm), a second loop on a wrongly judged stance
// far less than the thresholds below.
TEST(ActionChecks, AfterAGraspThatDroppedTheObjectTheCameraSaysWhereItStands) {
  TempFolder folder("dropped_grasp");
  const fs::path out = folder.path() / "run";
  const CommandResult result =
      runAom("run configs/faults.yaml --set arm.drop_rate=1 --set pipeline.max_loops=2 --out " + out.string());
  ASSERT_EQ(result.exit_code, 0) << result.err;
  std::istringstream lines(fileText(out / "verdicts.csv"));
  std::vector<std::string> rows;
  for (std::string line; std::getline(lines, line);) rows.push_back(line);
  int failed = 0;
  for (std::size_t i = 0; i < rows.size(); ++i) {
    if (rows[i].find(",arm failed,") == std::string::npos || rows[i].find(",support change ") == std::string::npos)
      continue;
    ++failed;
    const std::string action = rows[i].substr(0, rows[i].find(",arm failed,"));
    ASSERT_LT(i + 1, rows.size()) << "no camera verdict after " << rows[i];
    EXPECT_EQ(rows[i + 1].rfind(action + ",", 0), 0u) << "the camera's verdict on the same action follows "
                                                        << rows[i] << "\n" << rows[i + 1];
    EXPECT_EQ(rows[i + 1].find(",arm failed,"), std::string::npos) << rows[i + 1];
  }
  EXPECT_GE(failed, 1) << fileText(out / "verdicts.csv");
  EXPECT_NE(fileText(out / "faults.jsonl").find("\"fault\":\"grasp_drop\""), std::string::npos);
  const nlohmann::json metrics = metricsOf(out);
  std::cout << "loops " << metrics["loops"] << ", completeness at 3 mm " << metrics["completeness_3mm"] << ", F-score "
            << metrics["fscore_3mm"] << ", " << metrics["stop_reason"] << "\n";
  EXPECT_EQ(metrics["loops"].get<int>(), 2) << metrics["stop_reason"];
  EXPECT_GE(metrics["completeness_3mm"].get<double>(), 0.7);
  EXPECT_GE(metrics["fscore_3mm"].get<double>(), 0.7);
}

}  // namespace
}  // namespace aom::test
