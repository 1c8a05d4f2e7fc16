#pragma once
// The run report's first screen: the summary card (did it work, how well),
// the loops in the method's Table 1 layout and the support changes (where it
// went wrong).
#include <string>

#include "run_folder.hpp"

namespace aom::report {

/// Object, config and seed, verdict, loops, the figures against the truth,
/// times, version and the folder's files (the caller puts it in a card).
std::string summaryCard(const RunFolder& run);
/// One row per loop: OBB (mm), map size, the five voxel states, closure, the change chosen after it.
std::string loopsTable(const RunFolder& run);
/// Each support change chosen, how it went, and the actions the camera did not pass.
std::string supportChanges(const RunFolder& run);

/// "complete", or "incomplete" with the stop reason's first clause.
std::string verdictText(const RunFolder& run);

}  // namespace aom::report
