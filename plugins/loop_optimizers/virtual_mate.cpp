// virtual_mate: multiview relaxation after K. Pulli, "Multiview registration
// for large data sets" (3DIM 1999). Each edge keeps its matched point pairs
// (the "virtual mates"); the frames join an active set one at a time, starting
// from the best-connected frame, and after each join every active frame in
// turn is re-fitted in closed form (weighted Kabsch) to the mates of its
// active neighbours, until no frame's bounding box moves more than epsilon in
// a sweep.
//
// Gauge: the best-connected frame of each connected part stays at its initial
// pose while the part relaxes; afterwards the part holding frame 0 is moved
// rigidly so that T_M_0 is exactly its initial pose (the model frame is frame
// 0's). Frames without edges keep their initial poses (made rigid).
#include <algorithm>
#include <array>
#include <cmath>

#include <aom/loop_optimizer.hpp>

#include "loop_support.hpp"

namespace aom::loop_optimizers {
namespace {

using Corners = std::array<Eigen::Vector3d, 8>;

struct RelaxSettings {
  double epsilon = 1e-4;
  int max_sweeps = 1000;
  double over_relaxation = 1.0;
};

// The corners of the axis-aligned box around `points`, in their own frame.
Corners boxCorners(const std::vector<Eigen::Vector3d>& points) {
  Eigen::Vector3d lo = Eigen::Vector3d::Zero(), hi = Eigen::Vector3d::Zero();
  if (!points.empty()) {
    lo = hi = points.front();
    for (const auto& p : points) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  }
  Corners corners;
  for (int c = 0; c < 8; ++c)
    corners[std::size_t(c)] = {(c & 1) ? hi.x() : lo.x(), (c & 2) ? hi.y() : lo.y(), (c & 4) ? hi.z() : lo.z()};
  return corners;
}

// Each frame's bounding box: of its finite cloud points, else of the points
// its mates hold in its frame (a frame whose cloud is empty or all NaN).
std::vector<Corners> frameBoxes(const std::vector<PointCloud>& clouds, const std::vector<EdgeMates>& edges) {
  std::vector<std::vector<Eigen::Vector3d>> points(clouds.size());
  for (std::size_t i = 0; i < clouds.size(); ++i)
    for (const auto& p : clouds[i].xyz)
      if (p.allFinite()) points[i].push_back(p.cast<double>());
  std::vector<bool> no_points(clouds.size());
  for (std::size_t i = 0; i < clouds.size(); ++i) no_points[i] = points[i].empty();
  for (const auto& edge : edges)
    for (const auto& m : edge.mates) {
      if (no_points[std::size_t(edge.to)]) points[std::size_t(edge.to)].push_back(m.p);
      if (no_points[std::size_t(edge.from)]) points[std::size_t(edge.from)].push_back(m.q);
    }
  std::vector<Corners> boxes;
  for (const auto& frame_points : points) boxes.push_back(boxCorners(frame_points));
  return boxes;
}

// Moves `before` towards `fit` by `omega` (1 = take the fit; more over-relaxes,
// which speeds up the slow, smooth spreading of a loop's closure error round
// the loop). Rotation and the motion of `centre` are scaled alike so that the
// step does not depend on where the frame's origin lies.
Pose3 relaxedStep(const Pose3& before, const Pose3& fit, double omega, const Eigen::Vector3d& centre) {
  if (omega == 1.0) return fit;
  const Eigen::AngleAxisd turn(Eigen::Matrix3d(fit.linear() * before.linear().transpose()));
  Pose3 after = Pose3::Identity();
  after.linear() = Eigen::AngleAxisd(omega * turn.angle(), turn.axis()).toRotationMatrix() * before.linear();
  const Eigen::Vector3d centre_after = before * centre + omega * (fit * centre - before * centre);
  after.translation() = centre_after - after.linear() * centre;
  return after;
}

class Relaxation {
 public:
  Relaxation(const std::vector<EdgeMates>& edges, std::vector<Corners> boxes, std::vector<Pose3>& poses,
             RelaxSettings settings)
      : edges_(edges), boxes_(std::move(boxes)), poses_(poses), settings_(settings),
        incident_(poses.size()), active_(poses.size(), false) {
    for (std::size_t e = 0; e < edges_.size(); ++e) {
      incident_[std::size_t(edges_[e].from)].push_back(e);
      incident_[std::size_t(edges_[e].to)].push_back(e);
    }
  }

