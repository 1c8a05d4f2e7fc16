#include "run_folder.hpp"

#include <cmath>
#include <fstream>

#include <yaml-cpp/yaml.h>

#include <aom/errors.hpp>

namespace aom::report {
namespace fs = std::filesystem;
namespace {

std::string scalarAt(const YAML::Node& root, const std::string& section, const std::string& key) {
  const YAML::Node node = root[section];
  if (!node || !node.IsMap() || !node[key] || !node[key].IsScalar()) return "";
  return node[key].as<std::string>();
}

/// The first line of config.yaml names the file it was resolved from.
std::string resolvedFrom(const fs::path& config) {
  std::ifstream in(config);
  std::string line;
  std::getline(in, line);
  const std::string marker = "resolved from ";
  const auto at = line.find(marker);
  if (at == std::string::npos) return "";
  std::string source = line.substr(at + marker.size());
  return source.substr(0, source.find(':'));
}

void readConfig(RunFolder& run) {
  const fs::path config = run.path / "config.yaml";
  if (!fs::exists(config)) return;
  run.config_source = resolvedFrom(config);
  try {
    const YAML::Node root = YAML::LoadFile(config.string());
    if (root["seed"]) run.seed = root["seed"].as<std::string>();
    run.object = scalarAt(root, "world", "object");
    if (run.object.empty()) run.object = scalarAt(root, "camera", "recording");
    run.scorer = scalarAt(root, "task_scorer", "plugin");
    const std::string weight = scalarAt(root, "task_scorer", "cost_weight");
    if (!weight.empty()) run.cost_weight = std::stod(weight);
  } catch (const std::exception& error) {
    throw Error(config.string() + ": cannot be read as YAML (" + error.what() +
                "); it is written by aom run, so restore it from the run or re-run");
  }
}

void readVersion(RunFolder& run) {
  const fs::path versions = run.path / "versions.yaml";
  if (!fs::exists(versions)) return;
  try {
    const YAML::Node root = YAML::LoadFile(versions.string());
    if (root["aom"]) run.aom_version = root["aom"].as<std::string>();
  } catch (const std::exception&) {  // the version is a label; the page shows "unknown"
  }
}

}  // namespace

int CsvTable::column(const std::string& name) const {
  for (std::size_t i = 0; i < header.size(); ++i)
    if (header[i] == name) return int(i);
  return -1;
}

const std::string& CsvTable::field(const std::vector<std::string>& row, const std::string& name) const {
  static const std::string none;
  const int i = column(name);
  return i >= 0 && std::size_t(i) < row.size() ? row[std::size_t(i)] : none;
}

double CsvTable::number(const std::vector<std::string>& row, const std::string& name) const {
  const std::string& text = field(row, name);
  if (text.empty()) return NAN;
  char* end = nullptr;
  const double value = std::strtod(text.c_str(), &end);
  return end != nullptr && *end == '\0' ? value : NAN;
}

std::vector<std::string> csvFields(const std::string& line) {
  std::vector<std::string> fields(1);
  bool quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (c == '"' && quoted && i + 1 < line.size() && line[i + 1] == '"') fields.back() += '"', ++i;
    else if (c == '"') quoted = !quoted;
    else if (c == ',' && !quoted) fields.emplace_back();
    else if (c != '\r') fields.back() += c;
  }
  return fields;
}

CsvTable readCsv(const fs::path& path) {
  CsvTable table;
  std::ifstream in(path);
  std::string line;
  if (!in || !std::getline(in, line)) return table;
  table.header = csvFields(line);
  while (std::getline(in, line))
    if (!line.empty()) table.rows.push_back(csvFields(line));
  return table;
}

bool RunFolder::has(const std::string& file) const { return fs::exists(path / file); }

double RunFolder::metric(const std::string& key) const {
  const auto it = metrics.find(key);
  return it != metrics.end() && it->is_number() ? it->get<double>() : NAN;
}

RunFolder readRunFolder(const fs::path& folder) {
  if (!fs::is_directory(folder))
    throw Error("'" + folder.string() + "' is not a folder; give a run folder of aom run (runs/NAME-TIMESTAMP)");
  const fs::path metrics = folder / "metrics.json";
  std::ifstream in(metrics);
  if (!in)
    throw Error(metrics.string() + " is missing: a report needs a finished run (aom run writes metrics.json at its end); "
                "finish the run with `aom run --resume " + folder.string() + "` or give another folder");
  RunFolder run;
  run.path = folder;
  const fs::path normal = fs::absolute(folder).lexically_normal();
  const fs::path named = normal.has_filename() ? normal : normal.parent_path();
  run.name = named.filename().string();
  if (run.name == "run" && named.has_parent_path())  // a sweep cell's run: CELL_ID/run
    run.name = named.parent_path().filename().string() + "/run";
  try {
    in >> run.metrics;
  } catch (const std::exception& error) {
    throw Error(metrics.string() + ": not valid JSON (" + error.what() +
                "); aom run writes it at its end: re-run, or run `aom eval " + folder.string() + "` to rewrite its figures");
  }
  if (!run.metrics.is_object())
    throw Error(metrics.string() + ": expected a JSON object of metrics, found " + std::string(run.metrics.type_name()) +
                "; re-run to rewrite it");
  run.loops = readCsv(folder / "loops.csv");
  run.tasks = readCsv(folder / "tasks.csv");
  run.verdicts = readCsv(folder / "verdicts.csv");
  run.steps = readCsv(folder / "steps.csv");
  run.quality = readCsv(folder / "registration_quality.csv");
  readConfig(run);
  readVersion(run);
  return run;
}

}  // namespace aom::report
