#pragma once
// Aggregation of a sweep's cells: results.csv (one row per cell), summary.csv
// (per variant, and per variant x object: mean, sd, bootstrap CI, success
// rate), comparison.csv (each variant against the baseline, paired over the
// same object, seed and repeat: mean difference with a bootstrap CI and a
// Wilcoxon signed-rank p-value) and sweep_report.html.
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "aom/sweep/cell_record.hpp"
#include "aom/sweep/plan.hpp"
#include "aom/sweep/statistics.hpp"

namespace aom::sweep {

struct MetricValue {
  enum class Kind { Number, Bool, Text } kind = Kind::Text;
  double number = 0;  ///< Number, or 1/0 for Bool
  std::string text;   ///< as written to CSV: shortest round-trip number, true/false, or the string
};

/// metrics.json flattened: nested objects join keys with '.', short arrays
/// (up to 8 items, e.g. loop_closure) index their items from 1, longer ones
/// (per-frame errors) give only KEY.count; the values stay in metrics.json.
std::map<std::string, MetricValue> flattenMetrics(const nlohmann::json& metrics);

struct CellResult {
  const Cell* cell = nullptr;
  CellStatus status = CellStatus::NotRun;
  std::optional<CellRecord> record;
  std::map<std::string, MetricValue> metrics;  ///< of finished cells only
  bool finished() const { return status == CellStatus::Ok; }
  std::optional<double> number(const std::string& metric) const;
};

std::vector<CellResult> collectCells(const SweepPlan& plan, const std::filesystem::path& out);

inline constexpr const char* kAllObjects = "all";

struct SummaryRow {
  std::string variant, object, metric;  ///< object "all": every object pooled
  std::size_t runs = 0, succeeded = 0;  ///< cells, and cells that finished
  std::size_t n = 0;                    ///< finished cells with this metric
  double mean = 0, sd = 0, ci_low = 0, ci_high = 0, median = 0, min = 0, max = 0;
  double successRate() const { return runs ? double(succeeded) / double(runs) : 0.0; }
};

struct ComparisonRow {
  std::string metric, object, baseline, variant;
  std::size_t pairs = 0;  ///< (object, seed, repeat) where both finished with the metric
  double baseline_mean = 0, variant_mean = 0;
  double mean_difference = 0, ci_low = 0, ci_high = 0, median_difference = 0;  ///< variant - baseline
  WilcoxonResult wilcoxon;
};

std::vector<SummaryRow> summarise(const SweepPlan& plan, const std::vector<CellResult>& cells);
std::vector<ComparisonRow> compareWithBaseline(const SweepPlan& plan, const std::vector<CellResult>& cells);

std::string resultsCsv(const SweepPlan& plan, const std::vector<CellResult>& cells);
std::string summaryCsv(const std::vector<SummaryRow>& rows);
std::string comparisonCsv(const std::vector<ComparisonRow>& rows);

struct Collected {
  std::vector<CellResult> cells;
  std::vector<SummaryRow> summary;
  std::vector<ComparisonRow> comparisons;
  std::vector<std::string> warnings;  ///< metrics found nowhere, cells not run, mixed revisions
  std::size_t ok = 0, failed = 0, timed_out = 0, not_finished = 0;
};

/// Reads every cell and writes results.csv, summary.csv, comparison.csv and
/// sweep_report.html into `out` (each atomically).
Collected collectAndWrite(const SweepPlan& plan, const std::filesystem::path& out);

/// A double as the shortest text that reads back to the same value; "" for NaN.
std::string formatNumber(double value);
/// One CSV field, quoted when it holds a comma, a quote or a line break.
std::string csvField(const std::string& text);

}  // namespace aom::sweep
