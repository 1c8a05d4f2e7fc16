#include "wam_kinematics.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>

#include <kdl/chain.hpp>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainiksolverpos_lma.hpp>
#include <kdl/frames.hpp>
#include <kdl/jntarray.hpp>

namespace aom::sim {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kTwoPi = 2.0 * kPi;
constexpr int kJoints = 7;

// One row of a standard (Denavit-Hartenberg 1955 / Spong) DH table:
// T_{i-1,i} = Rz(theta_i) * Tz(d_i) * Tx(a_i) * Rx(alpha_i), theta_i = q_i.
struct DhRow {
  double a;      // metres
  double alpha;  // radians
  double d;      // metres
};

// Barrett WAM 7-DoF, from Barrett Technology, "WAM Arm User's Manual",
// document D1001 version AH.00 (2008), section 9.2, p. 64, Table 5 "7-DOF WAM
// frame parameters" (Spong's DH variant, units m and rad).
// Cross-checked against libbarrett's config/wam7w.conf (BarrettTechnology/
// libbarrett) and DQ Robotics' robot_dh/WAM.h: same a, alpha and d except
// that both give d7 = 0.0609 m; libbarrett also writes alpha7 = -pi/2 and
// undoes it with a +pi/2 "toolplate" twist, so the flange frame is the same.
// We keep the manual's rounded d7 = 0.06 m (0.9 mm less reach, far below
// anything the planner resolves).
constexpr std::array<DhRow, kJoints> kWamDh = {{
    {0.0, -kPi / 2, 0.0},     // J1 base yaw
    {0.0, kPi / 2, 0.0},      // J2 shoulder pitch
    {0.045, -kPi / 2, 0.55},  // J3 shoulder yaw (upper arm, 0.55 m)
    {-0.045, kPi / 2, 0.0},   // J4 elbow
    {0.0, -kPi / 2, 0.3},     // J5 wrist yaw (forearm, 0.3 m)
    {0.0, kPi / 2, 0.0},      // J6 wrist pitch
    {0.0, 0.0, 0.06},         // J7 palm yaw, ends at the wrist flange
}};

// Mechanical joint stops, same manual, p. 65, Table 6 "Joint Limits" (rad).
constexpr std::array<double, kJoints> kLower = {-2.6, -2.0, -2.8, -0.9, -4.76, -1.6, -3.0};
constexpr std::array<double, kJoints> kUpper = {2.6, 2.0, 2.8, 3.1, 1.24, 1.6, 3.0};

// Path-cost weights: a radian at the shoulder swings the whole arm (and the
// object in the hand) through a large arc and moves the heaviest links, a
// radian at the palm only spins the hand, so proximal joints cost more.
constexpr std::array<double, kJoints> kPathWeights = {2.0, 2.0, 1.5, 1.5, 1.0, 1.0, 0.5};

// Acceptance tolerances promised by the header.
constexpr double kPositionTolerance = 1e-3;  // m
constexpr double kAngleTolerance = 0.01;     // rad

// LMA settings. The task-space weights make 1 rad of orientation error count
// like 0.1 m, roughly the hand's size, so neither part dominates; the solver
// stops at a weighted error of 1e-6, far inside the tolerances above.
constexpr double kLmaEps = 1e-6;
constexpr int kLmaMaxIterations = 300;
constexpr int kClampRetries = 3;      // re-solves from a limit-clamped solution
constexpr double kClampMargin = 0.1;  // rad inside the stops, so the re-solve has room
constexpr int kHaltonSeeds = 24;      // fixed restart seeds after `seed` and home()

// ChainIkSolverPos_LMA was chosen over ChainIkSolverPos_NR_JL: NR_JL clamps
// every Newton step at the limits and then often stalls against a stop.
// One attempt from home() to FK poses of random in-limit joint vectors: NR_JL
// (pinv velocity solver, 500 iterations) converges for fewer of them and is
// far slower per call; LMA converges for all, some of them outside the limits.
// So LMA does the search, and solutions outside the limits are wrapped by
// 2*pi, then clamped and re-solved; the self-motion of the redundant arm
// usually absorbs the clamp. A pose that passes the reach pre-check but has no
// solution costs every restart. Figures in docs/performance.md ("WAM IK");
// the round-trip test prints its own timing.

JointVector lowerVector() { return Eigen::Map<const JointVector>(kLower.data()); }
JointVector upperVector() { return Eigen::Map<const JointVector>(kUpper.data()); }

bool withinLimits(const JointVector& q) {
  return (q.array() >= lowerVector().array()).all() && (q.array() <= upperVector().array()).all();
}

JointVector clampToLimits(const JointVector& q, double margin = 0.0) {
  const JointVector m = JointVector::Constant(margin);
  return q.cwiseMax(lowerVector() + m).cwiseMin(upperVector() - m);
}

// Revolute joints repeat every 2*pi: move an out-of-range angle onto the
// equivalent one inside the range, or, if it falls in the gap of a joint with
// less than 2*pi of travel, onto the equivalent nearest to the range.
double wrapJoint(double q, double lower, double upper) {
  if (q >= lower && q <= upper) return q;  // untouched, so exact seeds stay exact
  double wrapped = lower + std::fmod(q - lower, kTwoPi);
  if (wrapped < lower) wrapped += kTwoPi;
  if (wrapped > upper && wrapped - upper > lower + kTwoPi - wrapped) wrapped -= kTwoPi;
  return wrapped;
}

JointVector wrapIntoLimits(const JointVector& q) {
  JointVector out;
  for (int j = 0; j < kJoints; ++j) out[j] = wrapJoint(q[j], kLower[j], kUpper[j]);
  return out;
}

KDL::Frame toKdl(const Pose3& pose) {
  const Eigen::Matrix3d& R = pose.linear();
  return KDL::Frame(
      KDL::Rotation(R(0, 0), R(0, 1), R(0, 2), R(1, 0), R(1, 1), R(1, 2), R(2, 0), R(2, 1),
                    R(2, 2)),
      KDL::Vector(pose.translation().x(), pose.translation().y(), pose.translation().z()));
}

Pose3 toEigen(const KDL::Frame& frame) {
  Pose3 pose = Pose3::Identity();
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) pose.linear()(r, c) = frame.M(r, c);
    pose.translation()[r] = frame.p(r);
  }
  return pose;
}

