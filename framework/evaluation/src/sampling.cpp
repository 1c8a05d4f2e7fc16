// Truth samples of a mesh and pose errors: plain Eigen, no CGAL.
#include <algorithm>
#include <cmath>
#include <random>

#include <aom/errors.hpp>

#include "aom/evaluation/metrics.hpp"

namespace aom::evaluation {

namespace {

// A uniform double in [0, 1) from 53 random bits: unlike
// std::uniform_real_distribution, identical on every standard library.
double canonical(std::mt19937_64& rng) { return double(rng() >> 11) * 0x1.0p-53; }

// Refuses meshes the metrics cannot use, naming the problem.
void checkMesh(const TriangleMesh& mesh) {
  if (mesh.faces.empty() || mesh.vertices.empty())
    throw InvalidInputError("truth mesh is empty (" + std::to_string(mesh.vertices.size()) + " vertices, " +
                            std::to_string(mesh.faces.size()) +
                            " faces); the metrics need the true surface: pass the world's ground-truth mesh");
  const auto n = std::int32_t(mesh.vertices.size());
  for (const auto& face : mesh.faces)
    for (const std::int32_t index : face)
      if (index < 0 || index >= n)
        throw InvalidInputError("truth mesh: face index " + std::to_string(index) + " outside [0, " +
                                std::to_string(n) + "); every face must index existing vertices");
}

}  // namespace

std::vector<Eigen::Vector3d> sampleSurface(const TriangleMesh& mesh, double spacing, std::uint64_t seed) {
  checkMesh(mesh);
  if (!(spacing > 0.0))
    throw InvalidInputError("sample_spacing must be > 0 m; got " + std::to_string(spacing));
  std::vector<double> cumulative;  // running area, to pick triangles by area
  cumulative.reserve(mesh.faces.size());
  double area = 0.0;
  for (const auto& f : mesh.faces) {
    const Eigen::Vector3d a = mesh.vertices[f[0]].cast<double>(), b = mesh.vertices[f[1]].cast<double>(),
                          c = mesh.vertices[f[2]].cast<double>();
    area += 0.5 * (b - a).cross(c - a).norm();
    cumulative.push_back(area);
  }
  if (!(area > 0.0) || !std::isfinite(area))
    throw InvalidInputError("truth mesh has no area (" + std::to_string(area) +
                            " m^2): every face is degenerate or not finite; pass a real surface");
  const double wanted = std::ceil(area / (spacing * spacing));
  if (wanted > 5e7)
    throw InvalidInputError("sample_spacing " + std::to_string(spacing) + " m over " + std::to_string(area) +
                            " m^2 asks for " + std::to_string(wanted) + " samples (limit 5e7); use a larger spacing");
  std::mt19937_64 rng(seed);
  std::vector<Eigen::Vector3d> samples;
  samples.reserve(std::size_t(wanted));
  for (std::size_t i = 0; i < std::size_t(wanted); ++i) {
    const double pick = canonical(rng) * area;
    const std::size_t t = std::size_t(std::upper_bound(cumulative.begin(), cumulative.end(), pick) - cumulative.begin());
    const auto& f = mesh.faces[std::min(t, mesh.faces.size() - 1)];
    // Uniform in the triangle: the square root makes the density area-uniform.
    const double r = std::sqrt(canonical(rng)), s = canonical(rng);
    samples.push_back((1.0 - r) * mesh.vertices[f[0]].cast<double>() + r * (1.0 - s) * mesh.vertices[f[1]].cast<double>() +
                      r * s * mesh.vertices[f[2]].cast<double>());
  }
  return samples;
}

PoseErrors poseError(const Pose3& estimate, const Pose3& truth) {
  const Eigen::Matrix3d R = estimate.linear() * truth.linear().transpose();
  // acos of the trace loses precision near 0; atan2 of sine and cosine parts does not.
  const Eigen::Vector3d axis_sin(R(2, 1) - R(1, 2), R(0, 2) - R(2, 0), R(1, 0) - R(0, 1));
  const double angle = std::atan2(0.5 * axis_sin.norm(), 0.5 * (R.trace() - 1.0));
  return {angle * 180.0 / M_PI, (estimate.translation() - truth.translation()).norm() * 1000.0};
}

}  // namespace aom::evaluation
