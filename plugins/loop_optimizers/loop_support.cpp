#include "loop_support.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <sstream>

#include <Eigen/Eigenvalues>
#include <Eigen/SVD>

namespace aom::loop_optimizers {

namespace {

// Mates whose points spread less than this (standard deviation across the
// second-widest direction, metres) cannot fix a rotation: they lie on a line.
constexpr double kMinSpread = 1e-4;
// Edge length of the stand-in cube whose corners become the mates of an edge
// whose cloud cannot fix a rotation either (empty, one point, a line).
constexpr double kStandInCube = 0.1;

// Indices 0..count-1 thinned to at most `limit` with a fixed stride, so that
// the same input always gives the same mates.
std::vector<std::size_t> thinned(std::size_t count, std::size_t limit) {
  std::vector<std::size_t> picks;
  if (count <= limit) {
    picks.resize(count);
    std::iota(picks.begin(), picks.end(), std::size_t{0});
    return picks;
  }
  const double stride = double(count) / double(limit);
  for (std::size_t k = 0; k < limit; ++k) picks.push_back(std::size_t(double(k) * stride));
  return picks;
}

// True when the `p` side of the mates spans more than a line, so that a
// rigid fit to them alone has one answer.
bool fixesRotation(const std::vector<Mate>& mates) {
  if (mates.size() < 3) return false;
  double total = 0.0;
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& m : mates) total += m.weight, mean += m.weight * m.p;
  if (!(total > 0.0)) return false;
  mean /= total;
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
  for (const auto& m : mates) covariance += m.weight * (m.p - mean) * (m.p - mean).transpose();
  covariance /= total;
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(covariance, Eigen::EigenvaluesOnly);
  return solver.eigenvalues()(1) > kMinSpread * kMinSpread;  // ascending: (1) is the middle one
}

std::string edgeName(const LoopEdge& edge, std::size_t index) {
  return "edge " + std::to_string(index) + " (" + std::to_string(edge.from) + " -> " + std::to_string(edge.to) + ")";
}

// Correspondences index clouds the caller handed over: one outside them is the
// caller's mistake, refused with the edge, the index and the rule.
void checkIndices(const LoopEdge& edge, std::size_t index, const std::vector<PointCloud>& clouds, Context& context) {
  const std::size_t n_to = clouds[std::size_t(edge.to)].size(), n_from = clouds[std::size_t(edge.from)].size();
  for (std::size_t k = 0; k < edge.correspondences.size(); ++k) {
    const Correspondence& c = edge.correspondences[k];
    const bool ok = c.source >= 0 && std::size_t(c.source) < n_to && c.target >= 0 && std::size_t(c.target) < n_from;
    if (ok) continue;
    std::ostringstream what;
    what << edgeName(edge, index) << ": correspondence " << k << " (source " << c.source << ", target " << c.target
         << ") is outside the clouds (cloud " << edge.to << " has " << n_to << " points, cloud " << edge.from << " has "
         << n_from << "); source must index cloud `to` and target cloud `from`";
    detail::requireInput(false, context, what.str());
  }
}

// The edge's correspondences as mates, skipping pairs with a non-finite point
// or a weight that is not positive.
std::vector<Mate> correspondenceMates(const LoopEdge& edge, const std::vector<PointCloud>& clouds,
                                      const std::optional<Pose3>& T_from_to, const MateOptions& options) {
  const PointCloud& to = clouds[std::size_t(edge.to)];
  const PointCloud& from = clouds[std::size_t(edge.from)];
  std::vector<std::size_t> usable;
  for (std::size_t k = 0; k < edge.correspondences.size(); ++k) {
    const Correspondence& c = edge.correspondences[k];
    if (to.xyz[std::size_t(c.source)].allFinite() && from.xyz[std::size_t(c.target)].allFinite() &&
        std::isfinite(c.weight) && c.weight > 0.0f)
      usable.push_back(k);
  }
  const bool use_transform = options.target == MateTarget::EdgeTransform && T_from_to.has_value();
  std::vector<Mate> mates;
  for (const std::size_t pick : thinned(usable.size(), options.max_per_edge)) {
    const Correspondence& c = edge.correspondences[usable[pick]];
    Mate m;
    m.p = to.xyz[std::size_t(c.source)].cast<double>();
    m.q = use_transform ? Eigen::Vector3d(*T_from_to * m.p) : Eigen::Vector3d(from.xyz[std::size_t(c.target)].cast<double>());
    m.weight = c.weight;
    mates.push_back(m);
  }
  return mates;
}

// Mates made from the edge transform alone: points of cloud `to` and their
// images under T_from_to; the corners of a stand-in cube when the cloud
// cannot fix a rotation.
std::vector<Mate> synthesisedMates(const PointCloud& to, const Pose3& T_from_to, std::size_t limit) {
  std::vector<std::size_t> finite;
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (std::size_t k = 0; k < to.size(); ++k)
    if (to.xyz[k].allFinite()) finite.push_back(k), mean += to.xyz[k].cast<double>();
  if (!finite.empty()) mean /= double(finite.size());
  std::vector<Mate> mates;
  for (const std::size_t pick : thinned(finite.size(), limit)) {
    const Eigen::Vector3d p = to.xyz[finite[pick]].cast<double>();
    mates.push_back({p, T_from_to * p, 1.0});
  }
  if (fixesRotation(mates)) return mates;
  mates.clear();
  for (int corner = 0; corner < 8; ++corner) {
    const Eigen::Vector3d offset((corner & 1) ? 0.5 : -0.5, (corner & 2) ? 0.5 : -0.5, (corner & 4) ? 0.5 : -0.5);
    const Eigen::Vector3d p = mean + kStandInCube * offset;
    mates.push_back({p, T_from_to * p, 1.0});
  }
  return mates;
}

}  // namespace

