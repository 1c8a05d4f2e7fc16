// Barrett WAM kinematics against answers derived by hand from the DH table,
// FK/IK round trips, joint limits, base placement, path cost and how much of
// the table the arm can reach with the tool pointing down.
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <random>

#include <gtest/gtest.h>

#include <wam_kinematics.hpp>

namespace aom::sim {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kToolLength = 0.1;  // flange to the fingertip point of a parallel-jaw gripper
constexpr double kD7 = 0.06;         // DH d7: wrist centre to flange

double rotationError(const Pose3& a, const Pose3& b) {
  return Eigen::AngleAxisd(a.linear().transpose() * b.linear()).angle();
}

// The header's promise: tool pose within 1 mm and 0.01 rad, joints within limits.
void expectValidSolution(const WamKinematics& arm, const JointVector& q, const Pose3& target) {
  const Pose3 reached = arm.forward(q);
  EXPECT_LT((reached.translation() - target.translation()).norm(), 1e-3);
  EXPECT_LT(rotationError(reached, target), 0.01);
  EXPECT_TRUE((q.array() >= WamKinematics::lowerLimits().array()).all()) << q.transpose();
  EXPECT_TRUE((q.array() <= WamKinematics::upperLimits().array()).all()) << q.transpose();
}

// Deterministic joint vectors inside the limits. mt19937's output sequence is
// fixed by the standard (unlike the distributions), so this is portable.
std::vector<JointVector> sampleJointVectors(int count, std::uint32_t seed) {
  std::mt19937 gen(seed);
  const JointVector lo = WamKinematics::lowerLimits(), hi = WamKinematics::upperLimits();
  std::vector<JointVector> out;
  for (int i = 0; i < count; ++i) {
    JointVector q;
    for (int j = 0; j < 7; ++j) q[j] = lo[j] + (hi[j] - lo[j]) * (gen() / 4294967296.0);
    out.push_back(q);
  }
  return out;
}

// Wrist centre (where J5..J7 meet) of a tool pose given in the base frame.
Eigen::Vector3d wristCentre(const Pose3& T_base_tool) {
  return T_base_tool.translation() - (kD7 + kToolLength) * T_base_tool.linear().col(2);
}

TEST(WamKinematics, ForwardAtZeroIsTheStraightArmFromTheDhTable) {
  // Standard DH, A_i = Rz(q_i) Tz(d_i) Tx(a_i) Rx(alpha_i), all q_i = 0:
  //   A1 A2 = Rx(-pi/2) Rx(pi/2) = I, no translation (shoulder offsets 0).
  //   A3 = Tz(0.55) Tx(0.045) Rx(-pi/2): frame 3 at (0.045, 0, 0.55), R = Rx(-pi/2).
  //   A4 = Tx(-0.045) Rx(pi/2): Rx(-pi/2) keeps x, so frame 4 at (0, 0, 0.55), R = I.
  //   A5 = Tz(0.3) Rx(-pi/2): frame 5 at (0, 0, 0.85); A6 = Rx(pi/2): R = I.
  //   A7 = Tz(0.06): flange at (0, 0, 0.91); the tool adds L along z.
  // So the arm points straight up: tool at (0, 0, 0.91 + L) with R = I.
  const WamKinematics arm(Pose3::Identity(), kToolLength);
  const Pose3 tool = arm.forward(JointVector::Zero());
  EXPECT_LT((tool.translation() - Eigen::Vector3d(0, 0, 0.91 + kToolLength)).norm(), 1e-12);
  EXPECT_LT((tool.linear() - Eigen::Matrix3d::Identity()).norm(), 1e-12);
}

TEST(WamKinematics, ForwardWithTheElbowAtNinetyDegreesMatchesTheHandDerivation) {
  // q4 = pi/2, others 0. J2, J4 and J6 all turn about the base y axis here,
  // so the pitch joints add: the forearm and tool point along +x. Elbow frame
  // 3 at (0.045, 0, 0.55); the forearm adds Ry(pi/2) (-0.045, 0, 0.3) =
  // (0.3, 0, 0.045): wrist at (0.345, 0, 0.595); flange and tool lie a
  // further 0.06 + L along +x.
  const WamKinematics arm(Pose3::Identity(), kToolLength);
  JointVector q = JointVector::Zero();
  q[3] = kPi / 2;
  const Pose3 tool = arm.forward(q);
  EXPECT_LT((tool.translation() - Eigen::Vector3d(0.405 + kToolLength, 0, 0.595)).norm(), 1e-12);
  EXPECT_LT((tool.linear().col(2) - Eigen::Vector3d::UnitX()).norm(), 1e-12);
}

TEST(WamKinematics, HomeIsInsideTheLimitsWithTheElbowBentAndTheToolDown) {
  const JointVector home = WamKinematics::home();
  EXPECT_TRUE((home.array() > WamKinematics::lowerLimits().array()).all());
  EXPECT_TRUE((home.array() < WamKinematics::upperLimits().array()).all());
  EXPECT_GT(std::abs(home[3]), 1.0) << "elbow should be clearly bent";
  const WamKinematics arm(Pose3::Identity(), kToolLength);
  EXPECT_LT((arm.forward(home).linear().col(2) + Eigen::Vector3d::UnitZ()).norm(), 1e-9);
}

TEST(WamKinematics, LimitsAreTheManualsJointStops) {
  JointVector lo, hi;
  lo << -2.6, -2.0, -2.8, -0.9, -4.76, -1.6, -3.0;
  hi << 2.6, 2.0, 2.8, 3.1, 1.24, 1.6, 3.0;
  EXPECT_EQ(WamKinematics::lowerLimits(), lo);
  EXPECT_EQ(WamKinematics::upperLimits(), hi);
}

TEST(WamKinematics, InverseRecoversForwardPosesFromHomeAndFromPerturbedSeeds) {
  const WamKinematics arm(Pose3::Identity(), kToolLength);
  const auto samples = sampleJointVectors(25, 20240611u);
  double total_ms = 0.0, worst_ms = 0.0;
  int calls = 0;
  for (const JointVector& q_true : samples) {
    const Pose3 target = arm.forward(q_true);
    const JointVector perturbed = q_true + 0.3 * JointVector::Ones();
    for (const JointVector& seed : {WamKinematics::home(), perturbed}) {
      const auto start = std::chrono::steady_clock::now();
      const std::optional<JointVector> q = arm.inverse(target, seed);
      const double ms =
          std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
              .count();
      total_ms += ms;
      worst_ms = std::max(worst_ms, ms);
      ++calls;
      ASSERT_TRUE(q.has_value()) << "no IK for q = " << q_true.transpose();
      expectValidSolution(arm, *q, target);
    }
  }
  std::printf("[ IK timing ] %d calls, mean %.3f ms, worst %.3f ms\n", calls, total_ms / calls,
              worst_ms);
}

TEST(WamKinematics, InverseIsDeterministic) {
  const WamKinematics arm(Pose3::Identity(), kToolLength);
  for (const JointVector& q_true : sampleJointVectors(5, 7u)) {
    const Pose3 target = arm.forward(q_true);
    const auto a = arm.inverse(target, WamKinematics::home());
    const auto b = arm.inverse(target, WamKinematics::home());
    ASSERT_TRUE(a && b);
    EXPECT_EQ(*a, *b);
  }
}

TEST(WamKinematics, PoseTwoMetresAwayIsUnreachable) {
  const WamKinematics arm(Pose3::Identity(), kToolLength);
  Pose3 far = Pose3::Identity();
  far.translation() = Eigen::Vector3d(2.0, 0.0, 0.3);
  EXPECT_FALSE(arm.inverse(far, WamKinematics::home()).has_value());
}

TEST(WamKinematics, PoseNeedingTheElbowBeyondItsStopIsNotSolvedOutsideTheLimits) {
  // The shoulder-to-wrist distance depends on the elbow q4 alone (J1..J3 turn
  // about axes through the shoulder, J5..J7 about the wrist centre). Folding
  // the elbow past its 3.1 rad stop brings the wrist closer to the shoulder
  // than any allowed q4 can, so this pose exists only beyond the limit.
  const WamKinematics arm(Pose3::Identity(), kToolLength);
  JointVector q_bad;
  q_bad << 0.3, 0.4, 0.2, 3.4, 0.5, 0.6, 0.7;
  ASSERT_GT(q_bad[3], WamKinematics::upperLimits()[3]);
  const Pose3 target = arm.forward(q_bad);

  double closest_allowed = 1e9;
  const double lo = WamKinematics::lowerLimits()[3], hi = WamKinematics::upperLimits()[3];
  for (int i = 0; i <= 1000; ++i) {
    JointVector q = JointVector::Zero();
    q[3] = lo + (hi - lo) * i / 1000.0;
    closest_allowed = std::min(closest_allowed, wristCentre(arm.forward(q)).norm());
  }
  ASSERT_LT(wristCentre(target).norm(), closest_allowed - 0.01);

  const auto q = arm.inverse(target, q_bad);
  if (q) {
    expectValidSolution(arm, *q, target);  // any answer must still honour the contract
    ADD_FAILURE() << "the pose should be out of reach within the limits, got " << q->transpose();
  }
}

TEST(WamKinematics, PoseWhoseSeedViolatesALimitIsSolvedInsideTheLimits) {
  // J1 = 2.9 is past its 2.6 stop, but the shoulder is a Z-Y-Z wrist of its
  // own: (q1, q2, q3) and (q1 - pi, -q2, q3 + pi) give the same frame, and
  // (-0.24, -0.7, 2.64) is inside the limits. Seeded with the violating
  // configuration itself, the solver must not return it but find another.
  const WamKinematics arm(Pose3::Identity(), kToolLength);
  JointVector q_out;
  q_out << 2.9, 0.7, -0.5, 1.5, 0.3, 0.8, 0.4;
  JointVector q_flipped = q_out;
  q_flipped.head<3>() << q_out[0] - kPi, -q_out[1], q_out[2] + kPi;
  const Pose3 target = arm.forward(q_out);
  ASSERT_LT((arm.forward(q_flipped).matrix() - target.matrix()).norm(), 1e-9);

  const auto q = arm.inverse(target, q_out);
  ASSERT_TRUE(q.has_value());
  expectValidSolution(arm, *q, target);
}

TEST(WamKinematics, BasePoseMovesForwardKinematicsByExactlyThatTransform) {
  Pose3 T_W_base = Pose3::Identity();
  T_W_base.translate(Eigen::Vector3d(0.3, -0.5, 0.1));
  T_W_base.rotate(Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()));
  const WamKinematics at_origin(Pose3::Identity(), kToolLength);
  const WamKinematics moved(T_W_base, kToolLength);
  for (const JointVector& q : sampleJointVectors(10, 99u)) {
    EXPECT_LT((moved.forward(q).matrix() - (T_W_base * at_origin.forward(q)).matrix()).norm(),
              1e-12);
  }
  // And IK works in the table frame: the moved arm reaches its own FK poses.
  const JointVector q_true = sampleJointVectors(1, 5u).front();
  const auto q = moved.inverse(moved.forward(q_true), WamKinematics::home());
  ASSERT_TRUE(q.has_value());
  expectValidSolution(moved, *q, moved.forward(q_true));
}

