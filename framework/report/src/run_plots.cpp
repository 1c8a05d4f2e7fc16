#include "run_plots.hpp"

#include <cmath>
#include <map>
#include <sstream>

#include "html.hpp"
#include "svg_plot.hpp"

namespace aom::report {
namespace {

const char* kDropped = "#D55E00";

std::string wrapped(const std::string& svg) { return "<div>" + svg + "</div>"; }

/// Where each loop after the first starts on a running index.
std::vector<Boundary> loopStarts(const std::vector<int>& loop_of_index) {
  std::vector<Boundary> starts;
  for (std::size_t i = 1; i < loop_of_index.size(); ++i)
    if (loop_of_index[i] != loop_of_index[i - 1])
      starts.push_back({double(i) - 0.5, "loop " + std::to_string(loop_of_index[i])});
  return starts;
}

using Step = PushStep;

}  // namespace

std::vector<PushStep> pushSteps(const RunFolder& run) {
  std::vector<Step> steps;
  if (!run.steps.empty()) {
    for (const auto& row : run.steps.rows)
      steps.push_back({int(run.steps.number(row, "loop")), int(run.steps.number(row, "push")),
                       run.steps.field(row, "kept") == "1", run.steps.field(row, "verdict"),
                       run.steps.number(row, "fitness"), run.steps.number(row, "keypoint_inliers")});
    return steps;
  }
  for (const auto& row : run.verdicts.rows) {  // before steps.csv: pushes' fitness from the camera's verdicts
    const std::string& action = run.verdicts.field(row, "action");
    if (action.rfind("push ", 0) != 0) continue;
    const std::string& verdict = run.verdicts.field(row, "verdict");
    steps.push_back({int(run.verdicts.number(row, "loop")), std::atoi(action.c_str() + 5), verdict == "ok", verdict,
                     run.verdicts.number(row, "fitness"), NAN});
  }
  return steps;
}

namespace {

Plot stepPlot(const std::vector<Step>& steps, const std::string& title, const std::string& y_label,
              double Step::*value, const std::string& empty_note) {
  Plot plot;
  plot.title = title, plot.x_label = "push step (whole run)", plot.y_label = y_label, plot.integer_x = true;
  plot.empty_note = empty_note;
  Series kept{"kept", seriesColour(0), {}, Series::Style::Dots};
  Series dropped{"dropped frame", kDropped, {}, Series::Style::Crosses};
  std::vector<int> loops;
  for (std::size_t i = 0; i < steps.size(); ++i) {
    const Step& s = steps[i];
    loops.push_back(s.loop);
    if (!std::isfinite(s.*value)) continue;
    const std::string label = "loop " + std::to_string(s.loop) + " push " + std::to_string(s.push) + ": " +
                              shown(s.*value) + " (" + s.verdict + ")";
    (s.kept ? kept : dropped).points.push_back({double(i), s.*value, label});
  }
  plot.series = {kept, dropped};
  plot.boundaries = loopStarts(loops);
  return plot;
}

std::string histogramPlot(const RunFolder& run, int loop, const std::string& figure, const std::string& title,
                          const std::string& x_label, double x_scale) {
  Plot plot;
  plot.title = "Loop " + std::to_string(loop) + ": " + title, plot.x_label = x_label, plot.y_label = "points";
  plot.width = 380;
  Series before{"before loop optimisation", seriesColour(1), {}, Series::Style::Line};
  Series after{"after", seriesColour(0), {}, Series::Style::Line};
  for (const auto& row : run.quality.rows) {
    if (int(run.quality.number(row, "loop")) != loop || run.quality.field(row, "figure") != figure) continue;
    const double x = x_scale * (run.quality.number(row, "bin_start") + run.quality.number(row, "bin_end")) / 2;
    const std::string bin = shown(x_scale * run.quality.number(row, "bin_start")) + "–" +
                            shown(x_scale * run.quality.number(row, "bin_end"));
    before.points.push_back({x, run.quality.number(row, "before"), "before, " + bin + ": " +
                                                                       shown(run.quality.number(row, "before"), 8)});
    after.points.push_back({x, run.quality.number(row, "after"), "after, " + bin + ": " +
                                                                     shown(run.quality.number(row, "after"), 8)});
  }
  plot.series = {before, after};
  return svgPlot(plot);
}

}  // namespace

std::string voxelPlots(const RunFolder& run) {
  BarPlot ocplane, occupied;
  ocplane.title = "Ocplane voxels after each loop", ocplane.y_label = "voxels", ocplane.series = {"ocplane"};
  occupied.title = "Occupied voxels after each loop", occupied.y_label = "voxels", occupied.series = {"occupied"};
  for (const auto& row : run.loops.rows) {
    const std::string label = "loop " + run.loops.field(row, "loop");
    ocplane.groups.push_back({label, {run.loops.number(row, "ocplane")}});
    occupied.groups.push_back({label, {run.loops.number(row, "occupied")}});
  }
  if (run.loops.empty()) return "<p class=meta>No loop ended (loops.csv is empty or absent).</p>";
  return wrapped(svgBars(ocplane)) + wrapped(svgBars(occupied));
}

std::string poseErrorPlots(const RunFolder& run) {
  const auto errors = run.metrics.find("frame_errors");
  if (errors == run.metrics.end() || !errors->is_array() || errors->empty())
    return "<p class=meta>No per-frame pose errors: metrics.json has no frame_errors (a run without ground truth, or "
           "one whose evaluation failed).</p>";
  Plot rotation, translation;
  rotation.title = "Frame rotation error against the truth", rotation.y_label = "degrees";
  translation.title = "Frame translation error against the truth", translation.y_label = "mm";
  Series r{"rotation", seriesColour(0), {}, Series::Style::LineAndDots};
  Series t{"translation", seriesColour(2), {}, Series::Style::LineAndDots};
  std::vector<int> loops;
  for (const auto& e : *errors) {
    const double i = double(loops.size());
    const int loop = e.value("loop", 0), frame = e.value("frame", 0);
    loops.push_back(loop);
    const std::string where = "loop " + std::to_string(loop) + " frame " + std::to_string(frame) + ": ";
    r.points.push_back({i, e.value("rotation_deg", NAN), where + shown(e.value("rotation_deg", NAN)) + " deg"});
    t.points.push_back({i, e.value("translation_mm", NAN), where + shown(e.value("translation_mm", NAN)) + " mm"});
  }
  for (Plot* p : {&rotation, &translation}) {
    p->x_label = "kept frame (whole run)", p->integer_x = true, p->boundaries = loopStarts(loops);
  }
  rotation.series = {r}, translation.series = {t};
  return wrapped(svgPlot(rotation)) + wrapped(svgPlot(translation));
}

std::string registrationPlots(const RunFolder& run) {
  const std::vector<Step> steps = pushSteps(run);
  if (steps.empty()) return "<p class=meta>No push steps recorded (steps.csv and verdicts.csv are absent).</p>";
  const std::string no_inliers =
      "keypoint inliers not recorded in this folder (steps.csv, written since issue 23; see aom.log's step lines)";
  return wrapped(svgPlot(stepPlot(steps, "Registration fitness per push step", "fitness", &Step::fitness, ""))) +
         wrapped(svgPlot(stepPlot(steps, "Keypoint inliers per push step", "inliers", &Step::inliers, no_inliers)));
}

std::string qualityHistograms(const RunFolder& run) {
  std::map<int, bool> loops;
  for (const auto& row : run.quality.rows) loops[int(run.quality.number(row, "loop"))] = true;
  if (loops.empty()) return "<p class=meta>No registration quality figures (registration_quality.csv is absent).</p>";
  std::ostringstream html;
  for (const auto& entry : loops) {
    html << wrapped(histogramPlot(run, entry.first, "mean_distance_k100_m", "mean distance to the 100 nearest",
                                  "mean distance (mm)", 1e3));
    html << wrapped(histogramPlot(run, entry.first, "neighbours_within_3mm", "neighbours within 3 mm", "neighbours", 1));
  }
  return html.str();
}

}  // namespace aom::report
