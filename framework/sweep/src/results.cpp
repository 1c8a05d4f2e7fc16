#include "aom/sweep/results.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <set>
#include <sstream>

#include "aom/core/diagnostics.hpp"
#include "aom/sweep/report.hpp"

namespace aom::sweep {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

constexpr std::size_t kMaxFlattenedArray = 8;

void flattenInto(const json& value, const std::string& key, std::map<std::string, MetricValue>& out) {
  if (value.is_object()) {
    for (const auto& [k, v] : value.items()) flattenInto(v, key.empty() ? k : key + "." + k, out);
  } else if (value.is_array()) {
    if (value.size() > kMaxFlattenedArray) {
      out[key + ".count"] = {MetricValue::Kind::Number, double(value.size()), std::to_string(value.size())};
      return;
    }
    for (std::size_t i = 0; i < value.size(); ++i) flattenInto(value[i], key + "." + std::to_string(i + 1), out);
  } else if (value.is_boolean()) {
    out[key] = {MetricValue::Kind::Bool, value.get<bool>() ? 1.0 : 0.0, value.get<bool>() ? "true" : "false"};
  } else if (value.is_number()) {
    out[key] = {MetricValue::Kind::Number, value.get<double>(), value.dump()};
  } else if (value.is_string()) {
    out[key] = {MetricValue::Kind::Text, 0, value.get<std::string>()};
  } else {
    out[key] = {MetricValue::Kind::Text, 0, ""};  // null
  }
}

/// Empty when the file is not valid JSON: the cell then counts as failed.
std::map<std::string, MetricValue> readMetrics(const fs::path& path) {
  std::ifstream in(path);
  try {
    return flattenMetrics(json::parse(in));
  } catch (const json::exception&) {
    return {};
  }
}

std::vector<double> values(const std::vector<const CellResult*>& cells, const std::string& metric) {
  std::vector<double> out;
  for (const auto* c : cells)
    if (const auto v = c->number(metric)) out.push_back(*v);
  return out;
}

SummaryRow summaryRow(const SweepPlan& plan, const std::string& variant, const std::string& object,
                      const std::string& metric, const std::vector<const CellResult*>& cells) {
  SummaryRow row;
  row.variant = variant;
  row.object = object;
  row.metric = metric;
  row.runs = cells.size();
  row.succeeded = std::size_t(std::count_if(cells.begin(), cells.end(), [](const auto* c) { return c->finished(); }));
  const std::vector<double> v = values(cells, metric);
  row.n = v.size();
  const double nan = std::nan("");
  row.mean = mean(v);
  row.sd = standardDeviation(v);
  BootstrapSettings settings = plan.bootstrap;
  settings.seed = rowSeed(plan.bootstrap.seed, "summary/" + variant + "/" + object + "/" + metric);
  const Interval ci = bootstrapMeanInterval(v, settings);
  row.ci_low = ci.low;
  row.ci_high = ci.high;
  row.median = median(v);
  row.min = v.empty() ? nan : *std::min_element(v.begin(), v.end());
  row.max = v.empty() ? nan : *std::max_element(v.begin(), v.end());
  return row;
}

std::vector<const CellResult*> select(const std::vector<CellResult>& cells, const std::string& variant,
                                      const std::string& object) {
  std::vector<const CellResult*> out;
  for (const auto& c : cells)
    if (c.cell->variant == variant && (object == kAllObjects || c.cell->object == object)) out.push_back(&c);
  return out;
}

ComparisonRow comparisonRow(const SweepPlan& plan, const std::string& metric, const std::string& object,
                            const std::string& variant, const std::vector<CellResult>& cells) {
  ComparisonRow row;
  row.metric = metric;
  row.object = object;
  row.baseline = plan.baseline;
  row.variant = variant;
  // Pairs: the same object, seed and repeat under both variants.
  std::map<std::tuple<std::string, std::uint64_t, int>, double> baseline;
  for (const auto* c : select(cells, plan.baseline, object))
    if (const auto v = c->number(metric)) baseline[{c->cell->object, c->cell->seed, c->cell->repeat}] = *v;
  std::vector<double> base_values, variant_values, differences;
  for (const auto* c : select(cells, variant, object)) {
    const auto v = c->number(metric);
    const auto b = baseline.find({c->cell->object, c->cell->seed, c->cell->repeat});
    if (!v || b == baseline.end()) continue;
    base_values.push_back(b->second);
    variant_values.push_back(*v);
    differences.push_back(*v - b->second);
  }
  row.pairs = differences.size();
  row.baseline_mean = mean(base_values);
  row.variant_mean = mean(variant_values);
  row.mean_difference = mean(differences);
  BootstrapSettings settings = plan.bootstrap;
  settings.seed = rowSeed(plan.bootstrap.seed, "comparison/" + variant + "/" + object + "/" + metric);
  const Interval ci = bootstrapMeanInterval(differences, settings);
  row.ci_low = ci.low;
  row.ci_high = ci.high;
  row.median_difference = median(differences);
  row.wilcoxon = wilcoxonSignedRank(differences);
  if (differences.empty()) row.wilcoxon.p_value = std::nan("");
  return row;
}

std::vector<std::string> scopes(const SweepPlan& plan) {
  std::vector<std::string> out{kAllObjects};
  if (plan.objects.size() > 1) out.insert(out.end(), plan.objects.begin(), plan.objects.end());
  return out;
}

void checkMetrics(const SweepPlan& plan, const std::vector<CellResult>& cells, std::vector<std::string>& warnings) {
  std::set<std::string> known;
  bool any_finished = false;
  for (const auto& c : cells) {
    any_finished |= c.finished();
    for (const auto& [key, value] : c.metrics) known.insert(key);
  }
  if (!any_finished) return;
  const std::vector<std::string> names(known.begin(), known.end());
  for (const auto& metric : plan.metrics) {
    if (!known.count(metric)) {
      warnings.push_back("metric '" + metric + "' is in no cell's metrics.json" + core::didYouMean(metric, names) +
                         " (results.csv lists every key)");
      continue;
    }
    for (const auto& c : cells)
      if (c.finished() && c.metrics.count(metric) && c.metrics.at(metric).kind == MetricValue::Kind::Text) {
        warnings.push_back("metric '" + metric + "' is not a number (in " + c.cell->id + ": '" +
                           c.metrics.at(metric).text + "'); it is left out of the statistics");
        break;
      }
  }
}

void checkRevisions(const std::vector<CellResult>& cells, std::vector<std::string>& warnings) {
  std::set<std::string> revisions;
  for (const auto& c : cells)
    if (c.finished() && c.record) revisions.insert(c.record->git_revision);
  if (revisions.size() > 1)
    warnings.push_back("finished cells ran at " + std::to_string(revisions.size()) + " different revisions (" +
                       core::joined({revisions.begin(), revisions.end()}) + "): see the git_revision column");
}

}  // namespace