  /// Grows the active set over `part` from `anchor`, relaxing after every
  /// join. True when the final relaxation reached epsilon.
  bool solvePart(const std::vector<int>& part, int anchor) {
    order_ = {anchor};
    active_[std::size_t(anchor)] = true;
    bool converged = true;
    for (int next = nextToJoin(part); next >= 0; next = nextToJoin(part)) {
      if (const auto fit = fitToActive(next)) poses_[std::size_t(next)] = *fit;
      active_[std::size_t(next)] = true;
      order_.push_back(next);
      converged = relax();
    }
    return converged;
  }

  int sweeps() const { return sweeps_; }

 private:
  int other(std::size_t e, int node) const { return edges_[e].from == node ? edges_[e].to : edges_[e].from; }

  int activeLinks(int node) const {
    return int(std::count_if(incident_[std::size_t(node)].begin(), incident_[std::size_t(node)].end(),
                             [&](std::size_t e) { return active_[std::size_t(other(e, node))]; }));
  }

  // The inactive frame with the most edges into the active set (Pulli adds
  // the frame best tied to what is already placed); ties: lowest index.
  int nextToJoin(const std::vector<int>& part) const {
    int best = -1, best_links = 0;
    for (const int node : part) {
      if (active_[std::size_t(node)]) continue;
      const int links = activeLinks(node);
      if (links > best_links) best = node, best_links = links;
    }
    return best;
  }

  // The mates of every edge joining `node` to an active frame, as pairs
  // (point in node's frame, its mate placed in M by the neighbour's pose).
  WeightedPairs activePairs(int node) const {
    WeightedPairs pairs;
    for (const std::size_t e : incident_[std::size_t(node)]) {
      const int neighbour = other(e, node);
      if (!active_[std::size_t(neighbour)]) continue;
      const Pose3& T_neighbour = poses_[std::size_t(neighbour)];
      const bool node_is_to = edges_[e].to == node;
      for (const auto& m : edges_[e].mates)
        pairs.add(node_is_to ? m.p : m.q, T_neighbour * (node_is_to ? m.q : m.p), m.weight);
    }
    return pairs;
  }

  std::optional<Pose3> fitToActive(int node) const {
    return fitRigid(activePairs(node), poses_[std::size_t(node)].linear());
  }

  double boxMotion(int node, const Pose3& before, const Pose3& after) const {
    double largest = 0.0;
    for (const auto& corner : boxes_[std::size_t(node)]) largest = std::max(largest, (after * corner - before * corner).norm());
    return largest;
  }

  // Sweeps over the active frames in joining order (the anchor stays put)
  // until no bounding-box corner moved epsilon or more in a sweep.
  bool relax() {
    for (int sweep = 0; sweep < settings_.max_sweeps; ++sweep) {
      ++sweeps_;
      double moved = 0.0;
      for (std::size_t k = 1; k < order_.size(); ++k) {
        const int node = order_[k];
        const WeightedPairs pairs = activePairs(node);
        const Pose3 before = poses_[std::size_t(node)];
        const auto fit = fitRigid(pairs, before.linear());
        if (!fit) continue;
        const Pose3 after = relaxedStep(before, *fit, settings_.over_relaxation, centroidOfX(pairs));
        poses_[std::size_t(node)] = after;
        moved = std::max(moved, boxMotion(node, before, after));
      }
      if (moved < settings_.epsilon) return true;
    }
    return false;
  }

  const std::vector<EdgeMates>& edges_;
  std::vector<Corners> boxes_;
  std::vector<Pose3>& poses_;
  RelaxSettings settings_;
  std::vector<std::vector<std::size_t>> incident_;
  std::vector<bool> active_;
  std::vector<int> order_;
  int sweeps_ = 0;
};

class VirtualMate final : public LoopOptimizer {
 public:
  static constexpr const char* kSummary =
      "Pulli 1999 multiview relaxation: closed-form re-fit of one frame at a time to its neighbours' virtual mates";

