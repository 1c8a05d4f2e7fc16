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
/// Throws InvalidInputError naming the cause for an empty model, fewer than
/// four finite points, or an edge shorter than `min_extent` (a flat object).
Obb computeObb(const PointCloud& model_W, const ObbOptions& options = {});

}  // namespace aom::planning