TEST(WamKinematics, ConstructorRejectsInvalidInput) {
  EXPECT_THROW(WamKinematics(Pose3::Identity(), -0.1), std::invalid_argument);
  Pose3 sheared = Pose3::Identity();
  sheared.linear()(0, 1) = 0.5;
  EXPECT_THROW(WamKinematics(sheared, kToolLength), std::invalid_argument);
}

// Waypoints near home, each a small joint-space move away from the last.
std::vector<Pose3> waypointsNearHome(const WamKinematics& arm) {
  std::vector<Pose3> out;
  for (double step : {0.0, 0.1, 0.2}) {
    JointVector q = WamKinematics::home();
    q[0] += step;
    q[3] -= step;
    q[6] += 2 * step;
    out.push_back(arm.forward(q));
  }
  return out;
}

TEST(WamKinematics, PathCostIsZeroForIdenticalWaypoints) {
  const WamKinematics arm(Pose3::Identity(), kToolLength);
  const Pose3 pose = arm.forward(WamKinematics::home());
  const JointVector start = WamKinematics::home() + 0.05 * JointVector::Ones();
  const auto result = arm.path({pose, pose, pose}, start);
  ASSERT_TRUE(result.reachable);
  EXPECT_EQ(result.failed_waypoint, -1);
  ASSERT_EQ(result.solution.size(), 3u);
  EXPECT_DOUBLE_EQ(result.cost, 0.0);
}

