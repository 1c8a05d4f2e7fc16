// icp_color_point_to_plane: the method's registration. Point-to-plane ICP
// whose correspondences are weighted, and rejected, by colour similarity,
// normal agreement and distance; coarse to fine over voxel levels; one
// Gauss-Newton step (small-angle linearisation, Eigen LDLT) per iteration.
#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include <aom/parallel.hpp>
#include <aom/registration.hpp>

#include "cloud_ops.hpp"
#include "icp_math.hpp"
#include "kdtree.hpp"
#include "levels.hpp"

namespace aom::registration {
namespace {

struct MatchRules {
  double cos_max_normal_angle = 0.0;
  double color_sigma = 0.1;
  double max_color_distance = 0.3;
  bool use_color = true;
  bool color_guided = true;
  double tangential_weight = 0.05;
};

/// One level's clouds: the source points within the budget (with normals),
/// the target voxel level (normals on first use) and a tree over it, built
/// once for the level.
struct LevelClouds {
  WorkCloud source;
  const VoxelLevel* target = nullptr;
  KdTree target_tree;
  Eigen::Vector3d pivot = Eigen::Vector3d::Zero();
};

/// Voxel levels of a cloud, coarse to fine, rebuilt in place; each coarser
/// one is made from the next finer (faster than from the points).
void buildPyramid(const WorkCloud& cloud, const std::vector<Level>& levels, std::vector<VoxelLevel>& out) {
  out.resize(levels.size());
  const std::size_t finest = levels.size() - 1;
  out[finest].assign(cloud, float(levels[finest].voxel));
  for (std::size_t l = finest; l-- > 0;) out[l].assign(out[l + 1], float(levels[l].voxel));
}

/// The source points of a level within the budget, evenly spread, with
/// their normals (computed only for the points kept).
WorkCloud keptSource(const VoxelLevel& level, std::size_t budget) {
  const WorkCloud& all = level.points();
  const std::size_t n = all.size(), kept = budget == 0 || n <= budget ? n : budget;
  WorkCloud out;
  out.xyz.reserve(kept);
  for (std::size_t j = 0; j < kept; ++j) {
    const std::size_t i = j * n / kept;
    out.xyz.push_back(all.xyz[i]);
    out.origin.push_back(all.origin[i]);
    if (all.hasColor()) out.color.push_back(all.color[i]);
    out.normals.push_back(level.normal(i));
  }
  return out;
}

void prepareLevel(const VoxelLevel& source, const VoxelLevel& target, std::size_t budget, LevelClouds& clouds) {
  // The source's normals and the target's tree touch different levels: one core each.
  parallelFor(
      2,
      [&](std::size_t which) {
        if (which == 0) {
          clouds.source = keptSource(source, budget);
        } else {
          clouds.target_tree.build(target.points().xyz);
          clouds.pivot = centroid(target.points());
        }
      },
      1);
  clouds.target = &target;
}

/// The target points with the normals of the matched ones, for finishResult.
WorkCloud targetWithNormals(const LevelClouds& c, const std::vector<Match>& matches) {
  WorkCloud target = c.target->points();
  target.normals.assign(target.size(), Eigen::Vector3f::Zero());
  for (const Match& m : matches) target.normals[std::size_t(m.target)] = c.target->normal(std::size_t(m.target));
  return target;
}

/// Squared colour distance of two RGB colours in [0, 1]: (Euclidean / sqrt 3)^2.
float colorDistance2(const Eigen::Vector3f& a, const Eigen::Vector3f& b) { return (a - b).squaredNorm() / 3.0f; }

/// Weight of a candidate pair in [0, 1], or a negative value to reject it.
double pairWeight(const LevelClouds& c, std::size_t i, std::int32_t j, const Eigen::Matrix3f& R, float distance,
                  double max_distance, const MatchRules& rules) {
  const Eigen::Vector3f& n_t = c.target->normal(std::size_t(j));
  if (n_t.squaredNorm() < 0.5f) return -1.0;  // no plane at the target point
  double weight = 1.0;
  const Eigen::Vector3f& n_s = c.source.normals[i];
  if (n_s.squaredNorm() > 0.5f) {
    // Normals carry no reliable sign without a viewpoint: compare |cos|.
    const double agreement = std::abs(double((R * n_s).dot(n_t)));
    if (agreement < rules.cos_max_normal_angle) return -1.0;
    weight *= agreement;
  }
  const WorkCloud& target = c.target->points();
  if (rules.use_color && c.source.hasColor() && target.hasColor()) {
    const double dc2 = colorDistance2(c.source.color[i], target.color[std::size_t(j)]);
    if (dc2 > rules.max_color_distance * rules.max_color_distance) return -1.0;
    weight *= std::exp(-0.5 * dc2 / (rules.color_sigma * rules.color_sigma));
  }
  const double u = double(distance) / max_distance;  // Tukey's biweight of the distance
  return weight * (1.0 - u * u) * (1.0 - u * u);
}

/// The target voxel paired with source point i at q, given the `nearest`
/// one (at `squared`): that one or, with colour-guided matching, the best of
/// its 3 x 3 x 3 neighbourhood by (distance / voxel)^2 + (colour distance / sigma)^2.
/// Nearest-only pairs give point-to-plane no hold along an edge when only
/// two faces are visible; following the texture gives the in-plane offsets
/// that the tangential term turns into that hold.
std::int32_t pairFor(const LevelClouds& c, std::size_t i, const Eigen::Vector3f& q, std::int32_t nearest,
                     float max_squared, float& squared, const MatchRules& rules) {
  const WorkCloud& target = c.target->points();
  if (nearest < 0 || !rules.use_color || !rules.color_guided || !c.source.hasColor() || !target.hasColor()) return nearest;
  // A nearest voxel of about the same colour is kept: searching its
  // neighbourhood would rarely change the pair (a little faster per
  // alignment of the push loop, same errors).
  const float sigma2 = float(rules.color_sigma * rules.color_sigma);
  if (colorDistance2(c.source.color[i], target.color[std::size_t(nearest)]) < 0.25f * sigma2) return nearest;
  int found = 0;
  const std::int32_t* around = c.target->neighbours(std::size_t(nearest), found);
  const float inverse_voxel2 = 1.0f / (c.target->voxel() * c.target->voxel());
  const float inverse_sigma2 = float(1.0 / (rules.color_sigma * rules.color_sigma));
  std::int32_t best = nearest;
  float best_cost = std::numeric_limits<float>::infinity();
  for (int k = 0; k < found; ++k) {
    const std::size_t j = std::size_t(around[k]);
    const float d2 = (target.xyz[j] - q).squaredNorm();
    if (d2 > max_squared) continue;
    const float cost = d2 * inverse_voxel2 + colorDistance2(c.source.color[i], target.color[j]) * inverse_sigma2;
    if (cost < best_cost) {
      best_cost = cost;
      best = std::int32_t(j);
      squared = d2;
    }
  }
  return best;
}

/// Gauss-Newton terms of one pair: the point-to-plane residual, plus the
/// in-plane offset weighted by `tangential` (0: pure point-to-plane).
void addPair(NormalEquations& equations, const Eigen::Vector3d& q, const Eigen::Vector3d& p, const Eigen::Vector3d& n,
             const Eigen::Vector3d& pivot, double weight, double tangential) {
  if (tangential <= 0.0) {
    equations.add(pointToPlaneJacobian(q, n, pivot), n.dot(q - p), weight);
    return;
  }
  const Eigen::Matrix3d W = weight * ((1.0 - tangential) * n * n.transpose() + tangential * Eigen::Matrix3d::Identity());
  equations.add(pointJacobian(q, pivot), q - p, W);
}

/// Correspondences at T; when `equations` is given, their terms are added to it.
std::vector<Match> matchLevel(const LevelClouds& c, const Pose3& T, double max_distance, const MatchRules& rules,
                              NormalEquations* equations) {
  std::vector<Match> matches;
  const std::size_t n = c.source.size();
  matches.reserve(n);
  const Eigen::Isometry3f Tf = T.cast<float>();
  const Eigen::Matrix3f R = Tf.linear();
  const float max_squared = float(max_distance * max_distance);
  // The nearest target voxels on every core: the tree is read-only. The rest
  // reads the level's normals and neighbours, which are computed on first
  // use, so it stays on this thread. The scratch is this (aligning) thread's,
  // passed to the workers by reference: a thread_local named inside the
  // lambda would be each worker's own.
  thread_local std::vector<Eigen::Vector3f> moved_scratch;
  thread_local std::vector<std::int32_t> nearest_scratch;
  thread_local std::vector<float> squared_scratch;
  std::vector<Eigen::Vector3f>& moved = moved_scratch;
  std::vector<std::int32_t>& nearest = nearest_scratch;
  std::vector<float>& nearest_squared = squared_scratch;
  moved.resize(n), nearest.resize(n), nearest_squared.resize(n);
  parallelFor(
      n,
      [&](std::size_t i) {
        moved[i] = Tf * c.source.xyz[i];
        nearest[i] = c.target_tree.nearest(moved[i], max_squared, nearest_squared[i]);
      },
      512);
  for (std::size_t i = 0; i < n; ++i) {
    if (nearest[i] < 0) continue;
    const Eigen::Vector3f& q = moved[i];
    float squared = nearest_squared[i];
    const std::int32_t j = pairFor(c, i, q, nearest[i], max_squared, squared, rules);
    if (j < 0) continue;
    const float distance = std::sqrt(squared);
    const double w = pairWeight(c, i, j, R, distance, max_distance, rules);
    if (w <= 0.0) continue;
    matches.push_back({std::int32_t(i), j, float(w), distance});
    if (equations == nullptr) continue;
    addPair(*equations, q.cast<double>(), c.target->points().xyz[std::size_t(j)].cast<double>(),
            c.target->normal(std::size_t(j)).cast<double>(), c.pivot, w, rules.tangential_weight);
  }
  return matches;
}

class IcpColorPointToPlane final : public Registration {
 public:
  static constexpr const char* kSummary =
      "point-to-plane ICP, correspondences weighted and rejected by colour, normal agreement and distance; "
      "coarse to fine, Gauss-Newton + LDLT";

