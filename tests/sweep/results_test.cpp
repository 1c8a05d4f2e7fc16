// Aggregation on hand-made cell folders (cell.json + run/metrics.json), so
// that every number in results.csv, summary.csv and comparison.csv can be
// checked against a value worked out here.
#include <cmath>
#include <fstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "aom/sweep/report.hpp"
#include "aom/sweep/results.hpp"
#include "test_support.hpp"

namespace aom::sweep {
namespace {
namespace fs = std::filesystem;
using nlohmann::json;

/// 2 variants x 2 objects x 3 seeds, no runs behind them.
SweepPlan handMadePlan() {
  SweepPlan plan;
  plan.name = "hand_made";
  plan.source = "hand_made.yaml";
  plan.workdir = "/";
  plan.variants = {"base", "better"};
  plan.objects = {"box", "can"};
  plan.metrics = {"score", "complete", "absent_metric"};
  plan.baseline = "base";
  for (const auto& v : plan.variants)
    for (const auto& o : plan.objects)
      for (std::uint64_t s = 1; s <= 3; ++s) {
        Cell c;
        c.index = plan.cells.size();
        c.id = v + "__" + o + "__s" + std::to_string(s);
        c.variant = v;
        c.object = o;
        c.seed = s;
        c.arguments = {"run", "x.yaml", "--seed", std::to_string(s)};
        plan.cells.push_back(c);
      }
  return plan;
}

void writeCell(const fs::path& out, const Cell& cell, CellStatus status, const json& metrics) {
  const fs::path folder = cellFolder(out, cell);
  fs::create_directories(runFolder(folder));
  CellRecord record;
  record.id = cell.id;
  record.index = cell.index;
  record.status = status;
  record.exit_code = status == CellStatus::Ok ? 0 : 1;
  record.arguments = cell.arguments;
  record.git_revision = "abc123";
  record.wall_s = 1.5;
  record.log_tail = {"first line", "last line, with a comma"};
  writeCellRecord(folder, record);
  if (!metrics.is_null()) std::ofstream(runFolder(folder) / "metrics.json") << metrics.dump(2);
}

/// score = seed (+ 10 on the can; + seed / 10 for `better`); better__can__s3 failed.
void writeHandMadeCells(const fs::path& out, const SweepPlan& plan) {
  for (const auto& cell : plan.cells) {
    if (cell.id == "better__can__s3") {
      writeCell(out, cell, CellStatus::Failed, nullptr);
      continue;
    }
    const double score = double(cell.seed) + (cell.object == "can" ? 10 : 0) + (cell.variant == "better" ? cell.seed / 10.0 : 0);
    json m{{"score", score},
           {"complete", cell.seed != 2},
           {"stop_reason", "done, for a reason"},
           {"stage_seconds", {{"features.detect", 0.25}}},
           {"loop_closure", json::array({{{"loop", 1}, {"after_deg", 0.5}}})},
           {"frame_errors", json::array()}};
    for (int i = 0; i < 20; ++i) m["frame_errors"].push_back({{"frame", i}});
    writeCell(out, cell, CellStatus::Ok, m);
  }
}

class HandMadeSweep : public ::testing::Test {
 protected:
  void SetUp() override {
    plan = handMadePlan();
    writeHandMadeCells(folder.path(), plan);
    collected = collectAndWrite(plan, folder.path());
  }
  const SummaryRow& summary(const std::string& variant, const std::string& object, const std::string& metric) {
    for (const auto& r : collected.summary)
      if (r.variant == variant && r.object == object && r.metric == metric) return r;
    throw std::runtime_error("no summary row " + variant + "/" + object + "/" + metric);
  }
  const ComparisonRow& comparison(const std::string& object, const std::string& metric) {
    for (const auto& r : collected.comparisons)
      if (r.object == object && r.metric == metric) return r;
    throw std::runtime_error("no comparison row " + object + "/" + metric);
  }
  test::TempFolder folder{"sweep_results"};
  SweepPlan plan;
  Collected collected;
};

TEST_F(HandMadeSweep, CountsCellsAndWarnsAboutMissingMetrics) {
  EXPECT_EQ(collected.ok, 11u);
  EXPECT_EQ(collected.failed, 1u);
  EXPECT_EQ(collected.not_finished, 0u);
  ASSERT_EQ(collected.warnings.size(), 1u);
  EXPECT_NE(collected.warnings[0].find("metric 'absent_metric' is in no cell's metrics.json"), std::string::npos)
      << collected.warnings[0];
}

TEST_F(HandMadeSweep, ResultsCsvHasOneRowPerCellAndEveryFlattenedKey) {
  const auto rows = test::lines(test::readFile(folder.path() / "results.csv"));
  ASSERT_EQ(rows.size(), 13u);
  EXPECT_EQ(rows[0],
            "index,cell,variant,object,seed,repeat,status,exit_code,signal,cell_wall_s,attempt,git_revision,complete,"
            "frame_errors.count,loop_closure.1.after_deg,loop_closure.1.loop,score,stage_seconds.features.detect,stop_reason");
  EXPECT_EQ(rows[1], "0,base__box__s1,base,box,1,1,ok,0,,1.5,1,abc123,true,20,0.5,1,1.0,0.25,\"done, for a reason\"");
  EXPECT_EQ(rows[12], "11,better__can__s3,better,can,3,1,failed,1,,1.5,1,abc123,,,,,,,");
}

TEST_F(HandMadeSweep, SummaryHasExactMeansAndSuccessRates) {
  const SummaryRow& box = summary("base", "box", "score");  // 1, 2, 3
  EXPECT_EQ(box.n, 3u);
  EXPECT_DOUBLE_EQ(box.mean, 2.0);
  EXPECT_DOUBLE_EQ(box.sd, 1.0);
  EXPECT_DOUBLE_EQ(box.median, 2.0);
  EXPECT_LE(box.ci_low, box.mean);
  EXPECT_GE(box.ci_high, box.mean);
  EXPECT_GE(box.ci_low, 1.0);
  EXPECT_LE(box.ci_high, 3.0);
  const SummaryRow& all = summary("base", kAllObjects, "score");  // 1, 2, 3, 11, 12, 13
  EXPECT_DOUBLE_EQ(all.mean, 7.0);
  EXPECT_EQ(all.runs, 6u);
  const SummaryRow& failed = summary("better", "can", "score");  // 11.1, 12.2 and a failed cell
  EXPECT_EQ(failed.runs, 3u);
  EXPECT_EQ(failed.succeeded, 2u);
  EXPECT_EQ(failed.n, 2u);
  EXPECT_DOUBLE_EQ(failed.successRate(), 2.0 / 3);
  EXPECT_DOUBLE_EQ(failed.mean, (11.1 + 12.2) / 2);
  const SummaryRow& complete = summary("base", kAllObjects, "complete");  // booleans count as 1 / 0: 4 of 6
  EXPECT_DOUBLE_EQ(complete.mean, 4.0 / 6);
  const SummaryRow& absent = summary("base", kAllObjects, "absent_metric");
  EXPECT_EQ(absent.n, 0u);
  EXPECT_TRUE(std::isnan(absent.mean));
}

TEST_F(HandMadeSweep, ComparisonsPairTheSameObjectAndSeed) {
  // better - base = seed / 10 on 5 pairs (the failed cell's pair is left out):
  // 0.1, 0.2, 0.3 (box) and 0.1, 0.2 (can), all positive: only the all-plus
  // sign assignment reaches W+ = 1 + ... + 5 = 15, so p = 2 / 32.
  const ComparisonRow& all = comparison(kAllObjects, "score");
  EXPECT_EQ(all.baseline, "base");
  EXPECT_EQ(all.variant, "better");
  EXPECT_EQ(all.pairs, 5u);
  EXPECT_NEAR(all.mean_difference, 0.9 / 5, 1e-12);
  EXPECT_DOUBLE_EQ(all.wilcoxon.w_plus, 15);
  EXPECT_DOUBLE_EQ(all.wilcoxon.p_value, 2.0 / 32);
  EXPECT_GT(all.ci_low, 0.0);
  const ComparisonRow& box = comparison("box", "score");
  EXPECT_EQ(box.pairs, 3u);
  EXPECT_DOUBLE_EQ(box.wilcoxon.p_value, 0.25);  // n = 3 all positive: 2 / 8
  const ComparisonRow& complete = comparison(kAllObjects, "complete");  // same value in every pair
  EXPECT_EQ(complete.wilcoxon.n_nonzero, 0u);
  EXPECT_DOUBLE_EQ(complete.wilcoxon.p_value, 1.0);
  EXPECT_EQ(complete.ci_low, 0.0);
  EXPECT_EQ(complete.ci_high, 0.0);
}

TEST_F(HandMadeSweep, CollectingTwiceWritesIdenticalFiles) {
  const std::string results = test::readFile(folder.path() / "results.csv");
  const std::string summary_csv = test::readFile(folder.path() / "summary.csv");
  const std::string comparison_csv = test::readFile(folder.path() / "comparison.csv");
  const std::string report = test::readFile(folder.path() / "sweep_report.html");
  collectAndWrite(plan, folder.path());
  EXPECT_EQ(test::readFile(folder.path() / "results.csv"), results);
  EXPECT_EQ(test::readFile(folder.path() / "summary.csv"), summary_csv);
  EXPECT_EQ(test::readFile(folder.path() / "comparison.csv"), comparison_csv);
  EXPECT_EQ(test::readFile(folder.path() / "sweep_report.html"), report);
}

TEST_F(HandMadeSweep, ReportIsSelfContainedWithAPlotPerMetricAndTheFailedCell) {
  const std::string html = test::readFile(folder.path() / "sweep_report.html");
  std::size_t plots = 0;
  for (std::size_t at = html.find("<svg"); at != std::string::npos; at = html.find("<svg", at + 1)) ++plots;
  EXPECT_EQ(plots, plan.metrics.size());
  EXPECT_EQ(html.find("<script"), std::string::npos);
  EXPECT_EQ(html.find("src="), std::string::npos);  // nothing fetched
  // Links only into the sweep's own folder: each finished cell's run report and each cell's log.
  std::size_t reports = 0;
  for (std::size_t at = html.find("href='"); at != std::string::npos; at = html.find("href='", at + 1)) {
    const std::string target = html.substr(at + 6, html.find('\'', at + 6) - at - 6);
    EXPECT_EQ(target.rfind("cells/", 0), 0u) << target;
    reports += target.size() > 16 && target.compare(target.size() - 16, 16, "/run/report.html") == 0;
  }
  EXPECT_GT(reports, 0u);
  EXPECT_NE(html.find("better__can__s3"), std::string::npos);
  EXPECT_NE(html.find("last line, with a comma"), std::string::npos);  // the failed cell's log tail
}

// The report's attributes are single-quoted: a label with an apostrophe must
// not end one (the sweep report had its own escaping, without ').
TEST(SweepReport, LabelsAreEscapedForAttributesQuotedEitherWay) {
  SweepPlan plan;
  plan.name = "quoted";
  plan.variants = {"it's <new> & \"better\""};
  plan.objects = {"can"};
  plan.metrics = {"score"};
  plan.baseline = plan.variants.front();
  const std::string html = sweepReportHtml(plan, Collected{});
  EXPECT_EQ(html.find("it's"), std::string::npos);
  EXPECT_EQ(html.find("<new>"), std::string::npos);
  EXPECT_NE(html.find("it&#39;s &lt;new&gt; &amp; &quot;better&quot;"), std::string::npos);
}

TEST(SweepResults, NumbersRoundTripAndCsvFieldsAreQuoted) {
  EXPECT_EQ(formatNumber(0.1), "0.1");
  EXPECT_EQ(formatNumber(1.0 / 3), "0.3333333333333333");
  EXPECT_EQ(std::stod(formatNumber(1.0 / 3)), 1.0 / 3);
  EXPECT_EQ(formatNumber(std::nan("")), "");
  EXPECT_EQ(csvField("plain"), "plain");
  EXPECT_EQ(csvField("a,b"), "\"a,b\"");
  EXPECT_EQ(csvField("say \"hi\""), "\"say \"\"hi\"\"\"");
}

TEST(SweepResults, FlattenJoinsObjectsAndIndexesShortArrays) {
  const auto flat = flattenMetrics(json::parse(R"({"a": {"b": 1, "c": [true, "x"]}, "long": [1,2,3,4,5,6,7,8,9]})"));
  ASSERT_EQ(flat.size(), 4u);
  EXPECT_EQ(flat.at("a.b").text, "1");
  EXPECT_EQ(flat.at("a.c.1").kind, MetricValue::Kind::Bool);
  EXPECT_EQ(flat.at("a.c.2").text, "x");
  EXPECT_EQ(flat.at("long.count").number, 9);
}

}  // namespace
}  // namespace aom::sweep
