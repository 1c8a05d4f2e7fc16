#pragma once
// Pictures and the one-page report of a run folder: the model seen from the
// six sides of its OBB (the method's Fig. 7/8) and report.html, which shows
// every table, figure and metric of the folder and reads offline.
#include <string>

#include <aom/types.hpp>

namespace aom::report {

/// model_view_{+x,-x,+y,-y,+z,-z}.png in `folder`: orthographic splats of the
/// coloured points looking at the box from each side, with the box's edges.
/// `obb` and `model` in the same frame.
void writeModelViews(const std::string& folder, const PointCloud& model, const Obb& obb, int size_px = 480);

/// report.html in `run_folder` from what the folder holds (metrics.json,
/// loops.csv, tasks.csv, the pictures, the log's last lines).
void writeReportHtml(const std::string& run_folder);

}  // namespace aom::report
