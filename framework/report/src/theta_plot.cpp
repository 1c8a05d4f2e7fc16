// Θ of every candidate support change, one plot per loop: a bar for Θ and
// one small bar per factor, so the factor that keeps a candidate low shows at
// a glance; infeasible candidates greyed, the reason on hover.
#include <algorithm>
#include <cmath>
#include <map>
#include <sstream>

#include "html.hpp"
#include "run_plots.hpp"
#include "svg_plot.hpp"

namespace aom::report {
namespace {

struct Factor {
  std::string name;
  double value = NAN;
  bool failed = false;  ///< the feasibility check this factor belongs to failed
};

struct Candidate {
  std::string task, notes;
  double theta = 0;
  bool feasible = true, chosen = false;
  std::vector<Factor> factors;
};

Candidate candidateOf(const RunFolder& run, const std::vector<std::string>& row, const std::string& chosen) {
  const CsvTable& t = run.tasks;
  Candidate c;
  c.task = t.field(row, "task"), c.notes = t.field(row, "notes"), c.theta = t.number(row, "theta");
  c.chosen = c.task == chosen;
  const double ocplane = t.number(row, "ocplane_total");
  const double revealed = ocplane > 0 ? std::min(1.0, t.number(row, "new_surface_voxels") / ocplane) : 0.0;
  const bool reachable = t.field(row, "reachable") == "1";
  const bool product = run.scorer.empty() || run.scorer == "product";
  const double utility = reachable ? (product ? 1.0 / (1.0 + run.cost_weight * t.number(row, "path_cost")) : 1.0) : 0.0;
  c.factors = {{"revealed", revealed, false},
               {"quality", t.number(row, "quality"), false},
               {"grasp", t.number(row, "grasp_score"), t.field(row, "grasp_feasible") == "0"},
               {"stability", t.number(row, "stability_score"), t.field(row, "stability_feasible") == "0"},
               {"push", t.number(row, "pushability_score"), t.field(row, "pushability_feasible") == "0"},
               {product ? "path utility" : "reach", utility, !reachable}};
  for (const auto& f : c.factors) c.feasible = c.feasible && !f.failed;
  return c;
}

std::string hoverText(const Candidate& c) {
  std::string text = c.task + (c.chosen ? " (chosen)" : "") + ": Θ " + shown(c.theta);
  for (std::size_t i = 0; i < c.factors.size(); ++i)
    text += (i ? " × " : " = ") + c.factors[i].name + " " + shown(c.factors[i].value, 3) + (c.factors[i].failed ? " (infeasible)" : "");
  if (!c.notes.empty()) text += "\n" + c.notes;
  return text;
}

constexpr double kRow = 16, kTop = 44, kLabelW = 84, kThetaW = 230, kFactorW = 74;

void columnHeads(std::ostringstream& svg, const std::vector<Factor>& factors) {
  const char* text = "font-family='sans-serif' font-size='11' fill='#333'";
  svg << "<text x='" << kLabelW << "' y='" << kTop - 6 << "' " << text << " font-weight='bold'>Θ (bar: share of the loop's best)</text>";
  for (std::size_t i = 0; i < factors.size(); ++i)
    svg << "<text x='" << kLabelW + kThetaW + 60 + kFactorW * double(i) << "' y='" << kTop - 6 << "' " << text << ">"
        << escaped(factors[i].name) << "</text>";
}

void candidateRow(std::ostringstream& svg, const Candidate& c, double y, double best) {
  const char* grey = "#c4c4c4";
  const bool live = c.feasible && c.theta > 0;
  svg << "<g><title>" << escaped(hoverText(c)) << "</title>";
  if (c.chosen) svg << "<rect x='0' y='" << y - 1 << "' width='100%' height='" << kRow << "' fill='#fff3d6'/>";
  svg << "<text x='4' y='" << y + 11 << "' font-family='monospace' font-size='11' fill='" << (live ? "#222" : "#999")
      << "'" << (c.chosen ? " font-weight='bold'" : "") << ">" << escaped(c.task) << (c.chosen ? " ★" : "") << "</text>";
  const double w = best > 0 && live ? kThetaW * c.theta / best : 0;
  svg << "<rect x='" << kLabelW << "' y='" << y + 2 << "' width='" << kThetaW << "' height='" << kRow - 5
      << "' fill='#f2f2f2'/><rect x='" << kLabelW << "' y='" << y + 2 << "' width='" << fixed(w, 1) << "' height='"
      << kRow - 5 << "' fill='" << (live ? seriesColour(0) : grey) << "'/>";
  svg << "<text x='" << kLabelW + kThetaW + 4 << "' y='" << y + 11 << "' font-family='sans-serif' font-size='10.5' fill='"
      << (live ? "#222" : "#999") << "'>" << (live ? shown(c.theta, 3) : c.feasible ? "0 (gate)" : "infeasible") << "</text>";
  for (std::size_t i = 0; i < c.factors.size(); ++i) {
    const Factor& f = c.factors[i];
    const double x = kLabelW + kThetaW + 60 + kFactorW * double(i);
    const double v = std::isfinite(f.value) ? std::clamp(f.value, 0.0, 1.0) : 0.0;
    svg << "<rect x='" << x << "' y='" << y + 3 << "' width='" << kFactorW - 14 << "' height='" << kRow - 7
        << "' fill='#f2f2f2'/>";
    if (f.failed)
      svg << "<text x='" << x + 2 << "' y='" << y + 11 << "' font-family='sans-serif' font-size='10.5' fill='#b00'>✕ infeasible</text>";
    else
      svg << "<rect x='" << x << "' y='" << y + 3 << "' width='" << fixed((kFactorW - 14) * v, 1) << "' height='"
          << kRow - 7 << "' fill='" << (live ? seriesColour(i + 1) : grey) << "'/>";
  }
  svg << "</g>";
}

std::string loopPlot(const std::vector<Candidate>& candidates, int loop) {
  double best = 0;
  for (const auto& c : candidates) best = std::max(best, c.feasible ? c.theta : 0.0);
  const double width = kLabelW + kThetaW + 60 + kFactorW * 6 + 4;
  const double height = kTop + kRow * double(candidates.size()) + 8;
  std::ostringstream svg;
  svg << "<svg xmlns='http://www.w3.org/2000/svg' width='" << width << "' height='" << height << "' viewBox='0 0 " << width
      << " " << height << "' role='img' aria-label='Θ of the candidates after loop " << loop
      << "'><rect width='100%' height='100%' fill='#fff'/>";
  svg << "<text x='4' y='14' font-family='sans-serif' font-size='11' fill='#333' font-weight='bold'>Loop " << loop
      << ": Θ of every candidate support change and its factors (grey: infeasible or gated, hover for the reason; ★ "
         "chosen)</text>";
  if (!candidates.empty()) columnHeads(svg, candidates.front().factors);
  for (std::size_t i = 0; i < candidates.size(); ++i) candidateRow(svg, candidates[i], kTop + kRow * double(i), best);
  svg << "</svg>";
  return svg.str();
}

}  // namespace

std::string thetaPlots(const RunFolder& run) {
  if (run.tasks.empty()) return "<p class=meta>No candidates were scored (tasks.csv is empty or absent).</p>";
  std::map<int, std::string> chosen;
  for (const auto& row : run.loops.rows) chosen[int(run.loops.number(row, "loop"))] = run.loops.field(row, "chosen_task");
  std::map<int, std::vector<Candidate>> by_loop;
  for (const auto& row : run.tasks.rows) {
    const int loop = int(run.tasks.number(row, "loop"));
    by_loop[loop].push_back(candidateOf(run, row, chosen[loop]));
  }
  std::ostringstream html;
  for (const auto& [loop, candidates] : by_loop) html << "<div class=scroll>" << loopPlot(candidates, loop) << "</div>";
  return html.str();
}

}  // namespace aom::report