Pose3 nearestRigid(const Pose3& pose, bool* repaired) {
  Pose3 result = Pose3::Identity();
  if (!pose.matrix().allFinite()) {
    if (repaired != nullptr) *repaired = true;
    return result;
  }
  const Eigen::Matrix3d A = pose.matrix().topLeftCorner<3, 3>();
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(A, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d D = Eigen::Matrix3d::Identity();
  D(2, 2) = (svd.matrixU() * svd.matrixV().transpose()).determinant() < 0.0 ? -1.0 : 1.0;
  result.linear() = svd.matrixU() * D * svd.matrixV().transpose();
  result.translation() = pose.matrix().topRightCorner<3, 1>();
  if (repaired != nullptr) *repaired = !(result.matrix() - pose.matrix()).isZero(1e-6);
  return result;
}

std::vector<Pose3> cleanPoses(const std::vector<Pose3>& poses, Logger& log) {
  std::vector<Pose3> clean;
  std::string repaired_frames;
  for (std::size_t i = 0; i < poses.size(); ++i) {
    bool repaired = false;
    clean.push_back(nearestRigid(poses[i], &repaired));
    if (repaired) repaired_frames += (repaired_frames.empty() ? "" : ", ") + std::to_string(i);
  }
  if (!repaired_frames.empty())
    log.warn("initial poses of frames " + repaired_frames +
             " were not rigid (or not finite); using the nearest rotation (identity when not finite)");
  return clean;
}

std::vector<EdgeMates> buildMates(const std::vector<PointCloud>& clouds, const LoopGraph& graph,
                                  const MateOptions& options, Context& context) {
  std::vector<EdgeMates> result;
  int synthesised = 0;
  std::string dropped;
  for (std::size_t e = 0; e < graph.edges.size(); ++e) {
    const LoopEdge& edge = graph.edges[e];
    checkIndices(edge, e, clouds, context);
    std::optional<Pose3> T_from_to;
    if (edge.T_from_to.matrix().allFinite()) T_from_to = nearestRigid(edge.T_from_to);
    EdgeMates mates{edge.from, edge.to, correspondenceMates(edge, clouds, T_from_to, options), false};
    if (!fixesRotation(mates.mates)) {
      if (!T_from_to) {
        dropped += (dropped.empty() ? "" : ", ") + edgeName(edge, e);
        continue;
      }
      mates.mates = synthesisedMates(clouds[std::size_t(edge.to)], *T_from_to, options.max_per_edge);
      mates.synthesised = true;
      ++synthesised;
    }
    result.push_back(std::move(mates));
  }
  if (synthesised > 0)
    context.logger().debug(std::to_string(synthesised) +
                           " edges had no usable correspondences; their mates come from T_from_to");
  if (!dropped.empty())
    context.logger().warn(dropped + ": T_from_to is not finite and the correspondences do not fix a pose; "
                                    "the edge is ignored (give it a finite T_from_to or 3+ non-collinear matches)");
  return result;
}

Eigen::Vector3d centroidOfX(const WeightedPairs& pairs) {
  double total = 0.0;
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (std::size_t k = 0; k < pairs.x.size(); ++k) total += pairs.w[k], sum += pairs.w[k] * pairs.x[k];
  return total > 0.0 ? Eigen::Vector3d(sum / total) : Eigen::Vector3d::Zero();
}

std::optional<Pose3> fitRigid(const WeightedPairs& pairs, const Eigen::Matrix3d& fallback_rotation) {
  double total = 0.0;
  Eigen::Vector3d cx = Eigen::Vector3d::Zero(), cy = Eigen::Vector3d::Zero();
  for (std::size_t k = 0; k < pairs.x.size(); ++k) {
    total += pairs.w[k];
    cx += pairs.w[k] * pairs.x[k];
    cy += pairs.w[k] * pairs.y[k];
  }
  if (!(total > 0.0) || !std::isfinite(total)) return std::nullopt;
  cx /= total;
  cy /= total;
  // H = sum w (x - cx)(y - cy)^T = U S V^T; the rotation maximising
  // trace(R H) is V diag(1, 1, d) U^T, d keeping det(R) = +1.
  Eigen::Matrix3d H = Eigen::Matrix3d::Zero();
  for (std::size_t k = 0; k < pairs.x.size(); ++k) H += pairs.w[k] * (pairs.x[k] - cx) * (pairs.y[k] - cy).transpose();
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(H, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const Eigen::Vector3d s = svd.singularValues();
  Eigen::Matrix3d R = fallback_rotation;
  if (s(0) > 1e-30 && s(1) > 1e-12 * s(0)) {  // more than a line: the rotation is fixed
    Eigen::Matrix3d D = Eigen::Matrix3d::Identity();
    D(2, 2) = (svd.matrixV() * svd.matrixU().transpose()).determinant() < 0.0 ? -1.0 : 1.0;
    R = svd.matrixV() * D * svd.matrixU().transpose();
  }
  Pose3 T = Pose3::Identity();
  T.linear() = R;
  T.translation() = cy - R * cx;
  if (!T.matrix().allFinite()) return std::nullopt;
  return T;
}

double mateError(const std::vector<EdgeMates>& edges, const std::vector<Pose3>& poses) {
  double sum_of_squares = 0.0;
  int counted = 0;
  for (const auto& edge : edges) {
    const Pose3& T_from = poses[std::size_t(edge.from)];
    const Pose3& T_to = poses[std::size_t(edge.to)];
    double weighted = 0.0, total = 0.0;
    for (const auto& m : edge.mates) {
      weighted += m.weight * (T_from * m.q - T_to * m.p).squaredNorm();
      total += m.weight;
    }
    if (!(total > 0.0)) continue;
    sum_of_squares += weighted / total;
    ++counted;
  }
  return counted == 0 ? 0.0 : std::sqrt(sum_of_squares / counted);
}

std::vector<std::vector<int>> connectedParts(int n, const std::vector<std::pair<int, int>>& links) {
  std::vector<std::vector<int>> adjacent(std::size_t(std::max(n, 0)));
  for (const auto& [a, b] : links) adjacent[std::size_t(a)].push_back(b), adjacent[std::size_t(b)].push_back(a);
  std::vector<int> part_of(adjacent.size(), -1);
  std::vector<std::vector<int>> parts;
  for (int start = 0; start < n; ++start) {
    if (part_of[std::size_t(start)] >= 0 || adjacent[std::size_t(start)].empty()) continue;
    std::vector<int> part{start}, stack{start};
    part_of[std::size_t(start)] = int(parts.size());
    while (!stack.empty()) {
      const int node = stack.back();
      stack.pop_back();
      for (const int next : adjacent[std::size_t(node)])
        if (part_of[std::size_t(next)] < 0) {
          part_of[std::size_t(next)] = int(parts.size());
          part.push_back(next);
          stack.push_back(next);
        }
    }
    std::sort(part.begin(), part.end());
    parts.push_back(std::move(part));
  }
  return parts;
}

int bestConnected(const std::vector<int>& part, const std::vector<std::pair<int, int>>& links) {
  int best = part.front();
  long best_count = -1;
  for (const int node : part) {  // increasing order: the first of equals wins
    const long count = std::count_if(links.begin(), links.end(),
                                     [node](const auto& l) { return l.first == node || l.second == node; });
    if (count > best_count) best = node, best_count = count;
  }
  return best;
}

int gaugeFrame(const std::vector<int>& part, const std::vector<std::pair<int, int>>& links) {
  return part.front() == 0 ? 0 : bestConnected(part, links);
}

}  // namespace aom::loop_optimizers
