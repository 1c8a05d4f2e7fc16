// Surface metrics. The exact point-to-surface distances come from a CGAL AABB
// tree over the true triangles; the truth-to-model distances from a CGAL
// kd-tree over the model points. CGAL lives only in this file.
#include <algorithm>
#include <cmath>
#include <numeric>

#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>
#include <CGAL/Orthogonal_k_neighbor_search.h>
#include <CGAL/Search_traits_3.h>
#include <CGAL/Simple_cartesian.h>

#include <aom/errors.hpp>

#include "aom/evaluation/metrics.hpp"

namespace aom::evaluation {

namespace {

using K = CGAL::Simple_cartesian<double>;
using Triangles = std::vector<K::Triangle_3>;
using Primitive = CGAL::AABB_triangle_primitive<K, Triangles::const_iterator>;
using AabbTree = CGAL::AABB_tree<CGAL::AABB_traits<K, Primitive>>;
using Neighbours = CGAL::Orthogonal_k_neighbor_search<CGAL::Search_traits_3<K>>;

K::Point_3 point(const Eigen::Vector3d& p) { return {p.x(), p.y(), p.z()}; }
K::Point_3 point(const Eigen::Vector3f& p) { return {p.x(), p.y(), p.z()}; }

// Non-degenerate faces only: CGAL's distance queries assume proper triangles.
Triangles trianglesOf(const TriangleMesh& mesh) {
  Triangles triangles;
  triangles.reserve(mesh.faces.size());
  for (const auto& f : mesh.faces) {
    K::Triangle_3 t(point(mesh.vertices[f[0]]), point(mesh.vertices[f[1]]), point(mesh.vertices[f[2]]));
    if (!t.is_degenerate()) triangles.push_back(t);
  }
  return triangles;
}

// Distance (mm) from every finite model point to the true surface.
std::vector<double> modelToSurfaceMm(const std::vector<Eigen::Vector3f>& model, const Triangles& triangles) {
  AabbTree tree(triangles.begin(), triangles.end());
  tree.accelerate_distance_queries();
  std::vector<double> distances;
  distances.reserve(model.size());
  for (const auto& p : model) distances.push_back(std::sqrt(tree.squared_distance(point(p))) * 1000.0);
  return distances;
}

// Distance (mm) from every truth sample to the nearest model point.
std::vector<double> samplesToModelMm(const std::vector<Eigen::Vector3d>& samples,
                                     const std::vector<Eigen::Vector3f>& model) {
  std::vector<K::Point_3> points;
  points.reserve(model.size());
  for (const auto& p : model) points.push_back(point(p));
  Neighbours::Tree tree(points.begin(), points.end());
  tree.build();  // before the queries, so that searching only reads the tree
  std::vector<double> distances;
  distances.reserve(samples.size());
  for (const auto& s : samples) {
    const Neighbours search(tree, point(s), 1);
    distances.push_back(std::sqrt(search.begin()->second) * 1000.0);  // second: squared distance
  }
  return distances;
}

double shareWithin(const std::vector<double>& distances, double threshold) {
  if (distances.empty()) return 0.0;
  const auto n = std::count_if(distances.begin(), distances.end(), [&](double d) { return d <= threshold; });
  return double(n) / double(distances.size());
}

double mean(const std::vector<double>& values) {
  return values.empty() ? 0.0 : std::accumulate(values.begin(), values.end(), 0.0) / double(values.size());
}

// Nearest-rank percentile: the smallest value with at least q of the values at or below it.
double percentile(std::vector<double> values, double q) {
  if (values.empty()) return 0.0;
  const std::size_t rank = std::size_t(std::ceil(q * double(values.size())));
  const std::size_t index = std::min(values.size() - 1, rank == 0 ? 0 : rank - 1);
  std::nth_element(values.begin(), values.begin() + std::ptrdiff_t(index), values.end());
  return values[index];
}

void checkThresholds(const std::vector<double>& thresholds_mm) {
  for (const double t : thresholds_mm)
    if (!(t > 0.0) || !std::isfinite(t))
      throw InvalidInputError("compareToTruth: threshold " + std::to_string(t) +
                              " mm must be finite and > 0; pass distances such as {2, 3, 5}");
}

}  // namespace

SurfaceMetrics compareToTruth(const PointCloud& model, const TriangleMesh& truth_mesh,
                              const std::vector<double>& thresholds_mm, double sample_spacing, std::uint64_t seed) {
  checkThresholds(thresholds_mm);
  const std::vector<Eigen::Vector3d> samples = sampleSurface(truth_mesh, sample_spacing, seed);  // checks the mesh
  std::vector<Eigen::Vector3f> points;  // NaN points carry no geometry
  points.reserve(model.size());
  for (const auto& p : model.xyz)
    if (p.allFinite()) points.push_back(p);

  SurfaceMetrics m;
  m.model_points = points.size();
  m.truth_samples = samples.size();
  for (const double t : thresholds_mm) m.completeness[t] = m.precision[t] = m.fscore[t] = 0.0;
  if (points.empty()) return m;

  const std::vector<double> accuracy = modelToSurfaceMm(points, trianglesOf(truth_mesh));
  m.point_distance_mm.assign(model.size(), NAN);
  for (std::size_t i = 0, k = 0; i < model.size(); ++i)
    if (model.xyz[i].allFinite()) m.point_distance_mm[i] = float(accuracy[k++]);
  const std::vector<double> coverage = samplesToModelMm(samples, points);
  m.accuracy_mean_mm = mean(accuracy);
  m.accuracy_p95_mm = percentile(accuracy, 0.95);
  m.chamfer_mm = 0.5 * (mean(accuracy) + mean(coverage));
  for (const double t : thresholds_mm) {
    const double p = shareWithin(accuracy, t), r = shareWithin(coverage, t);
    m.precision[t] = p;
    m.completeness[t] = r;
    m.fscore[t] = p + r > 0.0 ? 2.0 * p * r / (p + r) : 0.0;
  }
  return m;
}

}  // namespace aom::evaluation
