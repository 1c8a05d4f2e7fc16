// `aom compare`: the headline figures of several runs side by side, and one
// page with them, the loops and the per-frame and per-step plots overlaid.
#include <cmath>
#include <filesystem>
#include <functional>
#include <sstream>

#include "aom/report/report.hpp"
#include "html.hpp"
#include "run_folder.hpp"
#include "run_plots.hpp"
#include "summary.hpp"
#include "svg_plot.hpp"

namespace aom::report {
namespace {
namespace fs = std::filesystem;

std::string metricText(const RunFolder& run, const std::string& key, int decimals, double scale = 1) {
  const double v = run.metric(key);
  return std::isnan(v) ? "–" : fixed(v * scale, decimals);
}

RunHeadlines headlinesOf(const RunFolder& run) {
  RunHeadlines h;
  h.folder = run.path.string(), h.name = run.name;
  h.rows = {{"object", run.object.empty() ? "–" : run.object},
            {"config", run.config_source.empty() ? "–" : run.config_source},
            {"seed", run.seed.empty() ? "–" : run.seed},
            {"verdict", verdictText(run)},
            {"loops", metricText(run, "loops", 0)},
            {"kept frames", metricText(run, "frames", 0)},
            {"completeness 3 mm (%)", metricText(run, "completeness_3mm", 2, 100)},
            {"precision 3 mm (%)", metricText(run, "precision_3mm", 2, 100)},
            {"F-score 3 mm", metricText(run, "fscore_3mm", 4)},
            {"accuracy (mm)", metricText(run, "accuracy_mm", 3)},
            {"frame rotation median (deg)", metricText(run, "frame_rotation_deg_median", 3)},
            {"frame translation median (mm)", metricText(run, "frame_translation_mm_median", 3)},
            {"model points", metricText(run, "model_points", 0)},
            {"wall (s)", metricText(run, "wall_s", 1)},
            {"compute (s)", metricText(run, "compute_s", 1)},
            {"aom version", run.aom_version.empty() ? "unknown" : run.aom_version}};
  return h;
}

std::string relativeLink(const RunFolder& run, const fs::path& page_folder) {
  const fs::path report = fs::absolute(run.path / "report.html").lexically_normal();
  return fs::relative(report, fs::absolute(page_folder).lexically_normal()).generic_string();
}

std::string headlineTable(const std::vector<RunFolder>& runs, const fs::path& page_folder) {
  std::vector<std::string> header{"<span class=l>figure</span>"};
  for (std::size_t i = 0; i < runs.size(); ++i)
    header.push_back("<span style='color:" + std::string(seriesColour(i)) + "'>■</span> <a href='" +
                     escaped(relativeLink(runs[i], page_folder)) + "'>" + escaped(runs[i].name) + "</a>");
  std::vector<RunHeadlines> all;
  for (const auto& run : runs) all.push_back(headlinesOf(run));
  std::vector<std::vector<std::string>> rows;
  for (std::size_t r = 0; r < all.front().rows.size(); ++r) {
    std::vector<std::string> row{"<td class=l>" + escaped(all.front().rows[r].label) + "</td>"};
    for (const auto& h : all) row.push_back("<td class=l>" + folded(h.rows[r].value, 60) + "</td>");
    rows.push_back(row);
  }
  return htmlTable(header, rows);
}

/// One series per run over a running index of that run's frames or steps.
std::string overlaid(const std::vector<RunFolder>& runs, const std::string& title, const std::string& x_label,
                     const std::string& y_label, const std::function<std::vector<PlotPoint>(const RunFolder&)>& points) {
  Plot plot;
  plot.title = title, plot.x_label = x_label, plot.y_label = y_label, plot.integer_x = true;
  for (std::size_t i = 0; i < runs.size(); ++i)
    plot.series.push_back({runs[i].name, seriesColour(i), points(runs[i]), Series::Style::LineAndDots});
  return "<div>" + svgPlot(plot) + "</div>";
}

std::vector<PlotPoint> frameErrors(const RunFolder& run, const char* key) {
  std::vector<PlotPoint> points;
  const auto errors = run.metrics.find("frame_errors");
  if (errors == run.metrics.end() || !errors->is_array()) return points;
  for (const auto& e : *errors) points.push_back({double(points.size()), e.value(key, NAN), ""});
  return points;
}

std::vector<PlotPoint> stepFitness(const RunFolder& run) {
  std::vector<PlotPoint> points;
  const auto steps = pushSteps(run);
  for (std::size_t i = 0; i < steps.size(); ++i)
    points.push_back({double(i), steps[i].fitness, run.name + " loop " + std::to_string(steps[i].loop) + " push " +
                                                      std::to_string(steps[i].push) + ": " + shown(steps[i].fitness) +
                                                      " (" + steps[i].verdict + ")"});
  return points;
}

std::string ocplaneBars(const std::vector<RunFolder>& runs) {
  BarPlot bars;
  bars.title = "Ocplane voxels after each loop", bars.y_label = "voxels", bars.width = 480;
  std::size_t loops = 0;
  for (const auto& run : runs) bars.series.push_back(run.name), loops = std::max(loops, run.loops.rows.size());
  for (std::size_t l = 0; l < loops; ++l) {
    BarGroup group{"loop " + std::to_string(l + 1), {}};
    for (const auto& run : runs)
      group.values.push_back(l < run.loops.rows.size() ? run.loops.number(run.loops.rows[l], "ocplane") : NAN);
    bars.groups.push_back(group);
  }
  return "<div>" + svgBars(bars) + "</div>";
}

}  // namespace

RunHeadlines readHeadlines(const std::string& run_folder) { return headlinesOf(readRunFolder(run_folder)); }

std::string compareReportHtml(const std::vector<std::string>& run_folders, const std::string& page_folder) {
  std::vector<RunFolder> runs;
  for (const auto& folder : run_folders) runs.push_back(readRunFolder(folder));
  std::ostringstream html;
  html << "<!DOCTYPE html>\n<html lang=en><head><meta charset='utf-8'><title>aom compare: " << runs.size()
       << " runs</title><style>" << pageStyle() << "</style></head><body>\n<h1>aom compare: " << runs.size() << " runs</h1>\n";
  html << headlineTable(runs, page_folder);
  html << "<h2>How the runs went</h2><div class=plots>" << ocplaneBars(runs)
       << overlaid(runs, "Frame rotation error against the truth", "kept frame", "degrees",
                   [](const RunFolder& r) { return frameErrors(r, "rotation_deg"); })
       << overlaid(runs, "Frame translation error against the truth", "kept frame", "mm",
                   [](const RunFolder& r) { return frameErrors(r, "translation_mm"); })
       << overlaid(runs, "Registration fitness per push step", "push step", "fitness", stepFitness) << "</div>\n";
  html << "<h2>Loops (the method's Table 1)</h2>";
  for (const auto& run : runs) html << "<h3>" << escaped(run.name) << "</h3>" << loopsTable(run);
  html << "</body></html>\n";
  return html.str();
}

}  // namespace aom::report