  static ParamSchema parameters() {
    ParamSchema s;
    s.real("epsilon", 1e-4, "m",
           "stop relaxing when no frame's bounding-box corner moved this much or more during a sweep")
        .range(1e-9, 0.01);
    s.integer("max_sweeps", 1000, "",
              "most relaxation sweeps after each frame joins the active set (converged = false when reached)")
        .range(1, 1000000);
    s.integer("max_mates_per_edge", 500, "",
              "mates kept per edge (more correspondences are thinned with a fixed stride); also the number of "
              "points sampled when an edge without correspondences gets mates from T_from_to")
        .range(3, 1000000);
    s.choice("mate_target", "matched_point", {"matched_point", "edge_transform"},
             "mate of a corresponded point: the matched point of cloud `from`, or the point mapped by T_from_to "
             "(mates then agree exactly with the pairwise alignment)");
    s.real("over_relaxation", 1.0, "",
           "step factor of each re-fit: 1 takes the closed-form fit (Pulli); up to 1.95 over-relaxes, which spreads "
           "a long loop's closure error in fewer sweeps")
        .range(1.0, 1.95);
    return s;
  }

 protected:
  void onConfigure(const Params& params, Context&) override {
    settings_.epsilon = params.real("epsilon");
    settings_.max_sweeps = int(params.integer("max_sweeps"));
    settings_.over_relaxation = params.real("over_relaxation");
    mate_options_.max_per_edge = std::size_t(params.integer("max_mates_per_edge"));
    mate_options_.target =
        params.text("mate_target") == "edge_transform" ? MateTarget::EdgeTransform : MateTarget::MatchedPoint;
  }

  LoopSolution doOptimize(const std::vector<PointCloud>& clouds, const LoopGraph& graph) override {
    const std::vector<Pose3> initial = cleanPoses(graph.initial_poses, log());
    const std::vector<EdgeMates> edges = buildMates(clouds, graph, mate_options_, context());
    LoopSolution solution;
    solution.poses = initial;
    solution.initial_error = mateError(edges, initial);
    solution.converged = true;
    std::vector<std::pair<int, int>> links;
    for (const auto& edge : edges) links.emplace_back(edge.from, edge.to);

    Relaxation relaxation(edges, frameBoxes(clouds, edges), solution.poses, settings_);
    for (const auto& part : connectedParts(int(clouds.size()), links)) {
      const bool part_converged = relaxation.solvePart(part, bestConnected(part, links));
      solution.converged = solution.converged && part_converged;
      if (part.front() == 0) holdFrameZero(part, initial.front(), solution.poses);
    }
    solution.iterations = relaxation.sweeps();
    solution.final_error = mateError(edges, solution.poses);
    log().debug(std::to_string(edges.size()) + " edges, " + std::to_string(solution.iterations) + " sweeps, error " +
                std::to_string(solution.initial_error * 1e3) + " -> " + std::to_string(solution.final_error * 1e3) + " mm");
    if (!solution.converged)
      log().warn("relaxation stopped after max_sweeps = " + std::to_string(settings_.max_sweeps) +
                 " sweeps with a frame still moving epsilon or more; raise max_sweeps or over_relaxation");
    return solution;
  }

 private:
  // Moves the part rigidly so that frame 0 is back at its initial pose: the
  // relative poses stay as relaxed, the model frame stays frame 0's.
  static void holdFrameZero(const std::vector<int>& part, const Pose3& T_M_0, std::vector<Pose3>& poses) {
    const Pose3 correction = T_M_0 * poses.front().inverse();
    for (const int node : part) poses[std::size_t(node)] = nearestRigid(correction * poses[std::size_t(node)]);
    poses.front() = T_M_0;
  }

  RelaxSettings settings_;
  MateOptions mate_options_;
};

}  // namespace

AOM_PLUGIN(loop_optimizer, VirtualMate, "virtual_mate")

}  // namespace aom::loop_optimizers
