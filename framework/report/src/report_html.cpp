// report.html: every table, figure and metric of a run folder on one page.
// Pictures are linked by relative name, so the folder reads offline as a whole.
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>

#include <aom/errors.hpp>

#include "aom/report/report.hpp"

namespace aom::report {
namespace {
namespace fs = std::filesystem;

std::string readText(const fs::path& path) {
  std::ifstream in(path);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

std::string escaped(const std::string& text) {
  std::string out;
  for (const char c : text) {
    if (c == '<') out += "&lt;";
    else if (c == '>') out += "&gt;";
    else if (c == '&') out += "&amp;";
    else out += c;
  }
  return out;
}

/// Splits one CSV line; quoted fields may hold commas.
std::vector<std::string> csvFields(const std::string& line) {
  std::vector<std::string> fields(1);
  bool quoted = false;
  for (const char c : line) {
    if (c == '"') quoted = !quoted;
    else if (c == ',' && !quoted) fields.emplace_back();
    else fields.back() += c;
  }
  return fields;
}

void csvTable(std::ostream& html, const fs::path& path, const std::string& title) {
  if (!fs::exists(path)) return;
  html << "<h2>" << title << " <small>(" << path.filename().string() << ")</small></h2>\n<table>\n";
  std::ifstream in(path);
  bool header = true;
  for (std::string line; std::getline(in, line);) {
    html << "<tr>";
    for (const auto& field : csvFields(line)) html << (header ? "<th>" : "<td>") << escaped(field) << (header ? "</th>" : "</td>");
    html << "</tr>\n";
    header = false;
  }
  html << "</table>\n";
}

std::vector<std::string> filesLike(const fs::path& folder, const std::string& prefix, const std::string& extension) {
  std::vector<std::string> names;
  for (const auto& entry : fs::directory_iterator(folder)) {
    const std::string name = entry.path().filename().string();
    if (name.rfind(prefix, 0) == 0 && entry.path().extension() == extension) names.push_back(name);
  }
  std::sort(names.begin(), names.end());
  return names;
}

void pictures(std::ostream& html, const fs::path& folder, const std::string& prefix, const std::string& extension,
              const std::string& title, int width) {
  const auto names = filesLike(folder, prefix, extension);
  if (names.empty()) return;
  html << "<h2>" << title << "</h2>\n<div class=\"pictures\">\n";
  for (const auto& name : names)
    html << "<figure><img src=\"" << name << "\" width=\"" << width << "\"><figcaption>" << name
         << "</figcaption></figure>\n";
  html << "</div>\n";
}

std::string lastLines(const fs::path& path, std::size_t count) {
  std::vector<std::string> lines;
  std::ifstream in(path);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  std::string tail;
  for (std::size_t i = lines.size() > count ? lines.size() - count : 0; i < lines.size(); ++i) tail += lines[i] + "\n";
  return tail;
}

}  // namespace

void writeReportHtml(const std::string& run_folder) {
  const fs::path folder(run_folder);
  std::ofstream html(folder / "report.html");
  if (!html) throw Error("cannot write '" + (folder / "report.html").string() + "'; check that the run folder is writable");
  html << "<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>aom run " << escaped(folder.filename().string())
       << "</title>\n<style>body{font-family:sans-serif;margin:2em;max-width:1400px}table{border-collapse:collapse;"
          "font-size:12px}td,th{border:1px solid #ccc;padding:2px 6px;text-align:right}th{background:#eee}"
          "pre{background:#f6f6f6;padding:1em;overflow:auto;font-size:12px}.pictures{display:flex;flex-wrap:wrap;"
          "gap:8px}figure{margin:0}figcaption{font-size:11px;color:#555}</style></head><body>\n";
  html << "<h1>aom run: " << escaped(folder.filename().string()) << "</h1>\n";
  html << "<p>Model: <a href=\"model.ply\">model.ply</a>" << (fs::exists(folder / "mesh.ply") ? ", <a href=\"mesh.ply\">mesh.ply</a>" : "")
       << "; configuration: <a href=\"config.yaml\">config.yaml</a>; log: <a href=\"aom.log\">aom.log</a>.</p>\n";
  if (fs::exists(folder / "metrics.json"))
    html << "<h2>Metrics <small>(metrics.json)</small></h2>\n<pre>" << escaped(readText(folder / "metrics.json")) << "</pre>\n";
  csvTable(html, folder / "loops.csv", "Loops: OBB, voxel map and its states (the method's Table 1)");
  pictures(html, folder, "model_view_", ".png", "The model from the six sides of its OBB (Fig. 7/8)", 320);
  pictures(html, folder, "quality_", ".svg", "Registration quality before and after loop optimisation (Fig. 6)", 520);
  csvTable(html, folder / "tasks.csv", "Candidate support changes: factors and Θ");
  html << "<h2>End of the log</h2>\n<pre>" << escaped(lastLines(folder / "aom.log", 25)) << "</pre>\n</body></html>\n";
}

}  // namespace aom::report
