// pose_graph: SE(3) pose-graph optimisation with Ceres. Every frame is a unit
// quaternion (on ceres::EigenQuaternionManifold) and a translation; every
// edge adds one relative-pose residual
//
//   E = (T_M_from^-1 T_M_to) T_from_to^-1        (the discrepancy in `from`'s frame)
//   r = sqrt(information) [2 vec(q_E); t_E]       (rotation first, as the information)
//
// A registration's correction is applied in its target's (`from`'s) frame,
// which is why the discrepancy is expressed there. The closure and the other
// non-neighbour edges get a robust loss, since a wrong loop closure is the
// usual gross error; neighbour edges stay quadratic. Frame 0 is held at its
// initial pose (the gauge); a part of the graph not joined to frame 0 holds
// its best-connected frame. One thread, so the result is deterministic.
#include <cmath>
#include <memory>

#include <ceres/ceres.h>
#include <ceres/manifold.h>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

#include <aom/loop_optimizer.hpp>

#include "loop_support.hpp"

namespace aom::loop_optimizers {
namespace {

// Problems up to this many free frames use dense QR; larger ones a sparse
// Cholesky when Ceres has a sparse library.
constexpr int kDenseFrameLimit = 100;

struct RelativePoseResidual {
  Eigen::Quaterniond q_measured_inverse;
  Eigen::Vector3d t_measured;
  Matrix6d sqrt_information;

  template <class T>
  bool operator()(const T* q_from_data, const T* t_from_data, const T* q_to_data, const T* t_to_data,
                  T* residual_data) const {
    const Eigen::Map<const Eigen::Quaternion<T>> q_from(q_from_data), q_to(q_to_data);
    const Eigen::Map<const Eigen::Matrix<T, 3, 1>> t_from(t_from_data), t_to(t_to_data);
    const Eigen::Quaternion<T> q_from_inverse = q_from.conjugate();
    const Eigen::Quaternion<T> q_relative = q_from_inverse * q_to;
    const Eigen::Matrix<T, 3, 1> t_relative = q_from_inverse * (t_to - t_from);
    Eigen::Quaternion<T> q_error = q_relative * q_measured_inverse.cast<T>();
    // q and -q are one rotation: take the one with w >= 0 so that the residual
    // is the small rotation, not the turn the long way round.
    if (q_error.w() < T(0)) q_error.coeffs() = -q_error.coeffs();
    const Eigen::Matrix<T, 3, 1> t_error = t_relative - q_error * t_measured.cast<T>();
    Eigen::Matrix<T, 6, 1> error;
    error << T(2) * q_error.vec(), t_error;
    Eigen::Map<Eigen::Matrix<T, 6, 1>> residual(residual_data);
    residual = sqrt_information.cast<T>() * error;
    return true;
  }
};

// The upper factor U of information = U^T U, so that |U r|^2 = r^T info r;
// nullopt when the matrix is not finite, zero or singular.
std::optional<Matrix6d> informationRoot(const Matrix6d& information) {
  if (!information.allFinite()) return std::nullopt;
  const Matrix6d symmetric = 0.5 * (information + information.transpose());
  const Eigen::SelfAdjointEigenSolver<Matrix6d> eigen(symmetric, Eigen::EigenvaluesOnly);
  const double largest = eigen.eigenvalues()(5);
  if (!(largest > 0.0) || !(eigen.eigenvalues()(0) > 1e-12 * largest)) return std::nullopt;
  const Eigen::LLT<Matrix6d> llt(symmetric);
  if (llt.info() != Eigen::Success) return std::nullopt;
  return Matrix6d(llt.matrixU());
}

// One frame's parameters as Ceres sees them: Eigen's quaternion order
// (x, y, z, w), which is what EigenQuaternionManifold expects.
struct FrameBlock {
  Eigen::Quaterniond q;
  Eigen::Vector3d t;
};

class PoseGraph final : public LoopOptimizer {
 public:
  static constexpr const char* kSummary =
      "SE(3) pose graph in Ceres: quaternion manifold, information-weighted relative poses, robust loop closures";

