#pragma once
// Kind "loop_optimizer": globally consistent poses for all frames of one
// rotation loop, from the pairwise alignments between them.
#include <vector>

#include "kind_checks.hpp"
#include "plugin.hpp"
#include "registration.hpp"
#include "types.hpp"

namespace aom {

/// One pairwise alignment: T_from_to maps points of cloud `to` into cloud `from`'s frame.
struct LoopEdge {
  int from = 0;
  int to = 0;
  Pose3 T_from_to = Pose3::Identity();
  Matrix6d information = Matrix6d::Identity();
  std::vector<Correspondence> correspondences;  ///< source = `to`, target = `from`
};

struct LoopGraph {
  std::vector<Pose3> initial_poses;  ///< T_M_i for every frame i of the loop
  std::vector<LoopEdge> edges;       ///< neighbours, the closure last -> first, overlapping non-neighbours
};

struct LoopSolution {
  std::vector<Pose3> poses;  ///< T_M_i, same order as the graph's
  int iterations = 0;
  bool converged = false;
  double initial_error = 0.0;  ///< plugin-defined residual before optimisation
  double final_error = 0.0;    ///< ... and after
};

class LoopOptimizer : public Plugin {
 public:
  static constexpr const char* kKind = "loop_optimizer";
  const char* kind() const final { return kKind; }

  /// `clouds[i]` is frame i's object cloud in its own frame.
  LoopSolution optimize(const std::vector<PointCloud>& clouds, const LoopGraph& graph) {
    const int n = static_cast<int>(clouds.size());
    detail::requireInput(graph.initial_poses.size() == clouds.size(), context(),
                         "one initial pose per cloud is needed; got " + std::to_string(graph.initial_poses.size()) +
                             " poses for " + std::to_string(n) + " clouds");
    for (const auto& edge : graph.edges)
      detail::requireInput(edge.from >= 0 && edge.from < n && edge.to >= 0 && edge.to < n && edge.from != edge.to,
                           context(), "edge " + std::to_string(edge.from) + " -> " + std::to_string(edge.to) +
                                          " must join two different frames in [0, " + std::to_string(n) + ")");
    LoopSolution solution = timed("optimize", [&] { return doOptimize(clouds, graph); });
    detail::requireResult(solution.poses.size() == clouds.size(), context(), "one pose per cloud must be returned");
    for (const auto& pose : solution.poses) detail::requireResult(isRigid(pose, 1e-4), context(), "a pose is not rigid");
    return solution;
  }

 protected:
  virtual LoopSolution doOptimize(const std::vector<PointCloud>& clouds, const LoopGraph& graph) = 0;
};

namespace kinds { using loop_optimizer = LoopOptimizer; }

}  // namespace aom
