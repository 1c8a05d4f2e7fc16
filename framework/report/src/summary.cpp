#include "summary.hpp"

#include <cmath>
#include <map>
#include <sstream>

#include "html.hpp"

namespace aom::report {
namespace {

std::string figure(const std::string& value, const std::string& label, const std::string& hover = "") {
  return "<div" + (hover.empty() ? std::string() : " title='" + escaped(hover) + "'") + "><b>" + value + "</b><span>" +
         label + "</span></div>";
}

std::string seconds(double s) {
  if (std::isnan(s)) return "–";
  if (s < 120) return fixed(s, 1) + " s";
  return std::to_string(int(s) / 60) + " min " + std::to_string(int(s) % 60) + " s";
}

/// Pushes and support changes the camera did not pass, per loop.
std::map<int, int> actionsNotOk(const RunFolder& run, int& total) {
  std::map<int, int> per_loop;
  total = 0;
  for (const auto& row : run.verdicts.rows)
    if (run.verdicts.field(row, "verdict") != "ok") ++per_loop[int(run.verdicts.number(row, "loop"))], ++total;
  return per_loop;
}

std::string fileLinks(const RunFolder& run) {
  std::string links;
  for (const char* file : {"metrics.json", "config.yaml", "aom.log", "model.ply", "mesh.ply", "loops.csv", "tasks.csv",
                           "verdicts.csv", "steps.csv", "derived.yaml", "obb.json", "table.yaml"})
    if (run.has(file)) links += std::string(links.empty() ? "" : " · ") + "<a href='" + file + "'>" + file + "</a>";
  return links;
}

std::string truthFigures(const RunFolder& run) {
  if (!run.hasTruth())
    return figure("–", "completeness") + figure("–", "precision") + figure("–", "F-score") +
           figure("–", "accuracy", "no ground truth in this run (a real camera, or a replay without truth)");
  return figure(percent(run.metric("completeness_3mm")), "completeness at 3 mm",
                "share of the true surface within 3 mm of the model") +
         figure(percent(run.metric("precision_3mm")), "precision at 3 mm", "share of model points within 3 mm of the truth") +
         figure(fixed(run.metric("fscore_3mm"), 3), "F-score at 3 mm") +
         figure(fixed(run.metric("accuracy_mm"), 2) + " mm", "accuracy (mean; p95 " + fixed(run.metric("accuracy_p95_mm"), 2) + " mm)",
                "mean distance of the model points to the true surface");
}

}  // namespace

std::string verdictText(const RunFolder& run) {
  const bool complete = run.metrics.value("complete", false);
  if (complete) return "complete";
  const std::string reason = run.metrics.value("stop_reason", std::string("no stop reason recorded"));
  return "incomplete: " + reason.substr(0, reason.find(':'));
}

std::string summaryCard(const RunFolder& run) {
  const bool complete = run.metrics.value("complete", false);
  int not_ok = 0;
  actionsNotOk(run, not_ok);
  std::ostringstream html;
  html << "<div class='verdict " << (complete ? "ok'>✔ " : "bad'>✘ ") << escaped(verdictText(run))
       << "</div>";
  html << "<div class=meta>" << folded(run.metrics.value("stop_reason", std::string()), 150) << "</div>";
  if (run.metrics.contains("evaluation_error"))
    html << "<p class=warn>no evaluation against the truth: " << escaped(run.metrics.value("evaluation_error", std::string()))
         << "</p>";
  html << "<div class=figures>" << truthFigures(run);
  html << figure(std::to_string(run.metrics.value("loops", 0)), "loops")
       << figure(std::to_string(run.metrics.value("frames", 0)), "kept frames")
       << figure(std::to_string(run.metrics.value("model_points", 0)), "model points")
       << figure(percent(run.metric("ocplane_fraction")), "ocplane left", "share of the voxel map still ocplane")
       << figure(seconds(run.metric("wall_s")), "wall time")
       << figure(seconds(run.metric("compute_s")), "compute time", "wall time less the world, camera and arm")
       << figure(std::to_string(not_ok), "actions not ok", "pushes and support changes the camera did not pass (verdicts.csv)")
       << figure(escaped(run.aom_version.empty() ? "unknown" : run.aom_version), "aom version") << "</div>";
  html << "<div class=meta>object <code>" << escaped(run.object.empty() ? "–" : run.object) << "</code> · config <code>"
       << escaped(run.config_source.empty() ? "–" : run.config_source) << "</code> · seed " << escaped(run.seed.empty() ? "–" : run.seed)
       << "</div><div class=meta>" << fileLinks(run) << "</div>\n";
  return html.str();
}

std::string loopsTable(const RunFolder& run) {
  if (run.loops.empty()) return "<p class=meta>No loop ended (loops.csv is empty or absent).</p>";
  int total = 0;
  const std::map<int, int> not_ok = actionsNotOk(run, total);
  const CsvTable& t = run.loops;
  const std::vector<std::string> header{"loop", "frames", "pushes", "turned °", "OBB (mm)", "map size", "unlabeled",
                                        "empty", "occupied", "occluded", "ocplane",
                                        "<span title='loop closure error before and after loop optimisation'>closure °</span>",
                                        "<span title='fitness of the loop registered to the model so far'>inter-loop fit</span>",
                                        "<span title='actions the camera did not pass (verdicts.csv)'>not ok</span>", "then"};
  std::vector<std::vector<std::string>> rows;
  for (const auto& row : t.rows) {
    const int loop = int(t.number(row, "loop"));
    const std::string chosen = t.field(row, "chosen_task");
    const auto bad = not_ok.find(loop);
    rows.push_back({std::to_string(loop), t.field(row, "frames"), t.field(row, "pushes"), fixed(t.number(row, "turned_deg"), 0),
                    fixed(t.number(row, "obb_x_mm"), 0) + " × " + fixed(t.number(row, "obb_y_mm"), 0) + " × " +
                        fixed(t.number(row, "obb_z_mm"), 0),
                    t.field(row, "map_x") + " × " + t.field(row, "map_y") + " × " + t.field(row, "map_z"),
                    t.field(row, "unlabeled"), t.field(row, "empty"), t.field(row, "occupied"), t.field(row, "occluded"),
                    "<b>" + t.field(row, "ocplane") + "</b>",
                    fixed(t.number(row, "closure_before_deg"), 2) + " → " + fixed(t.number(row, "closure_after_deg"), 2),
                    fixed(t.number(row, "inter_loop_fitness"), 3),
                    bad == not_ok.end() ? "0" : "<span class=bad>" + std::to_string(bad->second) + "</span>",
                    chosen == "-" ? "stop" : escaped(chosen) + " (Θ " + shown(t.number(row, "theta"), 3) + ")"});
  }
  return htmlTable(header, rows);
}

std::string supportChanges(const RunFolder& run) {
  std::ostringstream html;
  html << "<ul>";
  bool any = false;
  for (const auto& row : run.loops.rows) {
    const std::string chosen = run.loops.field(row, "chosen_task");
    if (chosen == "-" || chosen.empty()) continue;
    any = true;
    html << "<li>after loop " << escaped(run.loops.field(row, "loop")) << ": <b>" << escaped(chosen) << "</b> (Θ "
         << shown(run.loops.number(row, "theta"), 3) << "): " << folded(run.loops.field(row, "support_change"), 110) << "</li>";
  }
  for (const auto& row : run.verdicts.rows) {
    const std::string& action = run.verdicts.field(row, "action");
    if (action.rfind("support change", 0) != 0 || run.verdicts.field(row, "verdict") == "ok") continue;
    any = true;
    html << "<li class=bad>loop " << escaped(run.verdicts.field(row, "loop")) << ", " << escaped(action) << ": "
         << escaped(run.verdicts.field(row, "verdict")) << " " << folded(run.verdicts.field(row, "note"), 90) << "</li>";
  }
  if (!any) html << "<li>none: the run stopped after its first loop</li>";
  html << "</ul>";
  return html.str();
}

}  // namespace aom::report
