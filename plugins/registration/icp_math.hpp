#pragma once
// The pieces every registration plugin of this library shares: the 6-DoF
// Gauss-Newton system, the small-angle update, the degeneracy test, the
// final evaluation (correspondences, fitness, RMSE, information) and the
// guard that turns any numerical accident into a finite "not converged".
#include <cstdint>
#include <limits>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <aom/registration.hpp>

#include "cloud_ops.hpp"
#include "kdtree.hpp"

namespace aom::registration {

using Vector6d = Eigen::Matrix<double, 6, 1>;

/// Accumulates J^T W J and J^T W r for residuals that are linear in a left
/// perturbation (omega, t) of the pose, with rotation about `pivot`.
struct NormalEquations {
  Matrix6d H = Matrix6d::Zero();
  Vector6d g = Vector6d::Zero();
  double weight = 0.0;
  double energy = 0.0;  ///< sum of w r^2
  std::size_t count = 0;

  void add(const Vector6d& J, double residual, double w) {
    const Vector6d wJ = w * J;
    H.noalias() += wJ * J.transpose();
    g.noalias() += residual * wJ;
    weight += w;
    energy += w * residual * residual;
    ++count;
  }
  /// A 3-D residual r with Jacobian J (3 x 6) and weight matrix W (3 x 3, symmetric).
  void add(const Eigen::Matrix<double, 3, 6>& J, const Eigen::Vector3d& r, const Eigen::Matrix3d& W) {
    const Eigen::Matrix<double, 6, 3> JtW = J.transpose() * W;
    H.noalias() += JtW * J;
    g.noalias() += JtW * r;
    weight += W.trace() / 3.0;
    energy += r.dot(W * r);
    ++count;
  }
  /// H made exactly symmetric (the sum of outer products is, up to rounding).
  Matrix6d symmetric() const { return 0.5 * (H + H.transpose()); }
  /// The Gauss-Newton step, solved with LDLT; a tiny damping keeps it finite
  /// when the geometry leaves some directions unconstrained (a plane).
  Vector6d solve() const;
};

/// Jacobian of the point-to-plane residual n . (q - p) at the transformed
/// source point q (rotation taken about `pivot`).
inline Vector6d pointToPlaneJacobian(const Eigen::Vector3d& q, const Eigen::Vector3d& n, const Eigen::Vector3d& pivot) {
  Vector6d J;
  J.head<3>() = (q - pivot).cross(n);
  J.tail<3>() = n;
  return J;
}

/// Jacobian of the transformed source point q itself (rotation about `pivot`).
inline Eigen::Matrix<double, 3, 6> pointJacobian(const Eigen::Vector3d& q, const Eigen::Vector3d& pivot) {
  const Eigen::Vector3d a = q - pivot;
  Eigen::Matrix<double, 3, 6> J;
  J << 0.0, a.z(), -a.y(), 1.0, 0.0, 0.0,  //
      -a.z(), 0.0, a.x(), 0.0, 1.0, 0.0,   //
      a.y(), -a.x(), 0.0, 0.0, 0.0, 1.0;
  return J;
}

/// The rigid motion exp(step) with the rotation about `pivot`, composed on the
/// left of `T`; re-orthonormalised so rounding never accumulates.
Pose3 applyStep(const Pose3& T, const Vector6d& step, const Eigen::Vector3d& pivot);

/// The nearest rotation (via a normalised quaternion) with the same translation.
Pose3 orthonormalized(const Pose3& T);

/// Gauss-Newton iterations of one level from T; `accumulate(T, equations)`
/// adds the terms of the pairs matched at T. A level ends when an update
/// moves less than the tolerances or, with `stop_when_energy_rises`, when the
/// mean weighted squared residual stops falling (the last update is then
/// undone): with pairs re-matched every iteration Gauss-Newton can settle
/// into a cycle of equal steps (colored_icp does, a fraction of a degree back
/// and forth until its iteration cap) instead of shrinking them. Not for
/// objectives whose weights change with the pose (icp_color_point_to_plane:
/// the mean rises while pairs are being gained and the rule stops it degrees
/// short).
/// Both endings count as converged; reaching `max_iterations` or finding
/// fewer than 6 terms does not.
/// sqrt(step^T H step / (energy / weight)): the update in standard deviations
/// of the pose the equations determine (residuals taken as independent).
double updateSigmas(const NormalEquations& equations, const Vector6d& step);

/// With `sigma_tolerance` > 0 a level also ends when updateSigmas() falls below it.
template <class Accumulate>
bool gaussNewtonLevel(const Accumulate& accumulate, const Eigen::Vector3d& pivot, int max_iterations,
                      double rotation_tolerance, double translation_tolerance, bool stop_when_energy_rises, Pose3& T,
                      int& iterations, double sigma_tolerance = 0.0) {
  double previous_energy = std::numeric_limits<double>::infinity();
  Pose3 previous_T = T;
  for (int it = 0; it < max_iterations; ++it) {
    NormalEquations equations;
    accumulate(T, equations);
    if (equations.count < 6 || !(equations.weight > 0.0)) return false;
    const double energy = equations.energy / equations.weight;
    if (stop_when_energy_rises && energy >= previous_energy) {
      T = previous_T;
      return true;
    }
    previous_energy = energy;
    previous_T = T;
    const Vector6d step = equations.solve();
    T = applyStep(T, step, pivot);
    ++iterations;
    if (step.head<3>().norm() < rotation_tolerance && step.tail<3>().norm() < translation_tolerance) return true;
    if (sigma_tolerance > 0.0 && updateSigmas(equations, step) < sigma_tolerance) return true;
  }
  return false;
}

/// The (weak + 1)-th smallest over the largest eigenvalue of H, with the
/// rotation block scaled by 1/length^2 (`length`: the cloud's RMS radius) so
/// that both blocks have units of the translation block. Near 0: more than
/// `weak` motions are unconstrained.
double conditioning(const Matrix6d& H, double length, int weak = 0);

/// RMS distance of the points from `centre`.
double rmsRadius(const WorkCloud& cloud, const Eigen::Vector3d& centre);

/// Finishes a result from the final correspondences of an ICP: information
/// (point-to-plane J^T J at the solution, about the table-frame origin),
/// fitness, RMSE, and converged only if the caller's own test passed and the
/// fit is neither sparse nor degenerate.
struct Acceptance {
  double min_fitness = 0.3;
  std::size_t min_correspondences = 30;
  double degeneracy_threshold = 0.01;
  /// Directions the point-to-plane information may leave unconstrained: 1
  /// when colour holds a slide along an edge (only two faces visible), else 0.
  int weak_directions_allowed = 0;
};

/// One accepted pair, in working-cloud indices.
struct Match {
  std::int32_t source = 0;
  std::int32_t target = 0;
  float weight = 1.0f;
  float distance = 0.0f;  ///< Euclidean, metres
};

RegistrationResult finishResult(const WorkCloud& source, const WorkCloud& target, const std::vector<Match>& matches,
                                const Pose3& T, bool loop_converged, int iterations, const Acceptance& acceptance);

/// For the adapters, whose libraries report only a pose: nearest neighbours
/// within `max_distance` at `T` (target normals estimated where missing),
/// then finishResult. `tree` is built over target.xyz.
RegistrationResult evaluateAlignment(const WorkCloud& source, WorkCloud& target, const KdTree& tree, const Pose3& T,
                                     double max_distance, int normal_neighbours, bool loop_converged, int iterations,
                                     const Acceptance& acceptance);

/// What a plugin returns when it cannot align: the guess, not converged.
RegistrationResult notAligned(const Pose3& guess);

/// Makes a result safe to hand back: a non-finite or non-rigid pose becomes
/// the guess (not converged), a non-finite information matrix zero.
RegistrationResult guarded(RegistrationResult result, const Pose3& guess);

}  // namespace aom::registration
