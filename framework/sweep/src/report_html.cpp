#include "aom/sweep/report.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include <aom/report/html_text.hpp>

#include "aom/sweep/results.hpp"

namespace aom::sweep {
namespace {

// Okabe-Ito: distinguishable with the common colour-vision deficiencies.
const char* const kColours[] = {"#0072B2", "#E69F00", "#009E73", "#CC79A7", "#D55E00", "#56B4E9", "#F0E442", "#000000"};

using report::escaped;

/// Four significant digits for tables (the CSVs keep every digit).
std::string shown(double value) {
  if (std::isnan(value)) return "–";
  std::ostringstream out;
  out.precision(4);
  out << value;
  return out.str();
}

const char* colour(std::size_t i) { return kColours[i % (sizeof kColours / sizeof *kColours)]; }

/// The cell's run report, relative to sweep_report.html (OUT/cells/ID/run/).
std::string cellReportLink(const CellResult& cell) { return "cells/" + cell.cell->id + "/run/report.html"; }

/// Axis ticks at 1, 2 or 5 times a power of ten.
std::vector<double> niceTicks(double low, double high) {
  const double span = high - low;
  const double raw = span / 5;
  const double power = std::pow(10.0, std::floor(std::log10(raw)));
  const double step = raw / power < 1.5 ? power : raw / power < 3.5 ? 2 * power : raw / power < 7.5 ? 5 * power : 10 * power;
  std::vector<double> ticks;
  for (double t = std::ceil(low / step) * step; t <= high + step * 1e-9; t += step) ticks.push_back(std::abs(t) < step * 1e-9 ? 0 : t);
  return ticks;
}

struct Range {
  double low = 0, high = 1;
};

Range valueRange(const std::string& metric, const SweepPlan& plan, const Collected& c) {
  double low = INFINITY, high = -INFINITY;
  for (const auto& cell : c.cells)
    if (const auto v = cell.number(metric)) low = std::min(low, *v), high = std::max(high, *v);
  for (const auto& row : c.summary)
    if (row.metric == metric && row.n > 0) low = std::min(low, row.ci_low), high = std::max(high, row.ci_high);
  (void)plan;
  if (!std::isfinite(low)) return {0, 1};
  if (high - low < 1e-12 * std::max(1.0, std::abs(high))) {
    const double pad = std::max(std::abs(high) * 0.05, 1e-6);
    return {low - pad, high + pad};
  }
  const double pad = (high - low) * 0.08;
  return {low - pad, high + pad};
}

const SummaryRow* findSummary(const Collected& c, const std::string& metric, const std::string& variant,
                              const std::string& object) {
  for (const auto& row : c.summary)
    if (row.metric == metric && row.variant == variant && row.object == object) return &row;
  return nullptr;
}

/// Geometry of one metric's plot. Styles are attributes, not CSS classes, so
/// that a plot cut out of the page is a complete SVG file.
struct PlotLayout {
  double slot = 44, group_gap = 28, left = 64, top = 40, plot_h = 200, bottom = 44;
  double group_w = 0, width = 0;
  Range range;
  double y(double v) const { return top + plot_h * (range.high - v) / (range.high - range.low); }
  double groupX(std::size_t g) const { return left + group_gap / 2 + double(g) * (group_w + group_gap); }
};

const char* kText = "font-family='sans-serif' font-size='11' fill='#333'";
const char* kGroupText = "font-family='sans-serif' font-size='12' fill='#333'";

void plotFrame(std::ostringstream& svg, const PlotLayout& p, const std::string& metric, const SweepPlan& plan) {
  svg << "<text x='4' y='14' " << kText << " font-weight='bold'>" << escaped(metric) << "</text>";
  double x = p.left;
  for (std::size_t v = 0; v < plan.variants.size(); ++v) {  // legend, so that the plot stands alone
    svg << "<rect x='" << x << "' y='22' width='10' height='10' fill='" << colour(v) << "'/><text x='" << x + 14
        << "' y='31' " << kText << ">" << escaped(plan.variants[v]) << "</text>";
    x += 24 + 6.5 * double(plan.variants[v].size());
  }
  for (const double t : niceTicks(p.range.low, p.range.high)) {
    svg << "<line x1='" << p.left << "' x2='" << p.width - 10 << "' y1='" << p.y(t) << "' y2='" << p.y(t)
        << "' stroke='#e6e6e6'/>";
    svg << "<text x='" << p.left - 6 << "' y='" << p.y(t) + 4 << "' " << kText << " text-anchor='end'>" << shown(t)
        << "</text>";
  }
  svg << "<line x1='" << p.left << "' x2='" << p.left << "' y1='" << p.top << "' y2='" << p.top + p.plot_h
      << "' stroke='#888'/>";
}

/// The mean as a bar and the 95 % bootstrap interval as whiskers.
void meanAndInterval(std::ostringstream& svg, const PlotLayout& p, double cx, const SummaryRow& row, const char* c) {
  svg << "<rect x='" << cx - 13 << "' y='" << p.y(row.mean) - 1.5 << "' width='26' height='3' fill='" << c << "'><title>"
      << escaped(row.variant) << ": mean " << shown(row.mean) << ", 95% CI [" << shown(row.ci_low) << ", "
      << shown(row.ci_high) << "], n " << row.n << "</title></rect>";
  svg << "<line x1='" << cx << "' x2='" << cx << "' y1='" << p.y(row.ci_low) << "' y2='" << p.y(row.ci_high)
      << "' stroke='" << c << "' stroke-width='1.5'/>";
  for (const double end : {row.ci_low, row.ci_high})
    svg << "<line x1='" << cx - 6 << "' x2='" << cx + 6 << "' y1='" << p.y(end) << "' y2='" << p.y(end) << "' stroke='"
        << c << "' stroke-width='1.5'/>";
}

bool inGroup(const CellResult& cell, const std::string& variant, const std::string& group) {
  return cell.cell->variant == variant && (group == kAllObjects || cell.cell->object == group);
}

/// The runs' distribution as a box: quartiles (R type 7) and the median.
void quartileBox(std::ostringstream& svg, const PlotLayout& p, double cx, const Collected& c, const std::string& metric,
                 const std::string& variant, const std::string& group, const char* colour_text) {
  std::vector<double> values;
  for (const auto& cell : c.cells)
    if (inGroup(cell, variant, group))
      if (const auto value = cell.number(metric)) values.push_back(*value);
  if (values.size() < 2) return;
  const double q1 = quantile(values, 0.25), q2 = quantile(values, 0.5), q3 = quantile(values, 0.75);
  svg << "<rect x='" << cx - 16 << "' y='" << p.y(q3) << "' width='32' height='" << std::max(0.5, p.y(q1) - p.y(q3))
      << "' fill='" << colour_text << "' fill-opacity='0.13' stroke='" << colour_text << "' stroke-opacity='0.5'><title>"
      << escaped(variant) << ", " << escaped(group == kAllObjects ? "all objects" : group) << ": quartiles " << shown(q1)
      << ", " << shown(q2) << ", " << shown(q3) << " (" << values.size() << " runs)</title></rect><line x1='" << cx - 16
      << "' x2='" << cx + 16 << "' y1='" << p.y(q2) << "' y2='" << p.y(q2) << "' stroke='" << colour_text
      << "' stroke-dasharray='3 2'/>";
}

/// Every run as a circle beside its variant's bar, linked to the run's report.
void runDots(std::ostringstream& svg, const PlotLayout& p, double cx, const Collected& c, const std::string& metric,
             const std::string& variant, const std::string& group, const char* colour_text) {
  std::size_t k = 0;
  for (const auto& cell : c.cells) {
    if (!inGroup(cell, variant, group)) continue;
    const auto value = cell.number(metric);
    if (!value) continue;
    const double jitter = (double(k++ % 5) - 2) * 1.75;  // fixed offsets: the page is reproducible
    svg << "<a href='" << escaped(cellReportLink(cell)) << "'><circle cx='" << cx + 10 + jitter << "' cy='"
        << p.y(*value) << "' r='2.6' fill='#fff' stroke='" << colour_text << "'><title>" << escaped(cell.cell->id)
        << ": " << shown(*value) << " (click: its report)</title></circle></a>";
  }
}

/// Per metric: one group per object (and all objects pooled), the variants
/// side by side: each run as a circle, the mean as a bar, the 95 % CI as whiskers.
std::string metricPlot(const SweepPlan& plan, const Collected& c, const std::string& metric) {
  std::vector<std::string> groups{kAllObjects};
  if (plan.objects.size() > 1) groups.insert(groups.end(), plan.objects.begin(), plan.objects.end());
  PlotLayout p;
  std::size_t longest = 0;  // group labels must not run into each other
  for (const auto& g : groups) longest = std::max(longest, (g == kAllObjects ? std::string("all objects") : g).size());
  p.group_w = std::max(p.slot * double(plan.variants.size()), 6.6 * double(longest) + 6 - p.group_gap);
  p.width = p.left + double(groups.size()) * (p.group_w + p.group_gap) + 10;
  p.range = valueRange(metric, plan, c);

  std::ostringstream svg;
  svg << "<svg xmlns='http://www.w3.org/2000/svg' width='" << p.width << "' height='" << p.top + p.plot_h + p.bottom
      << "' role='img' aria-label='" << escaped(metric) << " per variant and object'>";
  plotFrame(svg, p, metric, plan);
  for (std::size_t g = 0; g < groups.size(); ++g) {
    svg << "<text x='" << p.groupX(g) + p.group_w / 2 << "' y='" << p.top + p.plot_h + 18 << "' " << kGroupText
        << " text-anchor='middle'>" << escaped(groups[g] == kAllObjects ? "all objects" : groups[g])
        << "</text>";
    for (std::size_t v = 0; v < plan.variants.size(); ++v) {
      const double cx = p.groupX(g) + p.slot * (double(v) + 0.5);
      const SummaryRow* row = findSummary(c, metric, plan.variants[v], groups[g]);
      quartileBox(svg, p, cx, c, metric, plan.variants[v], groups[g], colour(v));
      if (row && row->n > 0) meanAndInterval(svg, p, cx, *row, colour(v));
      runDots(svg, p, cx, c, metric, plan.variants[v], groups[g], colour(v));
      if (row && row->runs > row->succeeded)
        svg << "<text x='" << cx << "' y='" << p.top + p.plot_h + 32 << "' font-family='sans-serif' font-size='10' "
            << "fill='#b00' text-anchor='middle'>" << row->runs - row->succeeded << " failed</text>";
    }
  }
  svg << "</svg>";
  return svg.str();
}

std::string legend(const SweepPlan& plan) {
  std::ostringstream out;
  out << "<p class=legend>";
  for (std::size_t v = 0; v < plan.variants.size(); ++v)
    out << "<span><i style='background:" << colour(v) << "'></i>" << escaped(plan.variants[v])
        << (plan.variants[v] == plan.baseline ? " (baseline)" : "") << "</span>";
  out << " &nbsp; bar: mean · whiskers: 95% bootstrap CI · box: quartiles and median of the runs · circles: runs "
         "(click one for its report)</p>";
  return out.str();
}

std::string comparisonTable(const Collected& c) {
  std::ostringstream out;
  out << "<div class=scroll><table><tr><th>metric</th><th>object</th><th>variant − baseline</th><th>pairs</th><th>baseline mean</th>"
         "<th>variant mean</th><th>mean difference</th><th>95% CI</th><th>Wilcoxon p</th></tr>";
  for (const auto& r : c.comparisons) {
    const bool significant = r.pairs > 0 && r.wilcoxon.p_value < 0.05;
    out << "<tr><td>" << escaped(r.metric) << "</td><td>" << escaped(r.object) << "</td><td>" << escaped(r.variant) << " − "
        << escaped(r.baseline) << "</td><td>" << r.pairs << "</td><td>" << shown(r.baseline_mean) << "</td><td>"
        << shown(r.variant_mean) << "</td><td>" << shown(r.mean_difference) << "</td><td>[" << shown(r.ci_low) << ", "
        << shown(r.ci_high) << "]</td><td" << (significant ? " class=sig" : "") << ">" << shown(r.wilcoxon.p_value)
        << (r.pairs > 0 && !r.wilcoxon.exact ? " (normal approx.)" : "") << "</td></tr>";
  }
  out << "</table></div>";
  return out.str();
}

std::string summaryTable(const Collected& c) {
  std::ostringstream out;
  out << "<div class=scroll><table><tr><th>metric</th><th>variant</th><th>object</th><th>success</th><th>n</th><th>mean</th><th>sd</th>"
         "<th>95% CI</th><th>median</th><th>min</th><th>max</th></tr>";
  for (const auto& r : c.summary)
    out << "<tr><td>" << escaped(r.metric) << "</td><td>" << escaped(r.variant) << "</td><td>" << escaped(r.object)
        << "</td><td>" << r.succeeded << "/" << r.runs << "</td><td>" << r.n << "</td><td>" << shown(r.mean) << "</td><td>"
        << shown(r.sd) << "</td><td>[" << shown(r.ci_low) << ", " << shown(r.ci_high) << "]</td><td>" << shown(r.median)
        << "</td><td>" << shown(r.min) << "</td><td>" << shown(r.max) << "</td></tr>";
  out << "</table></div>";
  return out.str();
}

std::string failedCells(const Collected& c) {
  std::ostringstream out;
  bool any = false;
  for (const auto& cell : c.cells) {
    if (cell.finished() || !cell.record) continue;
    if (!any) out << "<h2>Cells that did not finish</h2>";
    any = true;
    const CellRecord& r = *cell.record;
    out << "<details><summary><b>" << escaped(cell.cell->id) << "</b>: " << toString(cell.status);
    if (!r.signal.empty()) out << ", killed by " << escaped(r.signal);
    else if (r.exit_code >= 0) out << ", exit " << r.exit_code;
    if (!r.note.empty()) out << " (" << escaped(r.note) << ")";
    out << "</summary><p><code>";
    for (const auto& a : r.command) out << escaped(a) << " ";
    out << "</code></p><pre>";
    for (const auto& line : r.log_tail) out << escaped(line) << "\n";
    out << "</pre></details>";
  }
  return out.str();
}

std::string cellTable(const SweepPlan& plan, const Collected& c) {
  std::ostringstream out;
  out << "<div class=scroll><table><tr><th>#</th><th>cell</th><th>status</th><th>wall</th>";
  for (const auto& m : plan.metrics) out << "<th>" << escaped(m) << "</th>";
  out << "</tr>";
  for (const auto& cell : c.cells) {
    const std::string id = cell.finished() ? "<a href='" + escaped(cellReportLink(cell)) + "'>" + escaped(cell.cell->id) + "</a>"
                                           : escaped(cell.cell->id);
    out << "<tr><td>" << cell.cell->index << "</td><td>" << id << " <small><a href='cells/" << escaped(cell.cell->id)
        << "/cell.log'>log</a></small></td><td"
        << (cell.finished() ? "" : " class=bad") << ">" << toString(cell.status) << "</td><td>"
        << (cell.record && cell.record->wall_s > 0 ? shown(cell.record->wall_s) + " s" : "") << "</td>";
    for (const auto& m : plan.metrics) {
      const auto it = cell.metrics.find(m);
      out << "<td>" << (it == cell.metrics.end() ? "" : it->second.kind == MetricValue::Kind::Number ? shown(it->second.number) : escaped(it->second.text)) << "</td>";
    }
    out << "</tr>";
  }
  out << "</table></div>";
  return out.str();
}

/// The first thing on the page: per variant, how many cells finished and each
/// metric's mean with its 95 % interval over every object.
std::string summaryCard(const SweepPlan& plan, const Collected& c) {
  std::ostringstream out;
  out << "<div class=card><p><b>" << c.ok << " of " << plan.cells.size() << " cells finished</b>"
      << (c.failed + c.timed_out > 0 ? " · <span class=bad>" + std::to_string(c.failed + c.timed_out) +
                                           " failed or timed out</span> (below: Cells that did not finish)"
                                     : std::string())
      << (c.not_finished > 0 ? " · " + std::to_string(c.not_finished) + " not finished yet" : std::string())
      << "</p><div class=scroll><table><tr><th>variant</th><th>cells ok</th>";
  for (const auto& m : plan.metrics) out << "<th>" << escaped(m) << "<br><small>mean [95% CI]</small></th>";
  out << "</tr>";
  for (std::size_t v = 0; v < plan.variants.size(); ++v) {
    const std::string& variant = plan.variants[v];
    const SummaryRow* first = plan.metrics.empty() ? nullptr : findSummary(c, plan.metrics.front(), variant, kAllObjects);
    out << "<tr><td><i style='display:inline-block;width:10px;height:10px;background:" << colour(v) << "'></i> "
        << escaped(variant) << (variant == plan.baseline ? " (baseline)" : "") << "</td><td>"
        << (first ? std::to_string(first->succeeded) + "/" + std::to_string(first->runs) : "–") << "</td>";
    for (const auto& m : plan.metrics) {
      const SummaryRow* row = findSummary(c, m, variant, kAllObjects);
      out << "<td>" << (row && row->n > 0 ? shown(row->mean) + " [" + shown(row->ci_low) + ", " + shown(row->ci_high) + "]" : "–")
          << "</td>";
    }
    out << "</tr>";
  }
  out << "</table></div><p class=meta>per object: the plots below (one group per object, each run a circle linked to "
         "its report) and the Summary table</p></div>";
  return out.str();
}

const char* kStyle =
    "body{font:14px/1.45 system-ui,sans-serif;margin:24px auto;max-width:1200px;padding:0 16px;color:#222}"
    "h1{font-size:22px}h2{font-size:18px;margin-top:28px;border-bottom:1px solid #ddd}h3{font-size:15px;margin:18px 0 4px}"
    "table{border-collapse:collapse;font-size:12.5px}td,th{border:1px solid #ddd;padding:2px 6px;text-align:right}"
    "th{background:#f4f4f4}td:first-child,td:nth-child(2),td:nth-child(3){text-align:left}"
    ".meta{color:#555}.warn{color:#a40}.sig{font-weight:bold}.bad{color:#b00;font-weight:bold}"
    ".legend span{margin-right:14px}.legend i{display:inline-block;width:12px;height:12px;margin-right:4px;vertical-align:-1px}"
    ".plots{display:flex;flex-wrap:wrap;gap:8px 28px}"
    "pre{background:#f7f7f7;padding:6px;overflow-x:auto;font-size:12px}.scroll{overflow-x:auto;max-width:100%}"
    ".plots svg{max-width:100%;height:auto}.card{border:1px solid #ddd;border-radius:6px;padding:8px 14px;background:#fcfcfc}"
    ".card td:first-child{font-weight:600}";

}  // namespace

std::string sweepReportHtml(const SweepPlan& plan, const Collected& c) {
  std::ostringstream html;
  std::string revision;
  for (const auto& cell : c.cells)
    if (cell.record && !cell.record->git_revision.empty()) revision = cell.record->git_revision;
  html << "<!doctype html><html lang=en><head><meta charset='utf-8'><title>aom sweep " << escaped(plan.name)
       << "</title><style>" << kStyle << "</style></head><body>";
  html << "<h1>aom sweep <code>" << escaped(plan.name) << "</code></h1>";
  if (!plan.description.empty()) html << "<p>" << escaped(plan.description) << "</p>";
  html << "<p class=meta>" << escaped(plan.source) << " · " << plan.variants.size() << " variants × " << plan.objects.size()
       << " objects · " << plan.cells.size() << " cells: " << c.ok << " ok, " << c.failed << " failed, " << c.timed_out
       << " timed out, " << c.not_finished << " not finished · revision " << escaped(revision.empty() ? "unknown" : revision)
       << " · bootstrap " << plan.bootstrap.samples << " resamples, seed " << plan.bootstrap.seed << "</p>";
  html << summaryCard(plan, c);
  for (const auto& w : c.warnings) html << "<p class=warn>" << escaped(w) << "</p>";
  html << "<h2>Metrics per object</h2>" << legend(plan) << "<div class=plots>";
  for (const auto& metric : plan.metrics)
    html << "<div>" << metricPlot(plan, c, metric) << "</div>";
  html << "</div>";
  if (!c.comparisons.empty())
    html << "<h2>Paired comparisons with the baseline (" << escaped(plan.baseline)
         << ")</h2><p class=meta>pairs: the same object, seed and repeat; difference = variant − baseline; two-sided "
            "Wilcoxon signed-rank test (exact); bold: p &lt; 0.05, uncorrected for multiple comparisons</p>"
         << comparisonTable(c);
  html << "<h2>Summary</h2>" << summaryTable(c);
  html << failedCells(c);
  html << "<h2>Cells</h2>" << cellTable(plan, c);
  html << "<p class=meta>results.csv, summary.csv and comparison.csv hold every number at full precision; each cell's "
          "folder (cells/ID/) holds its run, cell.json and cell.log.</p></body></html>\n";
  return html.str();
}

}  // namespace aom::sweep
