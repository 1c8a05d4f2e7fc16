#pragma once
// Shared by the end-to-end sweep tests: reading results.csv and comparing two
// sweeps' numbers apart from timings.
#include <regex>
#include <string>
#include <vector>

#include "test_support.hpp"

namespace aom::test {

using CsvRow = std::vector<std::string>;

/// RFC 4180: fields may be quoted, quotes doubled inside.
inline std::vector<CsvRow> readCsv(const std::filesystem::path& path) {
  const std::string text = readFile(path);
  std::vector<CsvRow> rows(1);
  std::string field;
  bool quoted = false;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (quoted) {
      if (c == '"' && i + 1 < text.size() && text[i + 1] == '"') field += text[++i];
      else if (c == '"') quoted = false;
      else field += c;
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      rows.back().push_back(field);
      field.clear();
    } else if (c == '\n') {
      rows.back().push_back(field);
      field.clear();
      rows.emplace_back();
    } else {
      field += c;
    }
  }
  if (rows.back().empty()) rows.pop_back();
  return rows;
}

/// Columns that measure time (or count attempts) and so differ between two
/// runs of the same sweep: wall and compute seconds, per-stage and per-phase seconds.
inline bool isTimingColumn(const std::string& name) {
  static const std::regex timing("(.*_s|(stage|framework)_seconds\\..*|attempt)");
  return std::regex_match(name, timing);
}

/// results.csv without its timing columns, for comparing two sweeps.
inline std::vector<CsvRow> resultsWithoutTimings(const std::filesystem::path& results_csv) {
  const auto rows = readCsv(results_csv);
  std::vector<CsvRow> out;
  if (rows.empty()) return out;
  for (const auto& row : rows) {
    CsvRow kept;
    for (std::size_t c = 0; c < row.size() && c < rows[0].size(); ++c)
      if (!isTimingColumn(rows[0][c])) kept.push_back(rows[0][c] + "=" + row[c]);
    out.push_back(kept);
  }
  return out;
}

}  // namespace aom::test