KDL::JntArray toJnt(const JointVector& q) {
  KDL::JntArray out(kJoints);
  out.data = q;
  return out;
}

// The arm from DH frame 0 (the shoulder, where J1 and J2 axes meet) to the
// tool point: one revolute segment per DH row, then a fixed tool offset.
KDL::Chain buildChain(double tool_length) {
  KDL::Chain chain;
  for (const DhRow& row : kWamDh) {
    // Segment pose = Rz(q) * DH(a, alpha, d, 0) = Rz(q) Tz(d) Tx(a) Rx(alpha).
    chain.addSegment(
        KDL::Segment(KDL::Joint(KDL::Joint::RotZ), KDL::Frame::DH(row.a, row.alpha, row.d, 0.0)));
  }
  chain.addSegment(
      KDL::Segment(KDL::Joint(KDL::Joint::None), KDL::Frame(KDL::Vector(0.0, 0.0, tool_length))));
  return chain;
}

Pose3 chainForward(const KDL::Chain& chain, const JointVector& q) {
  KDL::ChainFkSolverPos_recursive fk(chain);
  KDL::Frame frame;
  fk.JntToCart(toJnt(q), frame);
  return toEigen(frame);
}

double rotationAngle(const Eigen::Matrix3d& R) { return Eigen::AngleAxisd(R).angle(); }

bool poseMatches(const Pose3& a, const Pose3& b) {
  return (a.translation() - b.translation()).norm() < kPositionTolerance &&
         rotationAngle(a.linear().transpose() * b.linear()) < kAngleTolerance;
}

// Radical inverse of k in base b: the k-th Halton coordinate in [0, 1).
double radicalInverse(int k, int base) {
  double result = 0.0, scale = 1.0 / base;
  for (; k > 0; k /= base, scale /= base) result += (k % base) * scale;
  return result;
}