  static ParamSchema parameters() {
    ParamSchema s;
    s.choice("loss", "huber", {"huber", "cauchy", "none"},
             "robust loss on the closure and other non-neighbour edges (neighbour edges stay quadratic)");
    s.real("loss_scale", 4.0, "",
           "where the robust loss starts to flatten, in units of the information-weighted residual norm "
           "(about sigma; a 6-dof residual of pure noise has norm ~2.4)")
        .range(1e-6, 1e6);
    s.flag("use_edge_information", true,
           "weight each edge by its information matrix; false (or a zero or singular matrix) uses identity");
    s.integer("max_iterations", 100, "", "most Levenberg-Marquardt iterations (converged = false when reached)")
        .range(1, 100000);
    s.real("function_tolerance", 1e-12, "", "stop when the cost changes by less than this fraction")
        .range(1e-20, 1e-2);
    s.integer("max_mates_per_edge", 500, "",
              "point pairs per edge used for initial_error and final_error (the optimisation uses only the "
              "edge transforms)")
        .range(3, 1000000);
    return s;
  }

 protected:
  void onConfigure(const Params& params, Context&) override {
    loss_ = params.text("loss");
    loss_scale_ = params.real("loss_scale");
    use_information_ = params.flag("use_edge_information");
    max_iterations_ = int(params.integer("max_iterations"));
    function_tolerance_ = params.real("function_tolerance");
    mate_options_.max_per_edge = std::size_t(params.integer("max_mates_per_edge"));
  }

  LoopSolution doOptimize(const std::vector<PointCloud>& clouds, const LoopGraph& graph) override {
    const std::vector<Pose3> initial = cleanPoses(graph.initial_poses, log());
    const std::vector<EdgeMates> mates = buildMates(clouds, graph, mate_options_, context());
    LoopSolution solution;
    solution.poses = initial;
    solution.initial_error = mateError(mates, initial);
    solution.final_error = solution.initial_error;
    solution.converged = true;

    std::vector<std::size_t> usable;  // edges whose transform Ceres can use
    for (std::size_t e = 0; e < graph.edges.size(); ++e)
      if (graph.edges[e].T_from_to.matrix().allFinite()) usable.push_back(e);
    if (usable.empty()) return solution;

    std::vector<FrameBlock> blocks;
    for (const auto& pose : initial) blocks.push_back({Eigen::Quaterniond(pose.linear()).normalized(), pose.translation()});
    ceres::Problem problem;
    addResiduals(graph, usable, blocks, problem);
    holdGauges(graph, usable, blocks, problem);

    ceres::Solver::Summary summary;
    ceres::Solve(solverOptions(int(clouds.size())), &problem, &summary);
    std::vector<Pose3> optimised;
    for (const auto& block : blocks) optimised.push_back(toPose(block));
    if (!allFinite(optimised)) {
      log().warn("Ceres returned non-finite poses (" + summary.message + "); keeping the initial poses");
      solution.converged = false;
      return solution;
    }
    solution.poses = optimised;
    solution.iterations = summary.num_successful_steps + summary.num_unsuccessful_steps;
    solution.converged = summary.termination_type == ceres::CONVERGENCE;
    solution.final_error = mateError(mates, solution.poses);
    if (!solution.converged) log().warn("pose graph did not converge: " + summary.message);
    return solution;
  }

