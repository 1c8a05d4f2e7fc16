#pragma once
// Oriented bounding boxes of the model for planning. The upright box (the
// method's) has its z axis along the table normal (W z): the CGAL minimum-area
// rectangle of the footprint's convex hull, height from the points. The full
// 3-D box (CGAL oriented_bounding_box) is the option for comparison.
// CGAL stays in src/obb.cpp.
#include <string>

#include <aom/types.hpp>

namespace aom::planning {

struct ObbOptions {
  /// "upright" (z along the table normal) or "full_3d" (CGAL's 3-D OBB).
  std::string method = "upright";
  /// Below this edge length (m) the box is degenerate (a flat or thin object).
  double min_extent = 0.002;
};

/// The box of `model_W` (table frame, z up). Axes: z up for "upright"; x is
/// the shorter footprint side, pointing to +x of W within ±90°, y = z × x.
/// "full_3d" follows the same rules as far as they go: z is the box axis
/// nearest W z (pointing up), x the shorter of the other two, same sign rule.
/// Non-finite points are skipped; the result is deterministic (full_3d seeds
/// CGAL's search with a fixed seed).
/// Throws InvalidInputError naming the cause for an empty model, fewer than
/// four finite points, an edge shorter than `min_extent` (a flat object; the
/// message gives the measured extents), or an unknown method.
Obb computeObb(const PointCloud& model_W, const ObbOptions& options = {});

}  // namespace aom::planning