// Fixed restart seeds spread evenly over the central 80 % of the joint box
// (a Halton sequence, no randomness), so a restart explores other arm
// postures while staying clear of the stops.
std::vector<JointVector> makeHaltonSeeds() {
  constexpr std::array<int, kJoints> kPrimes = {2, 3, 5, 7, 11, 13, 17};
  std::vector<JointVector> seeds;
  for (int k = 1; k <= kHaltonSeeds; ++k) {
    JointVector q;
    for (int j = 0; j < kJoints; ++j) {
      const double mid = 0.5 * (kLower[j] + kUpper[j]), half = 0.5 * (kUpper[j] - kLower[j]);
      q[j] = mid + 0.8 * half * (2.0 * radicalInverse(k, kPrimes[j]) - 1.0);
    }
    seeds.push_back(q);
  }
  return seeds;
}

// Shoulder-to-wrist distance for elbow angle q4. The wrist centre (frame 5
// origin, where J5..J7 meet) seen from the shoulder depends on q4 only, since
// J1..J3 rotate the arm about axes through the shoulder.
double wristDistance(double q4) {
  KDL::Chain upper;
  for (int i = 0; i < 5; ++i) {
    upper.addSegment(KDL::Segment(KDL::Joint(KDL::Joint::RotZ),
                                  KDL::Frame::DH(kWamDh[i].a, kWamDh[i].alpha, kWamDh[i].d, 0.0)));
  }
  KDL::JntArray q(5);
  q(3) = q4;
  KDL::Frame wrist;
  KDL::ChainFkSolverPos_recursive(upper).JntToCart(q, wrist);
  return wrist.p.Norm();
}

struct DistanceRange {
  double min, max;
};

// Range of the shoulder-wrist distance over the elbow's travel, sampled
// finely (the function is smooth; 2 mm of slack covers the sampling).
DistanceRange makeWristDistanceRange() {
  constexpr int kSamples = 2000;
  constexpr double kSlack = 2e-3;
  DistanceRange range{1e9, 0.0};
  for (int i = 0; i <= kSamples; ++i) {
    const double d = wristDistance(kLower[3] + (kUpper[3] - kLower[3]) * i / kSamples);
    range.min = std::min(range.min, d);
    range.max = std::max(range.max, d);
  }
  return {range.min - kSlack, range.max + kSlack};
}

// Both depend on the arm alone, not on the base or the tool: computed once.
const std::vector<JointVector>& restartSeeds() {
  static const std::vector<JointVector> seeds = makeHaltonSeeds();
  return seeds;
}

const DistanceRange& wristDistanceRange() {
  static const DistanceRange range = makeWristDistanceRange();
  return range;
}

}  // namespace

struct WamKinematics::Impl {
  Pose3 T_W_base;
  Pose3 T_base_W;
  double flange_to_tool;  // d7 + tool_length: wrist centre to tool point
  KDL::Chain chain;

  // A necessary condition for reachability, exact for this arm: the wrist
  // centre must be at a distance from the shoulder that the elbow can make.
  // It saves the full set of restarts on hopeless poses.
  bool wristInRange(const Pose3& T_base_tool) const {
    const Eigen::Vector3d wrist =
        T_base_tool.translation() - flange_to_tool * T_base_tool.linear().col(2);
    const DistanceRange& range = wristDistanceRange();
    return wrist.norm() >= range.min && wrist.norm() <= range.max;
  }

  // LMA from `start`, then wrap; if still outside the limits, clamp and
  // re-solve a few times. nullopt when this start does not lead to a
  // within-limits solution.
  std::optional<JointVector> solveFrom(KDL::ChainIkSolverPos_LMA& solver, const Pose3& goal,
                                       const JointVector& start) const {
    const KDL::Frame goal_kdl = toKdl(goal);
    JointVector q = clampToLimits(start);
    for (int pass = 0; pass <= kClampRetries; ++pass) {
      KDL::JntArray out(kJoints);
      solver.CartToJnt(toJnt(q), goal_kdl, out);
      const JointVector solution = wrapIntoLimits(out.data);
      if (!poseMatches(chainForward(chain, solution), goal)) return std::nullopt;
      if (withinLimits(solution)) return solution;
      q = clampToLimits(solution, kClampMargin);
    }
    return std::nullopt;
  }
};

