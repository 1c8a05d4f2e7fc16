#pragma once
// Pictures and the pages of a run folder: the model seen from the six sides
// of its OBB (the method's Fig. 7/8), report.html (summary first, plots as
// inline SVG, a 3-D viewer; reads offline) and the comparison of runs.
#include <cstddef>
#include <string>
#include <vector>

#include <aom/types.hpp>

namespace aom::report {

/// model_view_{+x,-x,+y,-y,+z,-z}.png in `folder`: orthographic splats of the
/// coloured points looking at the box from each side, with the box's edges.
/// `obb` and `model` in the same frame.
void writeModelViews(const std::string& folder, const PointCloud& model, const Obb& obb, int size_px = 480);

/// The page's budget: the 3-D viewer shows at most this many of model.ply's
/// points (every k-th) and of mesh.ply's triangles (vertex clustering on a
/// coarser grid until it fits), which keeps a page under 2 MB.
constexpr std::size_t kMaxViewerPoints = 30000;
constexpr std::size_t kMaxViewerTriangles = 60000;

/// The run folder's report page from what the folder holds (metrics.json,
/// loops.csv, tasks.csv, verdicts.csv, steps.csv, registration_quality.csv,
/// model.ply, mesh.ply, obb_model.json, model_truth_distance.ply, the
/// pictures, the log's warnings and errors). The same folder gives the same bytes.
/// Throws Error naming the file when the folder is not a finished run.
std::string runReportHtml(const std::string& run_folder);

/// Writes runReportHtml into RUN/report.html.
void writeReportHtml(const std::string& run_folder);

/// One run's headline figures, as `aom compare` prints them.
struct Headline {
  std::string label, value;
};
struct RunHeadlines {
  std::string folder, name;
  std::vector<Headline> rows;
};
RunHeadlines readHeadlines(const std::string& run_folder);

/// A page comparing the runs side by side (headline figures, loops, and the
/// per-frame and per-step plots overlaid). Links to each run's report are
/// relative to `page_folder`, the folder the page is written into.
std::string compareReportHtml(const std::vector<std::string>& run_folders, const std::string& page_folder);

}  // namespace aom::report
