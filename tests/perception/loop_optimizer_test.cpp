// The loop optimisers (virtual_mate, pose_graph) against known poses:
//  - a synthetic ring of 24 frames of a box turning 15 deg a step (analytic
//    truth), and
//  - a simulated rotation loop of the milk box (MuJoCo pushes, Kinect noise),
// each with edges from the true relative poses perturbed by drifting noise
// (about 0.3 deg and 1 mm per edge, biased, so the chained poses drift).
// Criteria: the loop-closure error shrinks and ends within 1 deg and 3 mm,
// and every pose ends near the truth. Plus determinism and degenerate inputs.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <iostream>
#include <limits>
#include <random>
#include <unordered_map>

#include <gtest/gtest.h>

#include <aom/loop_optimizer.hpp>
#include <aom/registration.hpp>

#include "aom/perception/quality.hpp"
#include "perception_support.hpp"
#include "plugin_host.hpp"

namespace aom::test {
namespace {
constexpr double kDeg = M_PI / 180.0;
constexpr double kMaxClosureDeg = 1.0;
constexpr double kMaxClosureM = 0.003;

std::string configOf(const std::string& plugin, const std::string& extra = "") {
  return "loop_optimizer: {plugin: " + plugin + (extra.empty() ? "" : ", " + extra) + "}\n";
}

// ---------------------------------------------------------------- loops with truth

struct TruthLoop {
  std::vector<PointCloud> clouds;
  std::vector<Pose3> truth;  ///< true T_M_i
  LoopGraph graph;           ///< initial poses = chained neighbour edges
  std::size_t closure = 0;   ///< index of the closure edge last -> first
};

Pose3 turnAboutZ(double yaw, const Eigen::Vector3d& t) {
  Pose3 pose = Pose3::Identity();
  pose.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  pose.translation() = t;
  return pose;
}

// A drifting error of about 0.3 deg and 0.8 mm: a bias about and along the
// table normal (the same every edge, so it accumulates round the loop and the
// closure sees it) plus random parts. Applied in `from`'s frame, as a
// registration would err. (A bias across the normal would turn with the
// object and add up to a circle that no loop closure can observe.)
Pose3 edgeNoise(std::mt19937& rng) {
  std::normal_distribution<double> rot(0.0, 0.1 * kDeg), trans(0.0, 0.0004);
  const Eigen::Vector3d w = Eigen::Vector3d(0, 0, 0.25 * kDeg) + Eigen::Vector3d(rot(rng), rot(rng), rot(rng));
  Pose3 noise = Pose3::Identity();
  noise.linear() = Eigen::AngleAxisd(w.norm(), w.normalized()).toRotationMatrix();
  noise.translation() = Eigen::Vector3d(0, 0, 0.0004) + Eigen::Vector3d(trans(rng), trans(rng), trans(rng));
  return noise;
}

Matrix6d noiseInformation() {
  Matrix6d information = Matrix6d::Zero();
  information.diagonal() << Eigen::Vector3d::Constant(1.0 / std::pow(0.3 * kDeg, 2)),
      Eigen::Vector3d::Constant(1.0 / std::pow(0.001, 2));
  return information;
}

// Neighbours i -> i+1, the closure last -> first, then every `stride`-th
// frame to the one two ahead (overlapping non-neighbours).
std::vector<std::pair<int, int>> loopLinks(int n, int stride) {
  std::vector<std::pair<int, int>> links;
  for (int i = 0; i + 1 < n; ++i) links.emplace_back(i, i + 1);
  links.emplace_back(n - 1, 0);
  for (int i = 0; i + 2 < n; i += stride) links.emplace_back(i, i + 2);
  return links;
}

// Edges with measured = noise * truth; initial poses chain the neighbour edges.
template <class Matcher>
void addNoisyEdges(TruthLoop& loop, int stride, std::uint32_t seed, Matcher&& match) {
  std::mt19937 rng(seed);
  const int n = int(loop.truth.size());
  for (const auto& [a, b] : loopLinks(n, stride)) {
    LoopEdge edge;
    edge.from = a;
    edge.to = b;
    edge.T_from_to = edgeNoise(rng) * loop.truth[std::size_t(a)].inverse() * loop.truth[std::size_t(b)];
    edge.information = noiseInformation();
    edge.correspondences = match(a, b, edge.T_from_to);
    if (a == n - 1 && b == 0) loop.closure = loop.graph.edges.size();
    loop.graph.edges.push_back(std::move(edge));
  }
  loop.graph.initial_poses = {Pose3::Identity()};
  for (int i = 0; i + 1 < n; ++i)
    loop.graph.initial_poses.push_back(loop.graph.initial_poses.back() * loop.graph.edges[std::size_t(i)].T_from_to);
}

// The synthetic box: 128 x 257 x 119 mm standing at the object origin,
// its four sides and top sampled on a grid (the bottom is on the table).
struct SurfacePoint {
  Eigen::Vector3d p;
  Eigen::Vector3d n;
};

std::vector<SurfacePoint> boxSurface(double step) {
  const Eigen::Vector3d half(0.064, 0.1285, 0.119 / 2);
  const Eigen::Vector3d centre(0, 0, half.z());
  std::vector<SurfacePoint> points;
  for (int axis = 0; axis < 3; ++axis)
    for (const double sign : {1.0, -1.0}) {
      if (axis == 2 && sign < 0) continue;  // the bottom
      const int u = (axis + 1) % 3, v = (axis + 2) % 3;
      for (double a = -half[u]; a <= half[u]; a += step)
        for (double b = -half[v]; b <= half[v]; b += step) {
          Eigen::Vector3d p = centre;
          p[axis] += sign * half[axis];
          p[u] += a;
          p[v] += b;
          points.push_back({p, sign * Eigen::Vector3d::Unit(axis)});
        }
    }
  return points;
}

// 24 frames, 15 deg apart, the box wandering a few millimetres as pushes move
// it; each frame sees the sides facing the camera, with 0.5 mm noise.
// Correspondences are the true ones (same surface point), a third of them.
TruthLoop syntheticRing(int n = 24) {
  const std::vector<SurfacePoint> surface = boxSurface(0.006);
  const Eigen::Vector3d camera_W(0.0, -0.9, 0.7);
  std::mt19937 rng(7);
  std::normal_distribution<double> jitter(0.0, 0.0005);
  TruthLoop loop;
  std::vector<Pose3> T_W_O;
  std::vector<std::vector<int>> index_of(std::size_t(n), std::vector<int>(surface.size(), -1));
  for (int i = 0; i < n; ++i) {
    T_W_O.push_back(turnAboutZ(15.0 * kDeg * i, {0.01 * std::sin(0.7 * i), 0.008 * std::cos(0.4 * i), 0.0}));
    PointCloud cloud;
    for (std::size_t k = 0; k < surface.size(); ++k) {
      const Eigen::Vector3d p = T_W_O.back() * surface[k].p;
      const Eigen::Vector3d to_camera = (camera_W - p).normalized();
      if ((T_W_O.back().linear() * surface[k].n).dot(to_camera) < 0.15) continue;  // hidden or grazing
      index_of[std::size_t(i)][k] = int(cloud.size());
      cloud.xyz.push_back((p + Eigen::Vector3d(jitter(rng), jitter(rng), jitter(rng))).cast<float>());
      cloud.rgb.push_back({std::uint8_t(40 + 60 * (k % 3)), 90, std::uint8_t(200 - k % 50)});
    }
    loop.clouds.push_back(std::move(cloud));
    loop.truth.push_back(T_W_O.front() * T_W_O.back().inverse());
  }
  addNoisyEdges(loop, 6, 11, [&](int a, int b, const Pose3&) {
    std::vector<Correspondence> matches;
    for (std::size_t k = 0; k < surface.size(); k += 3) {
      const int target = index_of[std::size_t(a)][k], source = index_of[std::size_t(b)][k];
      if (target >= 0 && source >= 0) matches.push_back({source, target, 1.0f});
    }
    return matches;
  });
  return loop;
}

// ---------------------------------------------------------------- nearest neighbours

// A uniform grid over one cloud for nearest-neighbour look-ups within `radius`.
class PointGrid {
 public:
  PointGrid(const PointCloud& cloud, double radius) : cloud_(cloud), cell_(radius) {
    for (std::size_t k = 0; k < cloud.size(); ++k) cells_[key(cloud.xyz[k].cast<double>())].push_back(int(k));
  }
  /// Index of the nearest point within the radius, or -1.
  int nearest(const Eigen::Vector3d& p) const {
    int best = -1;
    double best_distance = cell_ * cell_;
    const Eigen::Vector3i c = cellOf(p);
    for (int dx = -1; dx <= 1; ++dx)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dz = -1; dz <= 1; ++dz) {
          const auto it = cells_.find(pack(c + Eigen::Vector3i(dx, dy, dz)));
          if (it == cells_.end()) continue;
          for (const int k : it->second) {
            const double d = (cloud_.xyz[std::size_t(k)].cast<double>() - p).squaredNorm();
            if (d < best_distance) best_distance = d, best = k;
          }
        }
    return best;
  }

