// `aom report` and `aom compare` on the run folders of a two-cell sweep (the
// ctest fixture report.fixture_folders, tests/report/make_fixture_folders.sh):
// the page is rebuilt byte for byte from a folder, holds the summary first and
// nothing fetched, degrades to what an older folder records, and the
// comparison prints each run's own figures side by side.
#include <array>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <sstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "test_support.hpp"

namespace aom::test {
namespace {
namespace fs = std::filesystem;

const fs::path kFixture = AOM_REPORT_FIXTURE_DIR;
const fs::path kMilkRun = kFixture / "sweep" / "cells" / "default__milk_box_blue__s3" / "run";
const fs::path kCerealRun = kFixture / "sweep" / "cells" / "default__cereal_box__s3" / "run";
const fs::path kTwoLoopRun = kFixture / "two_loops";

/// A copy of a fixture run at TEMP/CELL/run, so its page names it as aom run did.
fs::path copyOfRun(const TempFolder& temp, const fs::path& run) {
  const fs::path copy = temp.path() / run.parent_path().filename() / "run";
  fs::create_directories(copy.parent_path());
  fs::copy(run, copy, fs::copy_options::recursive);
  return copy;
}

std::size_t count(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

nlohmann::json metricsOf(const fs::path& run) {
  nlohmann::json metrics;
  std::ifstream(run / "metrics.json") >> metrics;
  return metrics;
}

TEST(ReportCommand, RewritesTheRunsOwnPageByteForByte) {
  ASSERT_TRUE(fs::exists(kMilkRun / "report.html")) << "the fixture report.fixture_folders did not run";
  TempFolder temp("report_same");
  const fs::path run = copyOfRun(temp, kMilkRun);
  const std::string written_by_run = readFile(run / "report.html");
  fs::remove(run / "report.html");
  const CommandResult first = runAom("report " + run.string());
  ASSERT_EQ(first.exit_code, 0) << first.err;
  EXPECT_NE(first.out.find("report.html"), std::string::npos) << first.out;
  EXPECT_TRUE(readFile(run / "report.html") == written_by_run) << "aom report differs from the page aom run wrote";
  ASSERT_EQ(runAom("report " + run.string()).exit_code, 0);
  EXPECT_TRUE(readFile(run / "report.html") == written_by_run) << "a second aom report differs";
}

TEST(ReportCommand, RefusesAFolderWithoutMetricsNamingTheFileAndTheFix) {
  TempFolder temp("report_refused");
  const CommandResult none = runAom("report " + temp.path().string());
  EXPECT_EQ(none.exit_code, 2);
  EXPECT_NE(none.err.find((temp.path() / "metrics.json").string() + " is missing"), std::string::npos) << none.err;
  EXPECT_NE(none.err.find("aom run --resume " + temp.path().string()), std::string::npos) << none.err;
  std::ofstream(temp.path() / "metrics.json") << "{ not json";
  const CommandResult broken = runAom("report " + temp.path().string());
  EXPECT_EQ(broken.exit_code, 2);
  EXPECT_NE(broken.err.find("metrics.json: not valid JSON"), std::string::npos) << broken.err;
}

TEST(RunReport, PutsTheSummaryFirstAndFetchesNothing) {
  const std::string page = readFile(kMilkRun / "report.html");
  const nlohmann::json metrics = metricsOf(kMilkRun);
  const std::size_t card = page.find("class=card"), viewer = page.find("id='aom-viewer'"),
                    table1 = page.find("the method's Table 1"), plots = page.find("id='plots'");
  ASSERT_NE(card, std::string::npos);
  EXPECT_LT(card, viewer);
  EXPECT_LT(viewer, table1);
  EXPECT_LT(table1, plots);
  std::ostringstream fscore;
  fscore << std::fixed << std::setprecision(3) << metrics["fscore_3mm"].get<double>();
  EXPECT_NE(page.find("<b>" + fscore.str() + "</b><span>F-score at 3 mm"), std::string::npos) << fscore.str();
  for (const char* remote : {"src='http", "src=\"http", "href='http", "href=\"http", "import(", "fetch("})
    EXPECT_EQ(page.find(remote), std::string::npos) << remote;
  EXPECT_EQ(count(page, "<script>"), 1u) << "one inline script: the bundled viewer";
  EXPECT_NE(page.find("<a href='metrics.json'>"), std::string::npos);
  EXPECT_EQ(page.find("\"rotation_deg\""), std::string::npos) << "metrics.json's per-frame errors are dumped";
  EXPECT_GE(count(page, "<svg"), 8u);
  EXPECT_NE(page.find("<title>"), std::string::npos);
}

TEST(RunReport, FoldsLongNotesAndScrollsWideTables) {
  const std::string page = readFile(kMilkRun / "report.html");
  const std::size_t tasks = page.find("(<a href='tasks.csv'>tasks.csv</a>");
  ASSERT_NE(tasks, std::string::npos);
  const std::size_t table = page.find("<div class=scroll><table>", tasks);
  ASSERT_NE(table, std::string::npos);
  const std::string rows = page.substr(table, page.find("</table>", table) - table);
  EXPECT_GT(count(rows, "<details><summary>"), 0u) << "tasks.csv's notes are not folded";
  EXPECT_EQ(count(page, "<table"), count(page, "<div class=scroll><table")) << "a table outside a scrolling box";
}

TEST(RunReport, KeepsTheViewerWithinItsPointBudget) {
  const std::string page = readFile(kMilkRun / "report.html");
  const std::size_t at = page.find("<script type='application/json' id='aom-viewer-data'>");
  ASSERT_NE(at, std::string::npos);
  const std::size_t start = page.find('>', at) + 1;
  const nlohmann::json data = nlohmann::json::parse(page.substr(start, page.find("</script>", start) - start));
  const std::size_t points = data["points"]["xyz"].get<std::string>().size() / 4 * 3 / 6;  // base64 of int16 x 3
  EXPECT_EQ(points, std::size_t(metricsOf(kMilkRun)["model_points"].get<int>()));
  EXPECT_LE(points, 30000u);
  EXPECT_TRUE(data["points"].contains("distance")) << "a simulated run colours by distance to the truth";
  EXPECT_TRUE(data.contains("obb"));
  EXPECT_TRUE(data.contains("mesh"));
}

TEST(RunReport, AnOlderFolderGetsThePlotsItsFilesAllow) {
  TempFolder temp("report_older");
  const fs::path run = copyOfRun(temp, kMilkRun);
  for (const char* file : {"steps.csv", "obb_model.json", "model_truth_distance.ply", "model_loops.ply"})
    fs::remove(run / file);
  const CommandResult result = runAom("report " + run.string());
  ASSERT_EQ(result.exit_code, 0) << result.err;
  const std::string page = readFile(run / "report.html");
  EXPECT_NE(page.find("keypoint inliers not recorded in this folder (steps.csv"), std::string::npos);
  EXPECT_NE(page.find("Registration fitness per push step"), std::string::npos);
  EXPECT_NE(page.find("no obb_model.json: no box drawn"), std::string::npos);
  EXPECT_EQ(page.find("colour: distance to the truth"), std::string::npos);
  EXPECT_EQ(page.find("value='loop'"), std::string::npos) << "offered by loop without model_loops.ply";
}

/// The number after `key` in a PLY header ("element vertex ").
long headerCount(const std::string& ply, const std::string& key) {
  const std::size_t at = ply.find(key);
  return at == std::string::npos ? -1 : std::stol(ply.substr(at + key.size()));
}

// aom run's model_loops.ply on a two-loop run: a label a model.ply point, both
// loops among them, and the page colours by them.
TEST(RunReport, ATwoLoopRunLabelsEveryModelPointWithItsLoop) {
  ASSERT_EQ(metricsOf(kTwoLoopRun)["loops"].get<int>(), 2) << "the fixture's run (" << kTwoLoopRun << ") made no second loop";
  const std::string labels = readFile(kTwoLoopRun / "model_loops.ply");
  const long points = headerCount(readFile(kTwoLoopRun / "model.ply"), "element vertex ");
  ASSERT_GT(points, 1000);
  EXPECT_EQ(headerCount(labels, "element vertex "), points) << "not a label a model.ply point";
  ASSERT_NE(labels.find("property uchar loop\nend_header\n"), std::string::npos);
  const std::string data = labels.substr(labels.find("end_header\n") + 11);
  ASSERT_EQ(long(data.size()), points);
  std::array<long, 3> per_loop{};
  for (const char c : data) {
    ASSERT_LE(std::uint8_t(c), 2) << "a label beyond the run's two loops";
    ++per_loop[std::uint8_t(c)];
  }
  std::cout << "labels: " << per_loop[1] << " loop 1, " << per_loop[2] << " loop 2, " << per_loop[0] << " none\n";
  EXPECT_GT(per_loop[1], points / 2) << "loop 1 saw most of the box";
  EXPECT_GT(per_loop[2], points / 50) << "the face loop 1 stood on is loop 2's";
  EXPECT_LT(per_loop[0], points / 100) << "points near no loop's frames";
  const std::string page = readFile(kTwoLoopRun / "report.html");
  EXPECT_NE(page.find("<option value='loop'>"), std::string::npos);
  EXPECT_NE(page.find("data-aom-loop='2' data-aom-points='" + std::to_string(per_loop[2]) + "'"), std::string::npos);
}

TEST(CompareCommand, PrintsEachRunsFiguresSideBySideAndWritesOnePage) {
  TempFolder temp("compare");
  const fs::path page = temp.path() / "milk_vs_cereal.html";
  const CommandResult result =
      runAom("compare " + kMilkRun.string() + " " + kCerealRun.string() + " --out " + page.string());
  ASSERT_EQ(result.exit_code, 0) << result.err;
  const std::vector<std::string> out = lines(result.out);
  ASSERT_GE(out.size(), 10u) << result.out;
  EXPECT_NE(out[0].find("default__milk_box_blue__s3/run"), std::string::npos) << out[0];
  EXPECT_LT(out[0].find("default__milk_box_blue__s3/run"), out[0].find("default__cereal_box__s3/run")) << out[0];
  std::ostringstream milk, cereal;
  milk << std::fixed << std::setprecision(4) << metricsOf(kMilkRun)["fscore_3mm"].get<double>();
  cereal << std::fixed << std::setprecision(4) << metricsOf(kCerealRun)["fscore_3mm"].get<double>();
  bool found = false;
  for (const auto& line : out)
    if (line.rfind("F-score 3 mm", 0) == 0) {
      found = true;
      EXPECT_NE(line.find(milk.str()), std::string::npos) << line;
      EXPECT_LT(line.find(milk.str()), line.rfind(cereal.str())) << line;
    }
  EXPECT_TRUE(found) << result.out;
  const std::string html = readFile(page);
  const std::string relative = fs::relative(kMilkRun / "report.html", temp.path()).generic_string();
  EXPECT_NE(html.find("<a href='" + relative + "'>"), std::string::npos) << relative;
  EXPECT_GE(count(html, "<svg"), 4u);
}

TEST(CompareCommand, RefusesAnOutputFolderThatDoesNotExist) {
  TempFolder temp("compare_refused");
  const fs::path page = temp.path() / "absent" / "compare.html";
  const CommandResult result =
      runAom("compare " + kMilkRun.string() + " " + kCerealRun.string() + " --out " + page.string());
  EXPECT_EQ(result.exit_code, 2);
  EXPECT_NE(result.err.find("does not exist"), std::string::npos) << result.err;
  EXPECT_TRUE(result.out.empty()) << "nothing printed before the refusal";
}

TEST(SweepReport, LinksEveryFinishedCellsReport) {
  const std::string page = readFile(kFixture / "sweep" / "sweep_report.html");
  for (const char* cell : {"default__milk_box_blue__s3", "default__cereal_box__s3"}) {
    const std::string link = std::string("cells/") + cell + "/run/report.html";
    EXPECT_NE(page.find("href='" + link + "'"), std::string::npos) << link;
    EXPECT_TRUE(fs::exists(kFixture / "sweep" / link)) << link;
  }
  EXPECT_NE(page.find("quartiles"), std::string::npos);
  EXPECT_LT(page.find("class=card"), page.find("<svg"));
}

}  // namespace
}  // namespace aom::test