 private:
  void addResiduals(const LoopGraph& graph, const std::vector<std::size_t>& usable, std::vector<FrameBlock>& blocks,
                    ceres::Problem& problem) const {
    int identity_fallbacks = 0;
    for (const std::size_t e : usable) {
      const LoopEdge& edge = graph.edges[e];
      const Pose3 measured = nearestRigid(edge.T_from_to);
      std::optional<Matrix6d> root = use_information_ ? informationRoot(edge.information) : std::nullopt;
      if (use_information_ && !root) ++identity_fallbacks;
      auto* functor = new RelativePoseResidual{Eigen::Quaterniond(measured.linear()).normalized().conjugate(),
                                               measured.translation(), root.value_or(Matrix6d::Identity())};
      auto* cost = new ceres::AutoDiffCostFunction<RelativePoseResidual, 6, 4, 3, 4, 3>(functor);
      FrameBlock& from = blocks[std::size_t(edge.from)];
      FrameBlock& to = blocks[std::size_t(edge.to)];
      problem.AddResidualBlock(cost, lossFor(edge), from.q.coeffs().data(), from.t.data(), to.q.coeffs().data(),
                               to.t.data());
    }
    for (auto& block : blocks)
      if (problem.HasParameterBlock(block.q.coeffs().data()))
        problem.SetManifold(block.q.coeffs().data(), new ceres::EigenQuaternionManifold);
    if (identity_fallbacks > 0)
      log().warn(std::to_string(identity_fallbacks) +
                 " edges have a zero, singular or non-finite information matrix; identity is used for them "
                 "(give every edge a positive-definite information, or set use_edge_information: false)");
  }

  // Frame 0, and the best-connected frame of every part not joined to it,
  // stay where they are: without them the poses could all drift together.
  void holdGauges(const LoopGraph& graph, const std::vector<std::size_t>& usable, std::vector<FrameBlock>& blocks,
                  ceres::Problem& problem) const {
    std::vector<std::pair<int, int>> links;
    for (const std::size_t e : usable) links.emplace_back(graph.edges[e].from, graph.edges[e].to);
    for (const auto& part : connectedParts(int(blocks.size()), links)) {
      FrameBlock& gauge = blocks[std::size_t(gaugeFrame(part, links))];
      problem.SetParameterBlockConstant(gauge.q.coeffs().data());
      problem.SetParameterBlockConstant(gauge.t.data());
    }
  }

  ceres::LossFunction* lossFor(const LoopEdge& edge) const {
    if (isNeighbourEdge(edge.from, edge.to) || loss_ == "none") return nullptr;
    if (loss_ == "cauchy") return new ceres::CauchyLoss(loss_scale_);
    return new ceres::HuberLoss(loss_scale_);
  }

  ceres::Solver::Options solverOptions(int frames) const {
    ceres::Solver::Options options;
    options.minimizer_type = ceres::TRUST_REGION;
    options.trust_region_strategy_type = ceres::LEVENBERG_MARQUARDT;
    options.linear_solver_type = ceres::DENSE_QR;
    if (frames > kDenseFrameLimit && ceres::IsSparseLinearAlgebraLibraryTypeAvailable(ceres::SUITE_SPARSE)) {
      options.linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
      options.sparse_linear_algebra_library_type = ceres::SUITE_SPARSE;
    } else if (frames > kDenseFrameLimit && ceres::IsSparseLinearAlgebraLibraryTypeAvailable(ceres::EIGEN_SPARSE)) {
      options.linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
      options.sparse_linear_algebra_library_type = ceres::EIGEN_SPARSE;
    }
    options.max_num_iterations = max_iterations_;
    options.function_tolerance = function_tolerance_;
    options.gradient_tolerance = 1e-14;
    options.parameter_tolerance = 1e-12;
    options.num_threads = 1;  // deterministic: same input, same bits
    options.logging_type = ceres::SILENT;
    options.minimizer_progress_to_stdout = false;
    return options;
  }

  static Pose3 toPose(const FrameBlock& block) {
    Pose3 pose = Pose3::Identity();
    pose.linear() = block.q.normalized().toRotationMatrix();
    pose.translation() = block.t;
    return pose;
  }

  static bool allFinite(const std::vector<Pose3>& poses) {
    for (const auto& pose : poses)
      if (!pose.matrix().allFinite()) return false;
    return true;
  }

  std::string loss_ = "huber";
  double loss_scale_ = 4.0;
  bool use_information_ = true;
  int max_iterations_ = 100;
  double function_tolerance_ = 1e-12;
  MateOptions mate_options_;
};

}  // namespace

AOM_PLUGIN(loop_optimizer, PoseGraph, "pose_graph")

}  // namespace aom::loop_optimizers
