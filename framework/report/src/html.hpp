#pragma once
// Small pieces of the report pages: escaping, numbers as shown, the shared
// style sheet and tables that scroll inside themselves instead of widening
// the page.
#include <string>
#include <vector>

#include <aom/report/html_text.hpp>

#include "run_folder.hpp"

namespace aom::report {

/// `digits` significant digits; "–" for NaN.
std::string shown(double value, int digits = 4);
/// Fixed decimals; "–" for NaN.
std::string fixed(double value, int decimals);
/// A share in [0, 1] as a percentage with one decimal.
std::string percent(double share);

/// The style sheet every aom page shares (run, comparison); plain CSS.
const char* pageStyle();

/// Long text folded: the first words as the summary, the rest on a click.
std::string folded(const std::string& text, std::size_t keep = 70);

/// A CSV table inside a horizontally scrolling box; fields longer than
/// `fold_at` characters are folded.
std::string scrollingTable(const CsvTable& table, std::size_t fold_at = 90);

/// A table from already formatted cells (escaped by the caller).
std::string htmlTable(const std::vector<std::string>& header, const std::vector<std::vector<std::string>>& rows,
                      const std::string& css_class = "");

}  // namespace aom::report
