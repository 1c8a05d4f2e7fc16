#include <aom/box_frame/box_frame.hpp>

#include <algorithm>
#include <cmath>
#include <iterator>
#include <limits>

#include <aom/text.hpp>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/convex_hull_2.h>

namespace aom::box_frame {
namespace {
using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point2 = Kernel::Point_2;

/// Distance from q to the segment [a, b].
double segmentDistance(const Eigen::Vector2d& q, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  const Eigen::Vector2d ab = b - a;
  const double t = ab.squaredNorm() > 0 ? std::clamp((q - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0) : 0.0;
  return (a + t * ab - q).norm();
}
}  // namespace

std::optional<std::string> unusableInput(const PointCloud& model_W, const Obb& obb) {
  if (model_W.empty()) return "the model is empty (0 points); fuse at least one view before planning";
  if (!obb.extents.allFinite() || obb.extents.minCoeff() <= 0.0)
    return "the OBB has extents " + fixed(obb.extents.x(), 3) + " x " + fixed(obb.extents.y(), 3) + " x " +
           fixed(obb.extents.z(), 3) + " m; every edge must be finite and > 0 (compute the box of a non-flat model)";
  if (!isRigid(obb.T_W_B, 1e-4)) return "the OBB pose is not a rigid transform; pass the box computeObb() returns";
  for (const auto& p : model_W.xyz)
    if (p.allFinite()) return std::nullopt;
  return "none of the model's " + std::to_string(model_W.size()) + " points is finite (all NaN or infinite)";
}

BoxCloud toBoxFrame(const PointCloud& model_W, const Obb& obb) {
  const Pose3 T_B_W = obb.T_W_B.inverse();
  const Eigen::Matrix3d R_B_W = T_B_W.linear();
  BoxCloud cloud;
  cloud.points.reserve(model_W.size());
  for (std::size_t i = 0; i < model_W.size(); ++i) {
    if (!model_W.xyz[i].allFinite()) continue;
    cloud.points.push_back(T_B_W * model_W.xyz[i].cast<double>());
    if (!model_W.hasNormals()) continue;
    const Eigen::Vector3d n = R_B_W * model_W.normals[i].cast<double>();
    // A missing normal (zero or NaN) matches no direction.
    cloud.normals.push_back(n.allFinite() && n.norm() > 1e-9 ? n.normalized() : Eigen::Vector3d::Zero());
  }
  return cloud;
}

int axisOf(ObbSide side) { return static_cast<int>(side) / 2; }
double signOf(ObbSide side) { return static_cast<int>(side) % 2 == 0 ? 1.0 : -1.0; }
std::pair<int, int> planeAxes(int axis) { return axis == 0 ? std::pair{1, 2} : axis == 1 ? std::pair{0, 2} : std::pair{0, 1}; }

std::vector<Eigen::Vector2d> pointsNearSide(const BoxCloud& cloud, const Obb& obb, ObbSide side, double band,
                                            std::vector<std::size_t>* indices) {
  const int axis = axisOf(side);
  const double plane = signOf(side) * obb.extents[axis] / 2;
  const auto [u, v] = planeAxes(axis);
  std::vector<Eigen::Vector2d> near;
  for (std::size_t i = 0; i < cloud.points.size(); ++i) {
    const Eigen::Vector3d& p = cloud.points[i];
    if (std::abs(p[axis] - plane) > band) continue;
    near.emplace_back(p[u], p[v]);
    if (indices != nullptr) indices->push_back(i);
  }
  return near;
}

std::vector<Eigen::Vector2d> projectOntoSide(const BoxCloud& cloud, ObbSide side) {
  const auto [u, v] = planeAxes(axisOf(side));
  std::vector<Eigen::Vector2d> projected;
  projected.reserve(cloud.points.size());
  for (const auto& p : cloud.points) projected.emplace_back(p[u], p[v]);
  return projected;
}

Hull convexHull(const std::vector<Eigen::Vector2d>& points) {
  std::vector<Point2> input;
  input.reserve(points.size());
  for (const auto& p : points) input.emplace_back(p.x(), p.y());
  std::vector<Point2> out;
  CGAL::convex_hull_2(input.begin(), input.end(), std::back_inserter(out));  // counter-clockwise
  Hull hull;
  for (const auto& p : out) hull.vertices.emplace_back(p.x(), p.y());
  const std::size_t n = hull.vertices.size();
  for (std::size_t i = 0; n >= 3 && i < n; ++i) {
    const Eigen::Vector2d& a = hull.vertices[i];
    const Eigen::Vector2d& b = hull.vertices[(i + 1) % n];
    hull.area += 0.5 * (a.x() * b.y() - b.x() * a.y());
  }
  return hull;
}

double signedMargin(const Hull& hull, const Eigen::Vector2d& q) {
  const std::size_t n = hull.vertices.size();
  if (n == 0) return -std::numeric_limits<double>::infinity();
  double boundary = std::numeric_limits<double>::infinity();
  bool inside = n >= 3;
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector2d& a = hull.vertices[i];
    const Eigen::Vector2d& b = hull.vertices[(i + 1) % n];
    boundary = std::min(boundary, segmentDistance(q, a, b));
    const Eigen::Vector2d ab = b - a, aq = q - a;
    if (ab.x() * aq.y() - ab.y() * aq.x() < 0) inside = false;  // right of a CCW edge: outside
  }
  return inside ? boundary : -boundary;
}

double marginScore(const Hull& hull, double margin) {
  if (hull.degenerate() || margin <= 0) return 0.0;
  return std::clamp(margin / (0.5 * std::sqrt(hull.area)), 0.0, 1.0);
}

}  // namespace aom::box_frame