  static ParamSchema parameters() {
    ParamSchema s;
    // Two levels suffice from an identity guess 10 deg / 3.5 cm off (the push
    // loop); the fine level's tolerances sit at the jitter of colour-guided
    // pairs (~1e-4 rad per update), far below the error (~0.1 deg, 0.3 mm).
    // A quarter of a standard deviation: where the milk box's fine level meets
    // the tolerances above (about where the default run's levels end).
    declareIcpSettings(s, {{0.012, 0.004}, {0.04, 0.01}, {15, 20}, 3000, 0, 2e-4, 1e-4, 0.25});
    s.flag("use_color", true, "weight and reject correspondences by colour similarity (off: geometry only)");
    s.real("color_sigma", 0.1, "", "colour distance (RGB in [0, 1], divided by sqrt 3) at which a pair's weight "
                                   "falls to exp(-1/2)")
        .range(1e-3, 1.0);
    s.real("max_color_distance", 0.3, "", "pairs whose colour distance exceeds this are rejected").range(0.0, 1.0);
    s.real("max_normal_angle", 45.0, "deg", "pairs whose normals differ by more than this are rejected")
        .range(0.0, 90.0);
    s.flag("color_guided_matching", true,
           "pair each source point with the best-matching colour among the nearest target voxel's 26 neighbours "
           "(off: the nearest voxel)");
    s.real("tangential_weight", 0.05, "",
           "weight of a pair's in-plane offset relative to its point-to-plane distance (0 = pure point-to-plane, "
           "which slides along an edge when only two faces are visible)")
        .range(0.0, 1.0);
    return s;
  }