std::map<std::string, MetricValue> flattenMetrics(const json& metrics) {
  std::map<std::string, MetricValue> out;
  flattenInto(metrics, "", out);
  return out;
}

std::optional<double> CellResult::number(const std::string& metric) const {
  if (!finished()) return std::nullopt;
  const auto it = metrics.find(metric);
  if (it == metrics.end() || it->second.kind == MetricValue::Kind::Text || !std::isfinite(it->second.number))
    return std::nullopt;
  return it->second.number;
}

std::vector<CellResult> collectCells(const SweepPlan& plan, const fs::path& out) {
  std::vector<CellResult> cells;
  for (const auto& cell : plan.cells) {
    CellResult result;
    result.cell = &cell;
    const fs::path folder = cellFolder(out, cell);
    result.record = readCellRecord(folder);
    if (result.record) result.status = result.record->status;
    const fs::path metrics = runFolder(folder) / "metrics.json";
    if (result.status == CellStatus::Ok) {
      if (cellState(out, cell) != CellState::Finished) result.status = CellStatus::Failed;  // damaged or stale
      else result.metrics = readMetrics(metrics);
      if (result.metrics.empty()) result.status = CellStatus::Failed;
    }
    cells.push_back(std::move(result));
  }
  return cells;
}

std::vector<SummaryRow> summarise(const SweepPlan& plan, const std::vector<CellResult>& cells) {
  std::vector<SummaryRow> rows;
  for (const auto& metric : plan.metrics)
    for (const auto& variant : plan.variants)
      for (const auto& object : scopes(plan)) rows.push_back(summaryRow(plan, variant, object, metric, select(cells, variant, object)));
  return rows;
}

std::vector<ComparisonRow> compareWithBaseline(const SweepPlan& plan, const std::vector<CellResult>& cells) {
  std::vector<ComparisonRow> rows;
  for (const auto& metric : plan.metrics)
    for (const auto& variant : plan.variants) {
      if (variant == plan.baseline) continue;
      for (const auto& object : scopes(plan)) rows.push_back(comparisonRow(plan, metric, object, variant, cells));
    }
  return rows;
}

std::string formatNumber(double value) {
  if (std::isnan(value)) return "";
  char text[64];
  const auto [end, error] = std::to_chars(text, text + sizeof text, value);
  return error == std::errc() ? std::string(text, end) : std::to_string(value);
}

