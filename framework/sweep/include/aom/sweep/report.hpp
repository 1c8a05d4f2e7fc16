#pragma once
// sweep_report.html: one self-contained page (inline CSS and SVG, no script,
// nothing fetched) with a plot per metric, the comparison and summary tables,
// the failed cells with their log tails, and every cell.
#include <string>

#include "aom/sweep/plan.hpp"

namespace aom::sweep {

struct Collected;

std::string sweepReportHtml(const SweepPlan& plan, const Collected& collected);

}  // namespace aom::sweep
