// The baseline without loop optimisation: every frame keeps the pose its
// neighbour registrations chained to. It reports the same mate error as the
// optimisers, so a run's figures compare like with like.
#include "loop_support.hpp"

namespace aom::loop_optimizers {
namespace {

class Chained final : public LoopOptimizer {
 public:
  static constexpr const char* kSummary =
      "no optimisation: the chained pairwise poses as they are (the baseline for virtual_mate and pose_graph)";

 protected:
  LoopSolution doOptimize(const std::vector<PointCloud>& clouds, const LoopGraph& graph) override {
    LoopSolution solution;
    solution.poses = cleanPoses(graph.initial_poses, log());
    const std::vector<EdgeMates> edges = buildMates(clouds, graph, MateOptions{}, context());
    solution.initial_error = solution.final_error = mateError(edges, solution.poses);
    solution.converged = true;
    return solution;
  }
};

}  // namespace

AOM_PLUGIN(loop_optimizer, Chained, "chained")

}  // namespace aom::loop_optimizers