 private:
  Eigen::Vector3i cellOf(const Eigen::Vector3d& p) const { return (p / cell_).array().floor().cast<int>(); }
  static std::int64_t pack(const Eigen::Vector3i& c) {
    return (std::int64_t(c.x() + (1 << 20)) << 42) | (std::int64_t(c.y() + (1 << 20)) << 21) | std::int64_t(c.z() + (1 << 20));
  }
  std::int64_t key(const Eigen::Vector3d& p) const { return pack(cellOf(p)); }

  const PointCloud& cloud_;
  double cell_;
  std::unordered_map<std::int64_t, std::vector<int>> cells_;
};

// The milk box pushed round by the simulated arm, cut after the frame that
// comes closest to one full turn (a rotation loop). Correspondences are what a
// registration converged on the perturbed edge would return: samples of cloud
// `to` mapped by the measured T_from_to, paired with their nearest point of
// cloud `from` within 6 mm.
struct SimulatedLoop {
  TruthLoop loop;
  double turned_deg = 0.0;  ///< object yaw from the first frame to the last kept
  double seconds = 0.0;     ///< to simulate the pushes
};

constexpr int kSimulatedPushes = 38;  // ~10.6 deg a push: a full turn and some to spare

// Frames 0..k, with k the frame whose accumulated yaw is nearest 360 deg.
std::vector<TruthFrame> oneTurn(std::vector<TruthFrame> frames, double& turned_deg) {
  double total = 0.0, best_gap = 1e9;
  std::size_t keep = frames.size();
  for (std::size_t i = 1; i < frames.size(); ++i) {
    const Eigen::Matrix3d R = frames[i - 1].T_W_O.linear().transpose() * frames[i].T_W_O.linear();
    total += std::atan2(R(1, 0), R(0, 0)) / kDeg;
    if (std::abs(std::abs(total) - 360.0) < best_gap) best_gap = std::abs(std::abs(total) - 360.0), keep = i + 1, turned_deg = total;
  }
  frames.resize(keep);
  return frames;
}

const SimulatedLoop& simulatedLoop() {
  static const SimulatedLoop simulated = [] {
    SimulatedLoop s;
    const auto start = std::chrono::steady_clock::now();
    const std::vector<TruthFrame> frames = oneTurn(rotationLoop(kSimulatedPushes), s.turned_deg);
    s.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    for (const auto& frame : frames) {
      s.loop.clouds.push_back(frame.object_W);
      s.loop.truth.push_back(frames.front().T_W_O * frame.T_W_O.inverse());
    }
    std::vector<PointGrid> grids;
    for (const auto& cloud : s.loop.clouds) grids.emplace_back(cloud, 0.006);
    addNoisyEdges(s.loop, 4, 23, [&](int a, int b, const Pose3& T_from_to) {
      std::vector<Correspondence> matches;
      const PointCloud& to = s.loop.clouds[std::size_t(b)];
      const std::size_t stride = std::max<std::size_t>(1, to.size() / 1500);
      for (std::size_t k = 0; k < to.size(); k += stride) {
        const int target = grids[std::size_t(a)].nearest(T_from_to * to.xyz[k].cast<double>());
        if (target >= 0) matches.push_back({std::int32_t(k), target, 1.0f});
      }
      return matches;
    });
    return s;
  }();
  return simulated;
}

// ---------------------------------------------------------------- errors

struct LoopErrors {
  double closure_deg = 0, closure_m = 0;  ///< T_M_last^-1 T_M_0 against the closure edge
  double last_deg = 0, last_m = 0;        ///< the last frame's pose against the truth
  double worst_deg = 0, worst_m = 0;      ///< the worst frame against the truth
};

LoopErrors errorsOf(const TruthLoop& loop, const std::vector<Pose3>& poses) {
  LoopErrors e;
  const Pose3 closed = poses.back().inverse() * poses.front();
  const Pose3& measured = loop.graph.edges[loop.closure].T_from_to;
  e.closure_deg = rotationErrorDeg(closed, measured);
  e.closure_m = translationError(closed, measured);
  e.last_deg = rotationErrorDeg(poses.back(), loop.truth.back());
  e.last_m = translationError(poses.back(), loop.truth.back());
  for (std::size_t i = 0; i < poses.size(); ++i) {
    e.worst_deg = std::max(e.worst_deg, rotationErrorDeg(poses[i], loop.truth[i]));
    e.worst_m = std::max(e.worst_m, translationError(poses[i], loop.truth[i]));
  }
  return e;
}

std::ostream& operator<<(std::ostream& out, const LoopErrors& e) {
  return out << "closure " << e.closure_deg << " deg / " << e.closure_m * 1e3 << " mm, last frame vs truth "
             << e.last_deg << " deg / " << e.last_m * 1e3 << " mm, worst frame " << e.worst_deg << " deg / "
             << e.worst_m * 1e3 << " mm";
}

struct Outcome {
  LoopSolution solution;
  LoopErrors before, after;
  double milliseconds = 0.0;
};

Outcome optimise(const std::string& config, const TruthLoop& loop, const std::string& label) {
  PluginHost host(config);
  Outcome outcome;
  const auto start = std::chrono::steady_clock::now();
  outcome.solution = host.get<LoopOptimizer>().optimize(loop.clouds, loop.graph);
  outcome.milliseconds = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  outcome.before = errorsOf(loop, loop.graph.initial_poses);
  outcome.after = errorsOf(loop, outcome.solution.poses);
  std::cout << label << ": " << outcome.milliseconds << " ms, " << outcome.solution.iterations << " iterations, converged "
            << outcome.solution.converged << ", error " << outcome.solution.initial_error * 1e3 << " -> "
            << outcome.solution.final_error * 1e3 << " mm\n  before: " << outcome.before
            << "\n  after:  " << outcome.after << "\n";
  return outcome;
}

// How far from the truth a frame may end. The frames half way round carry the
// random part of about N/4 edges' noise, which no loop closure can observe
// (about 2.5 x 0.7 mm here), so "near" is wider than the closure criteria.
struct NearTruth {
  double deg = 1.0;
  double m = 0.005;
};

void expectClosedLoop(const Outcome& o, NearTruth near = {}) {
  EXPECT_TRUE(o.solution.converged);
  EXPECT_LT(o.after.closure_deg, o.before.closure_deg);
  EXPECT_LT(o.after.last_deg, o.before.last_deg);
  EXPECT_LT(o.after.last_m, o.before.last_m);
  EXPECT_LE(o.after.closure_deg, kMaxClosureDeg);
  EXPECT_LE(o.after.closure_m, kMaxClosureM);
  EXPECT_LE(o.after.last_deg, kMaxClosureDeg);
  EXPECT_LE(o.after.last_m, kMaxClosureM);
  EXPECT_LE(o.after.worst_deg, near.deg) << "poses near truth";
  EXPECT_LE(o.after.worst_m, near.m) << "poses near truth";
  EXPECT_LT(o.solution.final_error, o.solution.initial_error);
  EXPECT_TRUE(o.solution.poses.front().isApprox(Pose3::Identity(), 1e-9)) << "frame 0 is the gauge";
}

bool allFiniteRigid(const std::vector<Pose3>& poses) {
  for (const auto& pose : poses)
    if (!isRigid(pose, 1e-6)) return false;
  return true;
}

// ---------------------------------------------------------------- synthetic ring

TEST(LoopSyntheticRing, TheDriftingChainIsFarFromClosedBeforeOptimisation) {
  const TruthLoop loop = syntheticRing();
  ASSERT_EQ(loop.clouds.size(), 24u);
  const LoopErrors e = errorsOf(loop, loop.graph.initial_poses);
  EXPECT_GT(e.closure_deg, 3.0) << e;  // the test would prove nothing on an almost closed chain
}

// The synthetic correspondences pair the same surface point, so the matched
// points carry the truth whatever the edge transforms say.
TEST(VirtualMateLoop, SyntheticRingClosesOnTheMatchedPoints) {
  expectClosedLoop(optimise(configOf("virtual_mate"), syntheticRing(), "virtual_mate, synthetic ring"), {0.5, 0.001});
}

// Mates that agree exactly with the noisy edges: the closure criteria hold,
// but half way round the frames tilt by up to ~2.4 deg. The point-to-point
// cost over partial overlaps (front faces and top) absorbs part of the
// biased z and yaw drift as tilt. It is the objective, not the relaxation
// stopping early: with the biases alone the truth costs 0.59 mm RMS and the
// optimum found 0.51 mm, 1.6 deg away. Without the biases the worst frame is
// 0.7 deg / 2.1 mm.
TEST(VirtualMateLoop, SyntheticRingClosesOnMatesFromTheEdgeTransforms) {
  expectClosedLoop(optimise(configOf("virtual_mate", "mate_target: edge_transform"), syntheticRing(),
                            "virtual_mate (edge_transform mates), synthetic ring"),
                   {3.0, 0.008});
}

TEST(VirtualMateLoop, OverRelaxationReachesTheSameLoopInFewerSweeps) {
  const TruthLoop loop = syntheticRing();
  const std::string mates = "mate_target: edge_transform, epsilon: 1.0e-6";
  const Outcome plain = optimise(configOf("virtual_mate", mates), loop, "virtual_mate, omega 1.0");
  const Outcome fast = optimise(configOf("virtual_mate", mates + ", over_relaxation: 1.7"), loop, "virtual_mate, omega 1.7");
  EXPECT_LT(fast.solution.iterations, plain.solution.iterations);
  for (std::size_t i = 0; i < loop.truth.size(); ++i) {
    EXPECT_LT(rotationErrorDeg(fast.solution.poses[i], plain.solution.poses[i]), 0.05) << "frame " << i;
    EXPECT_LT(translationError(fast.solution.poses[i], plain.solution.poses[i]), 2e-4) << "frame " << i;
  }
}

TEST(PoseGraphLoop, SyntheticRingCloses) {
  expectClosedLoop(optimise(configOf("pose_graph"), syntheticRing(), "pose_graph, synthetic ring"));
}

TEST(PoseGraphLoop, SyntheticRingClosesWithCauchyLoss) {
  expectClosedLoop(optimise(configOf("pose_graph", "loss: cauchy"), syntheticRing(), "pose_graph (cauchy), synthetic ring"));
}

// A non-neighbour edge 20 deg and 5 cm wrong: Huber bounds its pull, Cauchy
// all but ignores it, a plain quadratic cost bends the loop by ~10 deg.
TEST(PoseGraphLoop, AWrongNonNeighbourEdgeIsDownWeightedByTheRobustLoss) {
  TruthLoop loop = syntheticRing();
  LoopEdge& wrong = loop.graph.edges.back();
  ASSERT_FALSE(wrong.from - wrong.to == 1 || wrong.to - wrong.from == 1);
  wrong.T_from_to = turnAboutZ(20.0 * kDeg, {0.05, 0, 0}) * wrong.T_from_to;
  wrong.correspondences.clear();
  const Outcome huber = optimise(configOf("pose_graph"), loop, "pose_graph, one wrong edge, huber");
  const Outcome cauchy = optimise(configOf("pose_graph", "loss: cauchy"), loop, "pose_graph, one wrong edge, cauchy");
  const Outcome plain = optimise(configOf("pose_graph", "loss: none"), loop, "pose_graph, one wrong edge, no loss");
  EXPECT_GT(plain.after.worst_deg, 5.0);
  EXPECT_LT(huber.after.worst_deg, plain.after.worst_deg / 4);
  EXPECT_LE(huber.after.last_deg, kMaxClosureDeg);
  EXPECT_LE(huber.after.last_m, kMaxClosureM);
  EXPECT_LE(cauchy.after.worst_deg, NearTruth{}.deg);
  EXPECT_LE(cauchy.after.worst_m, NearTruth{}.m);
}

TEST(PoseGraphLoop, ZeroOrSingularInformationFallsBackToIdentityAndStillCloses) {
  TruthLoop loop = syntheticRing();
  for (auto& edge : loop.graph.edges) edge.information = Matrix6d::Zero();
  loop.graph.edges[2].information.diagonal() << 1e6, 1e6, 1e6, 0, 0, 0;  // singular: translation unknown
  loop.graph.edges[1].information(0, 0) = std::nan("");
  const Outcome o = optimise(configOf("pose_graph"), loop, "pose_graph, no information");
  EXPECT_TRUE(allFiniteRigid(o.solution.poses));
  EXPECT_LE(o.after.closure_deg, kMaxClosureDeg);
  EXPECT_LE(o.after.last_deg, kMaxClosureDeg);
  EXPECT_LE(o.after.last_m, kMaxClosureM);
}

// ---------------------------------------------------------------- both plugins

class LoopOptimizers : public ::testing::TestWithParam<std::string> {
 protected:
  LoopSolution run(const std::vector<PointCloud>& clouds, const LoopGraph& graph) {
    PluginHost host(configOf(GetParam()));
    return host.get<LoopOptimizer>().optimize(clouds, graph);
  }
  void expectSane(const LoopSolution& s, std::size_t frames) {
    ASSERT_EQ(s.poses.size(), frames);
    EXPECT_TRUE(allFiniteRigid(s.poses));
    EXPECT_TRUE(s.converged);
    EXPECT_TRUE(std::isfinite(s.initial_error));
    EXPECT_TRUE(std::isfinite(s.final_error));
  }
};

TEST_P(LoopOptimizers, TheSameInputGivesTheSameBits) {
  const TruthLoop loop = syntheticRing();
  const LoopSolution first = run(loop.clouds, loop.graph);
  const LoopSolution second = run(loop.clouds, loop.graph);
  ASSERT_EQ(first.poses.size(), second.poses.size());
  for (std::size_t i = 0; i < first.poses.size(); ++i)
    EXPECT_EQ(first.poses[i].matrix(), second.poses[i].matrix()) << "frame " << i;
  EXPECT_EQ(first.iterations, second.iterations);
  EXPECT_EQ(first.final_error, second.final_error);
}

TEST_P(LoopOptimizers, OneFrameKeepsItsPose) {
  const TruthLoop loop = syntheticRing();
  LoopGraph graph;
  graph.initial_poses = {turnAboutZ(0.3, {0.01, 0.02, 0})};
  const LoopSolution s = run({loop.clouds.front()}, graph);
  expectSane(s, 1);
  EXPECT_TRUE(s.poses.front().isApprox(graph.initial_poses.front(), 1e-12));
  EXPECT_EQ(s.final_error, 0.0);
}

TEST_P(LoopOptimizers, FramesWithoutEdgesKeepTheirPoses) {
  TruthLoop loop = syntheticRing();
  loop.graph.edges.clear();
  const LoopSolution s = run(loop.clouds, loop.graph);
  expectSane(s, loop.clouds.size());
  for (std::size_t i = 0; i < s.poses.size(); ++i)
    EXPECT_TRUE(s.poses[i].isApprox(loop.graph.initial_poses[i], 1e-9)) << "frame " << i;
}

// All initial poses equal (no odometry at all): the edges alone place the frames.
TEST_P(LoopOptimizers, IdenticalInitialPosesStillGiveTheLoop) {
  TruthLoop loop = syntheticRing();
  loop.graph.initial_poses.assign(loop.clouds.size(), Pose3::Identity());
  const LoopSolution s = run(loop.clouds, loop.graph);
  expectSane(s, loop.clouds.size());
  const LoopErrors e = errorsOf(loop, s.poses);
  std::cout << GetParam() << " from identical initial poses: " << e << "\n";
  EXPECT_LE(e.worst_deg, kMaxClosureDeg);
  EXPECT_LE(e.worst_m, kMaxClosureM);
}

// NaN points (some of them matched), a cloud of NaN only, an empty cloud, a
// non-rigid and a NaN initial pose, a NaN edge transform: finite rigid poses.
TEST_P(LoopOptimizers, NonFiniteAndEmptyInputsGiveFiniteRigidPoses) {
  TruthLoop loop = syntheticRing(6);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (auto& cloud : loop.clouds)
    for (std::size_t k = 0; k < cloud.size(); k += 7) cloud.xyz[k] = Eigen::Vector3f(nan, 0, nan);
  for (auto& p : loop.clouds[1].xyz) p = Eigen::Vector3f::Constant(nan);
  loop.clouds[3] = PointCloud{};
  for (auto& edge : loop.graph.edges)
    if (edge.from == 3 || edge.to == 3) edge.correspondences.clear();
  loop.graph.initial_poses[2].linear() *= 1.01;
  loop.graph.initial_poses[4].matrix()(0, 3) = std::nan("");
  loop.graph.edges[4].T_from_to.matrix()(1, 1) = std::nan("");
  loop.graph.edges[4].correspondences.clear();
  const LoopSolution s = run(loop.clouds, loop.graph);
  expectSane(s, loop.clouds.size());
}

// Empty clouds and no correspondences: mates come from the edge transforms.
TEST_P(LoopOptimizers, EmptyCloudsFollowTheEdgeTransforms) {
  LoopGraph graph;
  const int n = 5;
  for (int i = 0; i < n; ++i) graph.initial_poses.push_back(turnAboutZ(i * 72.0 * kDeg, {0.01 * i, 0, 0}));
  for (int i = 0; i < n; ++i) {
    const int j = (i + 1) % n;
    graph.edges.push_back({i, j, graph.initial_poses[std::size_t(i)].inverse() * graph.initial_poses[std::size_t(j)],
                           Matrix6d::Identity(), {}});
  }
  const LoopSolution s = run(std::vector<PointCloud>(std::size_t(n)), graph);
  expectSane(s, std::size_t(n));
  for (int i = 0; i < n; ++i) EXPECT_TRUE(s.poses[std::size_t(i)].isApprox(graph.initial_poses[std::size_t(i)], 1e-6));
  EXPECT_LT(s.final_error, 1e-9);
}

TEST_P(LoopOptimizers, ACorrespondenceOutsideItsCloudIsRefusedByName) {
  TruthLoop loop = syntheticRing(4);
  loop.graph.edges[1].correspondences.push_back({std::int32_t(loop.clouds[2].size()), 0, 1.0f});
  try {
    run(loop.clouds, loop.graph);
    FAIL() << "expected InvalidInputError";
  } catch (const InvalidInputError& error) {
    const std::string message = error.what();
    EXPECT_NE(message.find("edge 1 (1 -> 2)"), std::string::npos) << message;
    EXPECT_NE(message.find("source must index cloud `to`"), std::string::npos) << message;
  }
}

INSTANTIATE_TEST_SUITE_P(Both, LoopOptimizers, ::testing::Values("virtual_mate", "pose_graph"),
                         [](const auto& info) { return info.param; });

// ---------------------------------------------------------------- simulated loop

class SimulatedLoopClosure : public ::testing::TestWithParam<std::string> {};

TEST_P(SimulatedLoopClosure, TheMilkBoxPushedRoundClosesItsLoop) {
  const SimulatedLoop& s = simulatedLoop();
  std::cout << "simulated loop: " << s.loop.clouds.size() << " frames (" << s.seconds << " s to simulate), turned "
            << s.turned_deg << " deg, " << s.loop.clouds.front().size() << " points in frame 0\n";
  const Outcome o = optimise(configOf(GetParam()), s.loop, GetParam() + ", simulated loop");
  // The mates agree with the noisy edges here (as with edge_transform mates on
  // the synthetic ring): virtual_mate closes the loop but tilts mid-loop frames
  // by up to ~2.2 deg, because every mate lies on the camera-facing sides.
  expectClosedLoop(o, GetParam() == "virtual_mate" ? NearTruth{3.0, 0.008} : NearTruth{});
}

// The method's Fig. 6: per point of the merged loop, the mean distance to its
// K = 100 nearest neighbours. Misregistered frames leave doubled surfaces a
// few millimetres apart, so neighbourhoods spread; a closed loop puts every
// frame's points back on one surface and the histogram moves to smaller values.
// Measured on the merged points, not on a voxel-fused model: fusion keeps one
// point per voxel, so a thickened shell fuses into more voxels per area and
// the figure moves the other way (5.24 mm before, 5.49 after, 5.55 at truth
// for 2 mm voxels on this loop).
TEST_P(SimulatedLoopClosure, TheMeanDistanceHistogramMovesToSmallerValues) {
  const SimulatedLoop& s = simulatedLoop();
  const Outcome o = optimise(configOf(GetParam()), s.loop, GetParam() + ", simulated loop (histogram)");
  const auto merged = [&](const std::vector<Pose3>& poses) {
    PointCloud all;
    for (std::size_t i = 0; i < poses.size(); ++i)
      for (std::size_t k = i % 4; k < s.loop.clouds[i].size(); k += 4)  // a quarter of each frame, for speed
        all.xyz.push_back((poses[i] * s.loop.clouds[i].xyz[k].cast<double>()).cast<float>());
    return all;
  };
  const auto meanDistanceHistogram = [&](const PointCloud& cloud) {
    return perception::histogram(perception::computeQuality(cloud, 100, 0.003).mean_knn_distance, 0.0, 0.02, 40);
  };
  const perception::Histogram before = meanDistanceHistogram(merged(s.loop.graph.initial_poses));
  const perception::Histogram after = meanDistanceHistogram(merged(o.solution.poses));
  const perception::Histogram truth = meanDistanceHistogram(merged(s.loop.truth));
  std::cout << GetParam() << ": mean of the K = 100 mean distances " << before.mean() * 1e3 << " mm before, "
            << after.mean() * 1e3 << " mm after, " << truth.mean() * 1e3 << " mm at the true poses\n";
  EXPECT_LT(after.mean(), before.mean());
  // Most of the way from the drifted chain to the truth.
  EXPECT_LT(after.mean() - truth.mean(), 0.5 * (before.mean() - truth.mean()));
}

INSTANTIATE_TEST_SUITE_P(Both, SimulatedLoopClosure, ::testing::Values("virtual_mate", "pose_graph"),
                         [](const auto& info) { return info.param; });

// With the colour point-to-plane ICP of this build (when it is there), the
// edges come from real registrations started at the perturbed poses. Its
// accuracy is that plugin's business: here the optimisers must only not make
// the closure worse and stay finite.
TEST(SimulatedLoopWithIcp, OptimisersDoNotWorsenTheClosureOfIcpEdges) {
  const std::string icp = "icp_color_point_to_plane";
  if (!PluginHost::available(icp)) GTEST_SKIP() << icp << " is not in this build";
  const SimulatedLoop& s = simulatedLoop();
  TruthLoop loop;
  loop.clouds = s.loop.clouds;
  loop.truth = s.loop.truth;
  PluginHost registration_host("registration: {plugin: " + icp + "}\n");
  Registration& registration = registration_host.get<Registration>();
  const int n = int(loop.clouds.size());
  for (const auto& noisy : s.loop.graph.edges) {
    if (!(noisy.to == noisy.from + 1 || (noisy.from == n - 1 && noisy.to == 0))) continue;
    const RegistrationResult r = registration.align(loop.clouds[std::size_t(noisy.to)], loop.clouds[std::size_t(noisy.from)],
                                                    noisy.T_from_to);
    if (noisy.from == n - 1) loop.closure = loop.graph.edges.size();
    loop.graph.edges.push_back({noisy.from, noisy.to, r.T_target_source, r.information, r.correspondences});
  }
  loop.graph.initial_poses = {Pose3::Identity()};
  for (int i = 0; i + 1 < n; ++i)
    loop.graph.initial_poses.push_back(loop.graph.initial_poses.back() * loop.graph.edges[std::size_t(i)].T_from_to);
  for (const std::string plugin : {"virtual_mate", "pose_graph"}) {
    const Outcome o = optimise(configOf(plugin), loop, plugin + ", simulated loop, ICP edges");
    EXPECT_TRUE(allFiniteRigid(o.solution.poses));
    EXPECT_LE(o.after.closure_m, o.before.closure_m + 1e-4);
    EXPECT_LE(o.after.closure_deg, o.before.closure_deg + 0.05);
  }
}

}  // namespace
}  // namespace aom::test