 protected:
  void onConfigure(const Params& p, Context&) override {
    settings_ = readIcpSettings(p);
    for (const Level& level : settings_.levels)
      if (!(level.voxel > 0.0))
        throw ConfigError("voxel_sizes", "contains 0; this plugin estimates normals per voxel, so every level needs a "
                                         "voxel edge > 0 (e.g. 0.004 for the finest)");
    rules_.use_color = p.flag("use_color");
    rules_.color_sigma = p.real("color_sigma");
    rules_.max_color_distance = p.real("max_color_distance");
    rules_.cos_max_normal_angle = std::cos(p.real("max_normal_angle") * M_PI / 180.0);
    rules_.color_guided = p.flag("color_guided_matching");
    rules_.tangential_weight = p.real("tangential_weight");
  }

  RegistrationResult doAlign(const PointCloud& source_in, const PointCloud& target_in, const Pose3& guess) override {
    // The two clouds' levels are independent: one core each.
    WorkCloud source, target;
    parallelFor(
        2,
        [&](std::size_t which) {
          WorkCloud& cloud = which == 0 ? source : target;
          cloud = sanitize(which == 0 ? source_in : target_in);
          if (cloud.size() >= settings_.min_points)
            buildPyramid(cloud, settings_.levels, which == 0 ? source_levels_ : target_levels_);
        },
        1);
    Acceptance acceptance = settings_.acceptance;
    acceptance.weak_directions_allowed =
        rules_.use_color && rules_.color_guided && rules_.tangential_weight > 0.0 && source.hasColor() && target.hasColor();
    if (source.size() < settings_.min_points || target.size() < settings_.min_points) return notAligned(guess);
    Pose3 T = guess;
    int iterations = 0;
    bool converged = false;
    LevelClouds& clouds = clouds_;
    for (std::size_t l = 0; l < settings_.levels.size(); ++l) {
      prepareLevel(source_levels_[l], target_levels_[l], settings_.source_budget, clouds);
      // Coarser levels only need to bring the finest within reach: their
      // tolerances grow with their voxel (12 mm: 3x the 4 mm level's).
      const double scale = settings_.levels[l].voxel / settings_.levels.back().voxel;
      const Level& level = settings_.levels[l];
      const auto accumulate = [&](const Pose3& at, NormalEquations& equations) {
        matchLevel(clouds, at, level.max_distance, rules_, &equations);
      };
      converged = gaussNewtonLevel(accumulate, clouds.pivot, level.iterations, scale * settings_.rotation_tolerance,
                                   scale * settings_.translation_tolerance, false, T, iterations,
                                   settings_.update_sigma_tolerance);
    }
    const std::vector<Match> matches = matchLevel(clouds, T, settings_.levels.back().max_distance, rules_, nullptr);
    return guarded(finishResult(clouds.source, targetWithNormals(clouds, matches), matches, T, converged, iterations,
                                acceptance),
                   guess);
  }

 private:
  IcpSettings settings_;
  MatchRules rules_;
  // Working memory kept between calls (see VoxelLevel::assign): an instance
  // aligns one pair at a time.
  std::vector<VoxelLevel> source_levels_, target_levels_;
  LevelClouds clouds_;
};

}  // namespace

AOM_PLUGIN(registration, IcpColorPointToPlane, "icp_color_point_to_plane")

}  // namespace aom::registration
