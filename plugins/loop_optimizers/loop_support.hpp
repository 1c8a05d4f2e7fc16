#pragma once
// Pieces shared by the loop optimisers: repaired input poses, each edge's
// point pairs ("mates"), the weighted closed-form rigid fit, the graph's
// connected parts and the error both plugins report, so that their
// initial_error and final_error mean the same thing.
#include <cstddef>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <aom/loop_optimizer.hpp>

namespace aom::loop_optimizers {

/// One matched pair of an edge: `p` in cloud `to`'s frame, `q` in cloud
/// `from`'s frame, so that T_from_to * p ≈ q.
struct Mate {
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
  Eigen::Vector3d q = Eigen::Vector3d::Zero();
  double weight = 1.0;
};

/// Where an edge's mate of a corresponded point lies in cloud `from`.
enum class MateTarget {
  MatchedPoint,   ///< the matched point of cloud `from` itself
  EdgeTransform,  ///< T_from_to * p: the pair agrees exactly with the pairwise alignment
};

struct MateOptions {
  MateTarget target = MateTarget::MatchedPoint;
  std::size_t max_per_edge = 500;  ///< more are thinned with a fixed stride (deterministic)
};

struct EdgeMates {
  int from = 0;
  int to = 0;
  std::vector<Mate> mates;
  bool synthesised = false;  ///< made from T_from_to: no usable correspondences
};

/// The nearest rigid transform (SVD of the linear part); identity when any
/// entry is not finite. `repaired` says whether the input had to change.
Pose3 nearestRigid(const Pose3& pose, bool* repaired = nullptr);

/// Every initial pose made rigid; one warning names the frames repaired.
std::vector<Pose3> cleanPoses(const std::vector<Pose3>& poses, Logger& log);

/// Mates of every usable edge, in the graph's edge order. An edge without
/// usable correspondences (none, non-finite points, collinear) gets mates
/// synthesised from T_from_to; an edge that has neither is dropped with a
/// warning. Correspondence indices outside the clouds are refused by name.
std::vector<EdgeMates> buildMates(const std::vector<PointCloud>& clouds, const LoopGraph& graph,
                                  const MateOptions& options, Context& context);

/// Weighted point pairs for a rigid fit y ≈ T * x.
struct WeightedPairs {
  std::vector<Eigen::Vector3d> x;
  std::vector<Eigen::Vector3d> y;
  std::vector<double> w;
  void add(const Eigen::Vector3d& from, const Eigen::Vector3d& to, double weight) {
    x.push_back(from);
    y.push_back(to);
    w.push_back(weight);
  }
};

/// Weighted least-squares rigid fit (Kabsch/Umeyama without scale). When the
/// points do not fix a rotation (all on one line or one point) the rotation
/// stays `fallback_rotation` and only the translation is fitted. nullopt when
/// the weights sum to zero.
std::optional<Pose3> fitRigid(const WeightedPairs& pairs, const Eigen::Matrix3d& fallback_rotation);

/// Weighted centroid of the `x` side of the pairs.
Eigen::Vector3d centroidOfX(const WeightedPairs& pairs);

/// The error both plugins report, in metres: for each edge the weighted RMS
/// distance between its mates mapped into M (|T_M_from q - T_M_to p|), then
/// the RMS of these over the edges (every edge counts once, however many
/// mates it has). 0 without edges.
double mateError(const std::vector<EdgeMates>& edges, const std::vector<Pose3>& poses);

/// Connected parts of the graph over frames 0..n-1 given its links (from, to).
/// Each part lists its frames in increasing order; frames without links are
/// left out.
std::vector<std::vector<int>> connectedParts(int n, const std::vector<std::pair<int, int>>& links);

/// The frame with the most links in `part`; ties go to the lowest index.
int bestConnected(const std::vector<int>& part, const std::vector<std::pair<int, int>>& links);

/// The frame held fixed in `part`: frame 0 when the part holds it (the model
/// frame is frame 0's), else its best-connected frame.
int gaugeFrame(const std::vector<int>& part, const std::vector<std::pair<int, int>>& links);

/// True for i -> i+1 and i+1 -> i; every other edge (the closure last -> first
/// and the overlapping non-neighbours) closes a loop.
inline bool isNeighbourEdge(int from, int to) { return from - to == 1 || to - from == 1; }

}  // namespace aom::loop_optimizers
