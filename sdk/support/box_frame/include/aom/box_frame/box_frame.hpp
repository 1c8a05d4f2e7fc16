#pragma once
// The model in the frame B of its oriented bounding box, the points near one
// side of the box, and 2-D convex hulls with margins: the geometry that the
// grasp evaluators and the stability checkers judge a support change on.
// CGAL stays in the .cpp (its 2-D convex hull).
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <aom/types.hpp>

namespace aom::box_frame {

/// The finite model points (and normals, when the cloud has them) in the box frame B.
struct BoxCloud {
  std::vector<Eigen::Vector3d> points;
  std::vector<Eigen::Vector3d> normals;  ///< empty, or one unit normal per point
  bool hasNormals() const { return !normals.empty(); }
};

/// Why the model and box cannot be judged at all (empty model, no finite
/// point, a box with a non-rigid pose or non-positive extents); nullopt when fine.
std::optional<std::string> unusableInput(const PointCloud& model_W, const Obb& obb);

BoxCloud toBoxFrame(const PointCloud& model_W, const Obb& obb);

/// The box axis of a side (0, 1, 2) and its sign (+1, -1).
int axisOf(ObbSide side);
double signOf(ObbSide side);
/// The two axes spanning a side's plane, in increasing order.
std::pair<int, int> planeAxes(int axis);

/// 2-D coordinates (on `planeAxes(axisOf(side))`) of the points whose distance
/// to the side's plane is at most `band` (inside or just outside the box).
/// `indices`, when given, receives the index of each selected point.
std::vector<Eigen::Vector2d> pointsNearSide(const BoxCloud& cloud, const Obb& obb, ObbSide side, double band,
                                            std::vector<std::size_t>* indices = nullptr);
/// Every point projected onto a side's plane: the model's footprint on it.
std::vector<Eigen::Vector2d> projectOntoSide(const BoxCloud& cloud, ObbSide side);

/// A convex polygon, counter-clockwise; fewer than 3 vertices when degenerate.
struct Hull {
  std::vector<Eigen::Vector2d> vertices;
  double area = 0.0;
  bool degenerate() const { return vertices.size() < 3 || area <= 0.0; }
};
Hull convexHull(const std::vector<Eigen::Vector2d>& points);

/// Distance from q to the hull's boundary: positive inside, negative outside.
double signedMargin(const Hull& hull, const Eigen::Vector2d& q);

/// Score of a margin relative to the hull's size: margin / (½ √area), clamped
/// to [0, 1] (1 = as deep inside as the centre of a square of that area).
double marginScore(const Hull& hull, double margin);

}  // namespace aom::box_frame