WamKinematics::WamKinematics(const Pose3& T_W_base, double tool_length)
    : impl_(std::make_unique<Impl>()) {
  if (!isRigid(T_W_base)) {
    throw std::invalid_argument("WamKinematics: T_W_base is not a rigid transform");
  }
  if (!std::isfinite(tool_length) || tool_length < 0.0) {
    throw std::invalid_argument("WamKinematics: tool_length must be finite and >= 0");
  }
  impl_->T_W_base = T_W_base;
  impl_->T_base_W = T_W_base.inverse();
  impl_->flange_to_tool = kWamDh[6].d + tool_length;
  impl_->chain = buildChain(tool_length);
}

WamKinematics::~WamKinematics() = default;
WamKinematics::WamKinematics(WamKinematics&&) noexcept = default;
WamKinematics& WamKinematics::operator=(WamKinematics&&) noexcept = default;

Pose3 WamKinematics::forward(const JointVector& q) const {
  return impl_->T_W_base * chainForward(impl_->chain, q);
}

std::optional<JointVector> WamKinematics::inverse(const Pose3& T_W_tool,
                                                  const JointVector& seed) const {
  const Pose3 goal = impl_->T_base_W * T_W_tool;
  if (!impl_->wristInRange(goal)) return std::nullopt;
  // A solver per call keeps inverse() const and safe to call from several
  // threads; constructing it costs a few microseconds.
  const Eigen::Matrix<double, 6, 1> task_weights =
      (Eigen::Matrix<double, 6, 1>() << 1.0, 1.0, 1.0, 0.1, 0.1, 0.1).finished();
  KDL::ChainIkSolverPos_LMA solver(impl_->chain, task_weights, kLmaEps, kLmaMaxIterations);
  if (auto q = impl_->solveFrom(solver, goal, seed)) return q;
  if (auto q = impl_->solveFrom(solver, goal, home())) return q;
  for (const JointVector& start : restartSeeds()) {
    if (auto q = impl_->solveFrom(solver, goal, start)) return q;
  }
  return std::nullopt;
}

// Cost counts the moves between consecutive waypoints only (not from `start`,
// which just seeds the first solve): a caller who wants the approach priced
// puts the current tool pose first. On failure `solution` and `cost` cover
// the waypoints solved before the failing one.
WamKinematics::PathResult WamKinematics::path(const std::vector<Pose3>& waypoints_W,
                                              const JointVector& start) const {
  const JointVector weights = Eigen::Map<const JointVector>(kPathWeights.data());
  PathResult result;
  JointVector previous = start;
  for (std::size_t i = 0; i < waypoints_W.size(); ++i) {
    const std::optional<JointVector> q = inverse(waypoints_W[i], previous);
    if (!q) {
      result.failed_waypoint = static_cast<int>(i);
      return result;
    }
    if (i > 0) result.cost += weights.cwiseProduct(*q - previous).norm();
    result.solution.push_back(*q);
    previous = *q;
  }
  result.reachable = true;
  return result;
}

JointVector WamKinematics::lowerLimits() { return lowerVector(); }
JointVector WamKinematics::upperLimits() { return upperVector(); }

// Shoulder pitched forward 0.6 rad, elbow bent 1.9 rad, and the wrist pitch
// chosen so that the three pitch joints (J2, J4, J6 all turn about the same
// axis when J1 = J3 = J5 = 0) sum to pi: the tool z axis then points straight
// down. The wrist centre is then 0.56 m in front of and 0.22 m above the
// shoulder, the tool point 0.06 m + tool_length below it, and the arm is
// clear of the singularities at J2 = 0 (J1 || J3) and J6 = 0 (J5 || J7).
JointVector WamKinematics::home() {
  constexpr double q2 = 0.6, q4 = 1.9;
  JointVector q;
  q << 0.0, q2, 0.0, q4, 0.0, kPi - q2 - q4, 0.0;
  return q;
}

}  // namespace aom::sim
