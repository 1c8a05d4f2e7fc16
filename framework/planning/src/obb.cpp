// Oriented bounding boxes of the model (see obb.hpp for the contract).
// CGAL is used for every geometric construction: the 2-D convex hull and the
// minimum-area rectangle (Min_quadrilateral_2) for the upright box, and the
// optimal 3-D OBB (Eigen traits) for the comparison method.
#include "aom/planning/obb.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <iterator>
#include <sstream>
#include <vector>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/convex_hull_2.h>
#include <CGAL/min_quadrilateral_2.h>
#include <CGAL/optimal_bounding_box.h>

#include <aom/errors.hpp>

namespace aom::planning {
namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point2 = Kernel::Point_2;
using Point3 = Kernel::Point_3;

std::string formatExtents(const Eigen::Vector3d& e) {
  std::ostringstream out;
  out.precision(4);
  out << e.x() << " x " << e.y() << " x " << e.z() << " m";
  return out.str();
}

/// The finite points of the model; at least four, else the box is undefined.
std::vector<Eigen::Vector3d> finitePoints(const PointCloud& model_W) {
  if (model_W.empty())
    throw InvalidInputError("computeObb: the model is empty (0 points); segment and fuse at least one view first");
  std::vector<Eigen::Vector3d> points;
  points.reserve(model_W.size());
  for (const auto& p : model_W.xyz)
    if (p.allFinite()) points.push_back(p.cast<double>());
  if (points.size() < 4)
    throw InvalidInputError("computeObb: " + std::to_string(points.size()) + " finite points of " +
                            std::to_string(model_W.size()) +
                            " (the rest are NaN or infinite); a box needs at least 4; check the segmentation");
  return points;
}

/// Unit vector in the table plane, flipped to point to +x of W (within ±90°);
/// exactly along ±y of W it points to +y, so the choice is deterministic.
Eigen::Vector3d towardsPlusX(Eigen::Vector3d v) {
  constexpr double kTie = 1e-9;
  if (v.x() < -kTie || (std::abs(v.x()) <= kTie && v.y() < 0)) v = -v;
  return v;
}

void throwIfDegenerate(const Eigen::Vector3d& extents, const ObbOptions& options) {
  if (extents.minCoeff() >= options.min_extent) return;
  std::ostringstream out;
  out << "computeObb (" << options.method << "): degenerate box " << formatExtents(extents)
      << ": an edge is shorter than min_extent " << options.min_extent
      << " m (a flat or thin object, or a single surface seen edge-on); model more views first or lower min_extent";
  throw InvalidInputError(out.str());
}

/// Footprint hull (CCW) of the points; fewer than 3 vertices: the points lie on a line.
std::vector<Point2> footprintHull(const std::vector<Eigen::Vector3d>& points) {
  std::vector<Point2> footprint;
  footprint.reserve(points.size());
  for (const auto& p : points) footprint.emplace_back(p.x(), p.y());
  std::vector<Point2> hull;
  CGAL::convex_hull_2(footprint.begin(), footprint.end(), std::back_inserter(hull));
  return hull;
}

Obb uprightBox(const std::vector<Eigen::Vector3d>& points, const ObbOptions& options) {
  const std::vector<Point2> hull = footprintHull(points);
  double z_min = points.front().z(), z_max = z_min;
  for (const auto& p : points) z_min = std::min(z_min, p.z()), z_max = std::max(z_max, p.z());
  if (hull.size() < 3) {
    // The footprint is a segment or a point: its rectangle has no width, whatever min_extent says.
    std::ostringstream out;
    out << "computeObb (upright): degenerate box: the footprint of the " << points.size()
        << " points is a line or a point (hull of " << hull.size() << " vertices, height " << z_max - z_min
        << " m), an edge is shorter than min_extent " << options.min_extent
        << " m; model more views of the object first";
    throw InvalidInputError(out.str());
  }
  std::vector<Point2> rectangle;
  CGAL::min_rectangle_2(hull.begin(), hull.end(), std::back_inserter(rectangle));
  const Eigen::Vector2d r0(rectangle[0].x(), rectangle[0].y()), r1(rectangle[1].x(), rectangle[1].y()),
      r2(rectangle[2].x(), rectangle[2].y());
  Eigen::Vector2d side_a = r1 - r0, side_b = r2 - r1;
  // x is the shorter side; on a tie the side nearer W x, for determinism.
  const bool swap = side_b.norm() < side_a.norm() ||
                    (side_b.norm() == side_a.norm() && std::abs(side_b.x()) > std::abs(side_a.x()));
  if (swap) std::swap(side_a, side_b);
  Obb obb;
  obb.extents = {side_a.norm(), side_b.norm(), z_max - z_min};
  throwIfDegenerate(obb.extents, options);
  const Eigen::Vector3d x = towardsPlusX(Eigen::Vector3d(side_a.x(), side_a.y(), 0.0).normalized());
  const Eigen::Vector3d z = Eigen::Vector3d::UnitZ();
  obb.T_W_B.linear() << x, z.cross(x), z;
  const Eigen::Vector2d centre = 0.5 * (r0 + r2);  // the rectangle's diagonal midpoint
  obb.T_W_B.translation() = Eigen::Vector3d(centre.x(), centre.y(), 0.5 * (z_min + z_max));
  return obb;
}

/// CGAL's OBB corners are (xmin,ymin,zmin), (xmax,ymin,zmin), _, (xmin,ymax,zmin),
/// _, (xmin,ymin,zmax), ... in its rotated frame (make_hexahedron order), so the
/// edges from corner 0 to corners 1, 3 and 5 are the box's three axes.
struct Edge {
  Eigen::Vector3d direction;  ///< unit
  double length = 0.0;
};

std::array<Edge, 3> edgesOf(const std::array<Point3, 8>& corners) {
  std::array<Edge, 3> edges;
  const int ends[3] = {1, 3, 5};
  for (int i = 0; i < 3; ++i) {
    const Point3& c = corners[ends[i]];
    const Eigen::Vector3d v(c.x() - corners[0].x(), c.y() - corners[0].y(), c.z() - corners[0].z());
    edges[i] = {v.norm() > 0 ? Eigen::Vector3d(v.normalized()) : Eigen::Vector3d::Zero(), v.norm()};
  }
  // A flat set gives a zero edge without a direction: it is the other two's normal.
  for (int i = 0; i < 3; ++i)
    if (edges[i].length < 1e-12)
      edges[i].direction = edges[(i + 1) % 3].direction.cross(edges[(i + 2) % 3].direction).normalized();
  return edges;
}

Obb full3dBox(const std::vector<Eigen::Vector3d>& points, const ObbOptions& options) {
  std::vector<Point3> input;
  input.reserve(points.size());
  for (const auto& p : points) input.emplace_back(p.x(), p.y(), p.z());
  std::array<Point3, 8> corners;
  // A fixed seed: CGAL's evolutionary search is random, the box must not be.
  CGAL::oriented_bounding_box(input, corners, CGAL::parameters::use_convex_hull(true).random_seed(0));
  std::array<Edge, 3> edges = edgesOf(corners);
  // z: the edge nearest W z; x: the shorter of the other two.
  std::sort(edges.begin(), edges.end(),
            [](const Edge& a, const Edge& b) { return std::abs(a.direction.z()) > std::abs(b.direction.z()); });
  if (edges[2].length < edges[1].length) std::swap(edges[1], edges[2]);
  Obb obb;
  obb.extents = {edges[1].length, edges[2].length, edges[0].length};
  throwIfDegenerate(obb.extents, options);
  const Eigen::Vector3d z = edges[0].direction.z() < 0 ? Eigen::Vector3d(-edges[0].direction) : edges[0].direction;
  Eigen::Vector3d x = edges[1].direction;
  // Point x to +x of W within ±90° (as upright), judged on its table-plane part.
  if (x.x() < -1e-9 || (std::abs(x.x()) <= 1e-9 && x.y() < 0)) x = -x;
  obb.T_W_B.linear() << x, z.cross(x), z;
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  for (const auto& c : corners) centre += Eigen::Vector3d(c.x(), c.y(), c.z()) / 8.0;
  obb.T_W_B.translation() = centre;
  return obb;
}

}  // namespace

Obb computeObb(const PointCloud& model_W, const ObbOptions& options) {
  if (options.method != "upright" && options.method != "full_3d")
    throw InvalidInputError("computeObb: unknown method '" + options.method +
                            "'; accepted: upright (z along the table normal, the method's), full_3d (CGAL 3-D OBB)");
  const std::vector<Eigen::Vector3d> points = finitePoints(model_W);
  return options.method == "upright" ? uprightBox(points, options) : full3dBox(points, options);
}

}  // namespace aom::planning
