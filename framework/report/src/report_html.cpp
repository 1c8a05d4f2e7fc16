// report.html: the summary first (did it work, how well, where did it fail),
// then the plots, the 3-D model, the candidates and the tables; metrics.json
// and the other files are linked, not dumped. Pictures are linked by
// relative name, so the folder reads offline as a whole.
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>

#include <aom/errors.hpp>
#include <aom/whole_file.hpp>

#include "aom/report/report.hpp"
#include "html.hpp"
#include "run_folder.hpp"
#include "run_plots.hpp"
#include "summary.hpp"
#include "viewer.hpp"

namespace aom::report {
namespace {
namespace fs = std::filesystem;

std::vector<std::string> filesLike(const fs::path& folder, const std::string& prefix, const std::string& extension) {
  std::vector<std::string> names;
  for (const auto& entry : fs::directory_iterator(folder)) {
    const std::string name = entry.path().filename().string();
    if (name.rfind(prefix, 0) == 0 && entry.path().extension() == extension) names.push_back(name);
  }
  std::sort(names.begin(), names.end());
  return names;
}

std::string pictures(const fs::path& folder, const std::string& prefix, int width) {
  std::ostringstream html;
  html << "<div class=pictures>";
  for (const auto& name : filesLike(folder, prefix, ".png"))
    html << "<figure><a href='" << escaped(name) << "'><img src='" << escaped(name) << "' width='" << width
         << "' alt='" << escaped(name) << "'></a><figcaption>" << escaped(name) << "</figcaption></figure>";
  html << "</div>";
  return html.str();
}

/// The log's warnings and errors (the first `count`): where the run had
/// trouble. Not its last lines: aom run logs on after writing the page, and
/// `aom report` must give the same page from the folder.
std::string logProblems(const fs::path& path, std::size_t count) {
  std::ifstream in(path);
  std::string shown_lines;
  std::size_t found = 0;
  for (std::string line; std::getline(in, line);) {
    const std::size_t level = line.find(' ');
    if (level == std::string::npos || (line.compare(level, 9, " warning ") != 0 && line.compare(level, 7, " error ") != 0))
      continue;
    if (++found <= count) shown_lines += line + "\n";
  }
  if (found == 0) return "<p class=meta>no warnings or errors in the log</p>";
  return "<details><summary>" + std::to_string(found) + " warnings and errors" +
         (found > count ? " (the first " + std::to_string(count) + ")" : std::string()) + "</summary><pre>" +
         escaped(shown_lines) + "</pre></details>";
}

/// metrics.json's scalars (objects flattened with '.'), lists left to the file.
void scalarRows(const nlohmann::json& j, const std::string& prefix, std::vector<std::vector<std::string>>& rows) {
  for (const auto& [key, value] : j.items()) {
    const std::string name = prefix.empty() ? key : prefix + "." + key;
    if (value.is_object()) scalarRows(value, name, rows);
    else if (value.is_array()) rows.push_back({"<td class=l>" + escaped(name) + "</td>", std::to_string(value.size()) + " items (in the file)"});
    else if (value.is_number_float()) rows.push_back({"<td class=l>" + escaped(name) + "</td>", shown(value.get<double>(), 6)});
    else rows.push_back({"<td class=l>" + escaped(name) + "</td>", "<td class=l>" + folded(value.is_string() ? value.get<std::string>() : value.dump(), 90) + "</td>"});
  }
}

std::string metricsSection(const RunFolder& run) {
  std::vector<std::vector<std::string>> rows;
  scalarRows(run.metrics, "", rows);
  return "<h2>Metrics <small>(<a href='metrics.json'>metrics.json</a>)</small></h2><details><summary>every scalar in "
         "metrics.json (" + std::to_string(rows.size()) + ")</summary>" + htmlTable({"key", "value"}, rows) + "</details>\n";
}

std::string section(const std::string& title, const std::string& body, const std::string& id = "") {
  return "<h2" + (id.empty() ? std::string() : " id='" + id + "'") + ">" + title + "</h2>\n" + body + "\n";
}

std::string plots(const std::string& body) { return "<div class=plots>" + body + "</div>"; }

std::string tables(const RunFolder& run) {
  std::ostringstream html;
  if (!run.tasks.empty())
    html << "<details><summary>Every candidate's factors (<a href='tasks.csv'>tasks.csv</a>, " << run.tasks.rows.size()
         << " rows)</summary>" << scrollingTable(run.tasks) << "</details>";
  if (!run.verdicts.empty())
    html << "<details><summary>The camera's verdict on every action (<a href='verdicts.csv'>verdicts.csv</a>, "
         << run.verdicts.rows.size() << " rows)</summary>" << scrollingTable(run.verdicts) << "</details>";
  if (!run.loops.empty())
    html << "<details><summary>loops.csv as written</summary>" << scrollingTable(run.loops) << "</details>";
  return html.str();
}

}  // namespace

std::string runReportHtml(const std::string& run_folder) {
  const RunFolder run = readRunFolder(run_folder);
  std::ostringstream html;
  html << "<!DOCTYPE html>\n<html lang=en><head><meta charset='utf-8'><meta name=viewport content='width=device-width'>"
       << "<title>aom run " << escaped(run.name) << "</title><style>" << pageStyle() << "</style></head><body>\n";
  html << "<h1>aom run <code>" << escaped(run.name) << "</code></h1>\n";
  html << "<div class=top><div class=card>" << summaryCard(run) << "<h3>Support changes</h3>" << supportChanges(run)
       << "</div>" << viewerSection(run) << "</div>\n";
  html << "<h3>Loops (the method's Table 1)</h3>" << loopsTable(run);
  html << section("How the run went", plots(voxelPlots(run) + poseErrorPlots(run) + registrationPlots(run)), "plots");
  html << section("Candidate support changes: Θ and its factors", thetaPlots(run), "candidates");
  html << section("Registration quality before and after loop optimisation (Fig. 6)", plots(qualityHistograms(run)));
  html << section("The model from the six sides of its OBB (Fig. 7/8)", pictures(run.path, "model_view_", 200));
  if (run.has("segmentation.png"))
    html << section("What was segmented in the first frame (object, table inliers, other clusters; table.yaml)",
                    pictures(run.path, "segmentation", 640));
  html << section("Tables", tables(run));
  html << metricsSection(run);
  html << "<h2>Warnings and errors in the log <small>(<a href='aom.log'>aom.log</a>)</small></h2>"
       << logProblems(run.path / "aom.log", 60) << "\n</body></html>\n";
  return html.str();
}

void writeReportHtml(const std::string& run_folder) {
  const std::string page = runReportHtml(run_folder);
  const fs::path path = fs::path(run_folder) / "report.html";
  writeFileWhole(path.string(), {page});
}

}  // namespace aom::report
