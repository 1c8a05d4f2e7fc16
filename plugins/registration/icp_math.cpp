#include "icp_math.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

namespace aom::registration {

Vector6d NormalEquations::solve() const {
  Matrix6d A = symmetric();
  // 1e-9 of the mean diagonal: far below the curvature of any direction the
  // degeneracy test accepts (1e-2 of the largest), yet enough to keep the
  // null space of a plane solvable; finishResult reports that case.
  A.diagonal().array() += 1e-9 * (A.trace() / 6.0) + 1e-15;
  const Vector6d step = -A.ldlt().solve(g);
  return step.allFinite() ? step : Vector6d::Zero();
}

double updateSigmas(const NormalEquations& equations, const Vector6d& step) {
  const double variance = equations.weight > 0.0 ? equations.energy / equations.weight : 0.0;
  if (!(variance > 0.0)) return std::numeric_limits<double>::infinity();
  const double squared = step.dot(equations.symmetric() * step) / variance;
  return std::isfinite(squared) ? std::sqrt(std::max(0.0, squared)) : std::numeric_limits<double>::infinity();
}

Pose3 orthonormalized(const Pose3& T) {
  Pose3 out = Pose3::Identity();
  out.linear() = Eigen::Quaterniond(T.linear()).normalized().toRotationMatrix();
  out.translation() = T.translation();
  return out;
}

Pose3 applyStep(const Pose3& T, const Vector6d& step, const Eigen::Vector3d& pivot) {
  const Eigen::Vector3d omega = step.head<3>();
  const double angle = omega.norm();
  const Eigen::Matrix3d R =
      angle > 1e-12 ? Eigen::AngleAxisd(angle, omega / angle).toRotationMatrix() : Eigen::Matrix3d::Identity();
  Pose3 delta = Pose3::Identity();
  delta.linear() = R;
  delta.translation() = pivot - R * pivot + step.tail<3>();
  return orthonormalized(delta * T);
}

double conditioning(const Matrix6d& H, double length, int weak) {
  if (!(length > 0.0) || !H.allFinite()) return 0.0;
  Eigen::Matrix<double, 6, 1> scale;
  scale << 1.0 / length, 1.0 / length, 1.0 / length, 1.0, 1.0, 1.0;
  const Matrix6d scaled = scale.asDiagonal() * H * scale.asDiagonal();
  const Eigen::SelfAdjointEigenSolver<Matrix6d> solver(0.5 * (scaled + scaled.transpose()), Eigen::EigenvaluesOnly);
  const double largest = solver.eigenvalues()(5);
  return largest > 0.0 ? std::max(0.0, solver.eigenvalues()(std::clamp(weak, 0, 5))) / largest : 0.0;
}

double rmsRadius(const WorkCloud& cloud, const Eigen::Vector3d& centre) {
  if (cloud.empty()) return 0.0;
  double sum = 0.0;
  for (const auto& p : cloud.xyz) sum += (p.cast<double>() - centre).squaredNorm();
  return std::sqrt(sum / double(cloud.size()));
}

RegistrationResult finishResult(const WorkCloud& source, const WorkCloud& target, const std::vector<Match>& matches,
                                const Pose3& T, bool loop_converged, int iterations, const Acceptance& acceptance) {
  RegistrationResult result;
  result.T_target_source = T;
  result.iterations = iterations;
  result.correspondences.reserve(matches.size());
  NormalEquations about_origin, about_centre;
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  for (const Match& m : matches) centre += T * source.xyz[std::size_t(m.source)].cast<double>();
  if (!matches.empty()) centre /= double(matches.size());
  double squared = 0.0, spread = 0.0;
  for (const Match& m : matches) {
    const Eigen::Vector3d q = T * source.xyz[std::size_t(m.source)].cast<double>();
    squared += double(m.distance) * m.distance;
    spread += (q - centre).squaredNorm();
    result.correspondences.push_back({source.origin[std::size_t(m.source)], target.origin[std::size_t(m.target)], m.weight});
    if (!target.hasNormals()) continue;
    const Eigen::Vector3d n = target.normals[std::size_t(m.target)].cast<double>();
    if (n.squaredNorm() < 0.5) continue;
    about_origin.add(pointToPlaneJacobian(q, n, Eigen::Vector3d::Zero()), 0.0, m.weight);
    about_centre.add(pointToPlaneJacobian(q, n, centre), 0.0, m.weight);
  }
  result.information = about_origin.symmetric();
  result.fitness = source.empty() ? 0.0 : std::min(1.0, double(matches.size()) / double(source.size()));
  result.inlier_rmse = matches.empty() ? 0.0 : std::sqrt(squared / double(matches.size()));
  const double length = matches.empty() ? 0.0 : std::sqrt(spread / double(matches.size()));
  const bool well_posed = conditioning(about_centre.symmetric(), length, acceptance.weak_directions_allowed) >=
                          acceptance.degeneracy_threshold;
  result.converged = loop_converged && well_posed && result.fitness >= acceptance.min_fitness &&
                     matches.size() >= acceptance.min_correspondences;
  return result;
}

RegistrationResult evaluateAlignment(const WorkCloud& source, WorkCloud& target, const KdTree& tree, const Pose3& T,
                                     double max_distance, int normal_neighbours, bool loop_converged, int iterations,
                                     const Acceptance& acceptance) {
  const bool estimate = !target.hasNormals();
  if (estimate) target.normals.assign(target.size(), Eigen::Vector3f::Zero());
  std::vector<std::uint8_t> known(target.size(), estimate ? 0 : 1);
  std::vector<Match> matches;
  const Eigen::Isometry3f Tf = T.cast<float>();
  const float max_squared = float(max_distance * max_distance);
  for (std::size_t i = 0; i < source.size(); ++i) {
    float squared = 0.0f;
    const std::int32_t j = tree.nearest(Tf * source.xyz[i], max_squared, squared);
    if (j < 0) continue;
    if (!known[std::size_t(j)]) {  // normals only where a match needs one
      target.normals[std::size_t(j)] = normalAt(target, tree, std::size_t(j), normal_neighbours);
      known[std::size_t(j)] = 1;
    }
    matches.push_back({std::int32_t(i), j, 1.0f, std::sqrt(squared)});
  }
  return finishResult(source, target, matches, T, loop_converged, iterations, acceptance);
}

RegistrationResult notAligned(const Pose3& guess) {
  RegistrationResult result;
  result.T_target_source = orthonormalized(guess);
  return result;
}

RegistrationResult guarded(RegistrationResult result, const Pose3& guess) {
  if (!result.T_target_source.matrix().allFinite() || !isRigid(orthonormalized(result.T_target_source), 1e-6)) {
    result.T_target_source = orthonormalized(guess);
    result.converged = false;
  } else {
    result.T_target_source = orthonormalized(result.T_target_source);
  }
  if (!result.information.allFinite()) {
    result.information.setZero();
    result.converged = false;
  }
  result.information = 0.5 * (result.information + result.information.transpose());
  if (!std::isfinite(result.fitness)) result.fitness = 0.0;
  result.fitness = std::clamp(result.fitness, 0.0, 1.0);
  if (!std::isfinite(result.inlier_rmse)) result.inlier_rmse = 0.0;
  return result;
}

}  // namespace aom::registration
