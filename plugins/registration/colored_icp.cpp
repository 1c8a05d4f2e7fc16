// colored_icp: J. Park, Q.-Y. Zhou, V. Koltun, "Colored Point Cloud
// Registration Revisited", ICCV 2017. Joint objective
//   E = (1 - lambda) sum r_C^2 + lambda sum r_G^2,
// r_G = n_p . (q - p) (point to plane), r_C = C_p(q) - C(s) with C_p the
// target's intensity continued linearly on its tangent plane,
// C_p(q) = C(p) + d_p . (q - p), d_p the intensity gradient on the plane;
// Gauss-Newton on both residuals, coarse to fine over voxel levels.
// Written here from the paper; Open3D's implementation is only the
// benchmark's peer.
#include <cmath>
#include <vector>

#include <aom/registration.hpp>

#include "cloud_ops.hpp"
#include "icp_math.hpp"
#include "kdtree.hpp"
#include "levels.hpp"

namespace aom::registration {
namespace {

struct ColoredLevel {
  WorkCloud source;
  WorkCloud target;
  KdTree target_tree;
  std::vector<Eigen::Vector3f> gradients;  ///< per target point, on its tangent plane
  Eigen::Vector3d pivot = Eigen::Vector3d::Zero();
};

ColoredLevel prepareLevel(const WorkCloud& source, const WorkCloud& target, const Level& level, const IcpSettings& s) {
  ColoredLevel c;
  c.source = subsample(voxelDownsample(source, float(level.voxel)), s.source_budget);
  c.target = voxelDownsample(target, float(level.voxel));
  c.target_tree.build(c.target.xyz);
  if (!c.target.hasNormals()) estimateNormals(c.target, c.target_tree, s.normal_neighbours);
  c.gradients = intensityGradients(c.target, c.target_tree, s.normal_neighbours);
  c.pivot = centroid(c.target);
  return c;
}

/// Nearest-neighbour pairs at T; with `equations`, the joint Gauss-Newton
/// terms (each residual weighted by lambda or 1 - lambda) are added.
std::vector<Match> matchLevel(const ColoredLevel& c, const Pose3& T, double max_distance, double lambda,
                              NormalEquations* equations) {
  std::vector<Match> matches;
  matches.reserve(c.source.size());
  const bool photometric = c.source.hasColor() && c.target.hasColor() && lambda < 1.0;
  const Eigen::Isometry3f Tf = T.cast<float>();
  const float max_squared = float(max_distance * max_distance);
  for (std::size_t i = 0; i < c.source.size(); ++i) {
    const Eigen::Vector3f qf = Tf * c.source.xyz[i];
    float squared = 0.0f;
    const std::int32_t j = c.target_tree.nearest(qf, max_squared, squared);
    if (j < 0) continue;
    const Eigen::Vector3d n = c.target.normals[std::size_t(j)].cast<double>();
    if (n.squaredNorm() < 0.5) continue;
    matches.push_back({std::int32_t(i), j, 1.0f, std::sqrt(squared)});
    if (equations == nullptr) continue;
    const Eigen::Vector3d q = qf.cast<double>(), p = c.target.xyz[std::size_t(j)].cast<double>();
    equations->add(pointToPlaneJacobian(q, n, c.pivot), n.dot(q - p), lambda);
    if (!photometric) continue;
    // d lies in the tangent plane, so d . (q - p) equals d . (projection of q - p).
    const Eigen::Vector3d d = c.gradients[std::size_t(j)].cast<double>();
    const double r = double(c.target.intensity(std::size_t(j))) + d.dot(q - p) - double(c.source.intensity(i));
    equations->add(pointToPlaneJacobian(q, d, c.pivot), r, 1.0 - lambda);
  }
  return matches;
}

class ColoredIcp final : public Registration {
 public:
  static constexpr const char* kSummary =
      "Park, Zhou & Koltun 2017 coloured ICP: joint photometric + point-to-plane Gauss-Newton, coarse to fine";

  static ParamSchema parameters() {
    ParamSchema s;
    declareIcpSettings(s, {{0.012, 0.006, 0.003}, {0.04, 0.015, 0.008}, {30, 20, 14}, 0, 20});
    s.real("lambda_geometric", 0.968, "",
           "weight of the geometric residual; 1 - lambda weighs the photometric one (0.968 as in the paper)")
        .range(0.0, 1.0);
    return s;
  }

 protected:
  void onConfigure(const Params& p, Context&) override {
    settings_ = readIcpSettings(p);
    lambda_ = p.real("lambda_geometric");
  }

  RegistrationResult doAlign(const PointCloud& source_in, const PointCloud& target_in, const Pose3& guess) override {
    const WorkCloud source = sanitize(source_in), target = sanitize(target_in);
    Acceptance acceptance = settings_.acceptance;
    acceptance.weak_directions_allowed = lambda_ < 1.0 && source.hasColor() && target.hasColor() ? 1 : 0;
    if (source.size() < settings_.min_points || target.size() < settings_.min_points) return notAligned(guess);
    Pose3 T = guess;
    int iterations = 0;
    bool level_converged = false;
    ColoredLevel level_clouds;
    for (const Level& level : settings_.levels) {
      level_clouds = prepareLevel(source, target, level, settings_);
      const auto accumulate = [&](const Pose3& at, NormalEquations& equations) {
        matchLevel(level_clouds, at, level.max_distance, lambda_, &equations);
      };
      level_converged = gaussNewtonLevel(accumulate, level_clouds.pivot, level.iterations, settings_.rotation_tolerance,
                                         settings_.translation_tolerance, true, T, iterations);
    }
    const std::vector<Match> matches =
        matchLevel(level_clouds, T, settings_.levels.back().max_distance, lambda_, nullptr);
    return guarded(finishResult(level_clouds.source, level_clouds.target, matches, T, level_converged, iterations,
                                acceptance),
                   guess);
  }

 private:
  IcpSettings settings_;
  double lambda_ = 0.968;
};

}  // namespace

AOM_PLUGIN(registration, ColoredIcp, "colored_icp")

}  // namespace aom::registration
