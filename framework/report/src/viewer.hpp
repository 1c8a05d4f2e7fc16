#pragma once
// The report's 3-D viewer: model.ply's points (at most kMaxViewerPoints,
// every k-th), mesh.ply (simplified by vertex clustering above
// kMaxViewerTriangles) and the model's OBB, embedded in the page with the
// bundled three.js, so the page needs no network.
#include <string>

#include "aom/report/report.hpp"
#include "run_folder.hpp"

namespace aom::report {

/// The viewer's controls, canvas, legend, data and script; a note instead
/// when the folder has no model.
std::string viewerSection(const RunFolder& run);

/// three.js, OrbitControls and framework/report/web/viewer.js, minified
/// (embedded at build time).
const char* viewerScript();

}  // namespace aom::report