std::string csvField(const std::string& text) {
  if (text.find_first_of(",\"\n\r") == std::string::npos) return text;
  std::string out = "\"";
  for (const char c : text) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

namespace {

std::string csvLine(const std::vector<std::string>& fields) {
  std::string line;
  for (std::size_t i = 0; i < fields.size(); ++i) line += (i ? "," : "") + csvField(fields[i]);
  return line + "\n";
}

}  // namespace

std::string resultsCsv(const SweepPlan& plan, const std::vector<CellResult>& cells) {
  std::set<std::string> keys;
  for (const auto& c : cells)
    for (const auto& [key, value] : c.metrics) keys.insert(key);
  std::vector<std::string> header{"index", "cell",     "variant",    "object",   "seed",         "repeat",
                                  "status", "exit_code", "signal",   "cell_wall_s", "attempt",   "git_revision"};
  header.insert(header.end(), keys.begin(), keys.end());
  std::string text = csvLine(header);
  (void)plan;
  for (const auto& c : cells) {
    const auto& r = c.record;
    std::vector<std::string> row{std::to_string(c.cell->index),
                                 c.cell->id,
                                 c.cell->variant,
                                 c.cell->object,
                                 std::to_string(c.cell->seed),
                                 std::to_string(c.cell->repeat),
                                 toString(c.status),
                                 r && r->exit_code >= 0 ? std::to_string(r->exit_code) : "",
                                 r ? r->signal : "",
                                 r && r->wall_s > 0 ? formatNumber(r->wall_s) : "",
                                 r ? std::to_string(r->attempt) : "",
                                 r ? r->git_revision : ""};
    for (const auto& key : keys) {
      const auto it = c.metrics.find(key);
      row.push_back(it == c.metrics.end() ? "" : it->second.text);
    }
    text += csvLine(row);
  }
  return text;
}

std::string summaryCsv(const std::vector<SummaryRow>& rows) {
  std::string text = csvLine({"variant", "object", "metric", "runs", "succeeded", "success_rate", "n", "mean", "sd",
                              "ci95_low", "ci95_high", "median", "min", "max"});
  for (const auto& r : rows)
    text += csvLine({r.variant, r.object, r.metric, std::to_string(r.runs), std::to_string(r.succeeded),
                     formatNumber(r.successRate()), std::to_string(r.n), formatNumber(r.mean), formatNumber(r.sd),
                     formatNumber(r.ci_low), formatNumber(r.ci_high), formatNumber(r.median), formatNumber(r.min),
                     formatNumber(r.max)});
  return text;
}

std::string comparisonCsv(const std::vector<ComparisonRow>& rows) {
  std::string text = csvLine({"metric", "object", "baseline", "variant", "pairs", "baseline_mean", "variant_mean",
                              "mean_difference", "ci95_low", "ci95_high", "median_difference", "wilcoxon_p",
                              "wilcoxon_w_plus", "nonzero_pairs", "wilcoxon_exact"});
  for (const auto& r : rows)
    text += csvLine({r.metric, r.object, r.baseline, r.variant, std::to_string(r.pairs), formatNumber(r.baseline_mean),
                     formatNumber(r.variant_mean), formatNumber(r.mean_difference), formatNumber(r.ci_low),
                     formatNumber(r.ci_high), formatNumber(r.median_difference), formatNumber(r.wilcoxon.p_value),
                     r.pairs ? formatNumber(r.wilcoxon.w_plus) : "", std::to_string(r.wilcoxon.n_nonzero),
                     r.pairs ? (r.wilcoxon.exact ? "true" : "false") : ""});
  return text;
}

Collected collectAndWrite(const SweepPlan& plan, const fs::path& out) {
  Collected c;
  c.cells = collectCells(plan, out);
  for (const auto& cell : c.cells) {
    if (cell.status == CellStatus::Ok) ++c.ok;
    else if (cell.status == CellStatus::Failed) ++c.failed;
    else if (cell.status == CellStatus::Timeout) ++c.timed_out;
    else ++c.not_finished;
  }
  if (c.not_finished)
    c.warnings.push_back(std::to_string(c.not_finished) + " of " + std::to_string(c.cells.size()) +
                         " cells have not finished (not run, running or interrupted): the statistics leave them out");
  checkMetrics(plan, c.cells, c.warnings);
  checkRevisions(c.cells, c.warnings);
  c.summary = summarise(plan, c.cells);
  c.comparisons = compareWithBaseline(plan, c.cells);
  writeFileAtomically(out / "results.csv", resultsCsv(plan, c.cells));
  writeFileAtomically(out / "summary.csv", summaryCsv(c.summary));
  writeFileAtomically(out / "comparison.csv", comparisonCsv(c.comparisons));
  writeFileAtomically(out / "sweep_report.html", sweepReportHtml(plan, c));
  return c;
}

}  // namespace aom::sweep
