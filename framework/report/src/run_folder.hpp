#pragma once
// What a run folder holds, read once for the report: metrics.json, the CSV
// tables, the resolved config's headline settings and the versions.
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace aom::report {

/// A CSV file: its header and rows (quoted fields may hold commas).
struct CsvTable {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  bool empty() const { return rows.empty(); }
  /// Index of a column; -1 when the file has no such column.
  int column(const std::string& name) const;
  /// The field of `row` in column `name`; "" when absent.
  const std::string& field(const std::vector<std::string>& row, const std::string& name) const;
  /// The field as a number; NaN when absent or not a number.
  double number(const std::vector<std::string>& row, const std::string& name) const;
};

/// Reads `path`; an absent file is an empty table.
CsvTable readCsv(const std::filesystem::path& path);
std::vector<std::string> csvFields(const std::string& line);

struct RunFolder {
  std::filesystem::path path;
  std::string name;            ///< the folder's name
  nlohmann::json metrics;      ///< metrics.json
  CsvTable loops, tasks, verdicts, steps, quality;
  std::string config_source;   ///< the file config.yaml was resolved from
  std::string object;          ///< world.object, or the replayed recording
  std::string seed, aom_version, scorer;
  double cost_weight = 0.1;    ///< task_scorer.cost_weight (product's path utility)

  bool hasTruth() const { return metrics.contains("completeness_3mm"); }
  bool has(const std::string& file) const;
  /// A number from metrics.json; NaN when absent.
  double metric(const std::string& key) const;
};

/// Reads the folder; throws Error naming the file, the rule and the fix when
/// it is not a finished run folder (no metrics.json, or one that does not parse).
RunFolder readRunFolder(const std::filesystem::path& folder);

}  // namespace aom::report
