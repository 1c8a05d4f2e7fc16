#pragma once
// Text for HTML pages, shared by the run report and the sweep report.
#include <string>

namespace aom::report {

/// `text` with & < > " ' as entities: safe in element text and in attribute
/// values quoted either way.
std::string escaped(const std::string& text);

}  // namespace aom::report