TEST(WamKinematics, PathCostIsThePositiveWeightedJointDistance) {
  const WamKinematics arm(Pose3::Identity(), kToolLength);
  const std::vector<Pose3> waypoints = waypointsNearHome(arm);
  const auto result = arm.path(waypoints, WamKinematics::home());
  ASSERT_TRUE(result.reachable);
  ASSERT_EQ(result.solution.size(), waypoints.size());
  JointVector weights;
  weights << 2.0, 2.0, 1.5, 1.5, 1.0, 1.0, 0.5;
  double expected = 0.0;
  for (std::size_t i = 0; i < waypoints.size(); ++i) {
    expectValidSolution(arm, result.solution[i], waypoints[i]);
    if (i > 0) expected += weights.cwiseProduct(result.solution[i] - result.solution[i - 1]).norm();
  }
  EXPECT_GT(result.cost, 0.0);
  EXPECT_NEAR(result.cost, expected, 1e-12);
  // Seeded by the previous solution the arm should not wander: each move is
  // about the 0.1 rad steps that made the waypoints (weighted norm ~0.26).
  EXPECT_LT(result.cost, 1.5);
}

TEST(WamKinematics, PathReportsTheFirstUnreachableWaypoint) {
  const WamKinematics arm(Pose3::Identity(), kToolLength);
  std::vector<Pose3> waypoints = waypointsNearHome(arm);
  Pose3 far = Pose3::Identity();
  far.translation() = Eigen::Vector3d(2.0, 0.0, 0.3);
  waypoints.insert(waypoints.begin() + 2, far);
  waypoints.push_back(far);
  const auto result = arm.path(waypoints, WamKinematics::home());
  EXPECT_FALSE(result.reachable);
  EXPECT_EQ(result.failed_waypoint, 2);
  EXPECT_EQ(result.solution.size(), 2u);
}

TEST(WamKinematics, MostOfTheTableInFrontIsReachableWithTheToolDown) {
  // Base on the table at (0, -0.5, 0), z up, turned to face +y (the table
  // centre); the area is x, y in [-0.3, 0.3] m, 0.2 to 0.8 m in front of it.
  Pose3 T_W_base = Pose3::Identity();
  T_W_base.translate(Eigen::Vector3d(0.0, -0.5, 0.0));
  T_W_base.rotate(Eigen::AngleAxisd(kPi / 2, Eigen::Vector3d::UnitZ()));
  const WamKinematics arm(T_W_base, kToolLength);
  const Eigen::Matrix3d tool_down = Eigen::Vector3d(1.0, -1.0, -1.0).asDiagonal();  // z_tool = -z_W

  int reachable = 0, total = 0;
  for (int ix = 0; ix < 7; ++ix) {
    for (int iy = 0; iy < 7; ++iy) {
      for (double z : {0.03, 0.12, 0.21, 0.30}) {
        Pose3 target = Pose3::Identity();
        target.linear() = tool_down;
        target.translation() = Eigen::Vector3d(-0.3 + 0.1 * ix, -0.3 + 0.1 * iy, z);
        const auto q = arm.inverse(target, WamKinematics::home());
        ++total;
        if (!q) continue;
        ++reachable;
        expectValidSolution(arm, *q, target);
      }
    }
  }
  // The misses lie on the far edge (0.7 to 0.85 m out, mostly the higher
  // points): either the wrist centre is beyond the 0.855 m the shoulder and
  // elbow can span, or the nearly straight arm must slope upwards and the
  // wrist pitch J6 (+-1.6 rad from the forearm axis) cannot turn the tool
  // straight down. 165 of 196 are found at the time of writing.
  const double fraction = double(reachable) / total;
  std::printf("[ reach ] %d of %d table points reachable with the tool down (%.1f %%)\n", reachable,
              total, 100.0 * fraction);
  EXPECT_GT(fraction, 0.8);
}

}  // namespace
}  // namespace aom::sim
