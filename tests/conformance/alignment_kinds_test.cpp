// Contracts of the registration, loop_optimizer and mesher kinds.
#include <gtest/gtest.h>

#include "conformance_support.hpp"

namespace aom::conformance {
namespace {

class RegistrationConformance : public PluginSuite {};

TEST_P(RegistrationConformance, ACloudAlignedToItselfFromIdentityStaysAtIdentity) {
  Host host(GetParam());
  const PointCloud& cloud = referenceScene().object_W;
  const RegistrationResult result = host.get<Registration>().align(cloud, cloud, Pose3::Identity());
  EXPECT_LT(Eigen::AngleAxisd(result.T_target_source.linear()).angle(), 1e-4);
  EXPECT_LT(result.T_target_source.translation().norm(), 1e-4);
  EXPECT_GE(result.fitness, 0.0);
  EXPECT_LE(result.fitness, 1.0);
}

TEST_P(RegistrationConformance, EmptyInputIsRefusedByName) {
  Host host(GetParam());
  EXPECT_THROW(host.get<Registration>().align(PointCloud{}, referenceScene().object_W, Pose3::Identity()),
               InvalidInputError);
}

INSTANTIATE_TEST_SUITE_P(Found, RegistrationConformance, ::testing::ValuesIn(pluginsOfKind("registration")), nameOf);

class LoopOptimizerConformance : public PluginSuite {};

// Four frames a quarter turn apart with exactly consistent edges, closure
// included: the relative poses must come back unchanged.
TEST_P(LoopOptimizerConformance, AnExactlyConsistentLoopKeepsItsRelativePoses) {
  Host host(GetParam());
  const PointCloud& cloud = referenceScene().object_W;
  std::vector<PointCloud> clouds(4, cloud);
  LoopGraph graph;
  for (int i = 0; i < 4; ++i)
    graph.initial_poses.push_back(Pose3(Eigen::AngleAxisd(i * M_PI / 2, Eigen::Vector3d::UnitZ())));
  for (int i = 0; i < 4; ++i) {
    const int j = (i + 1) % 4;
    LoopEdge edge;
    edge.from = i;
    edge.to = j;
    edge.T_from_to = graph.initial_poses[i].inverse() * graph.initial_poses[j];
    graph.edges.push_back(edge);
  }
  const LoopSolution solution = host.get<LoopOptimizer>().optimize(clouds, graph);
  ASSERT_EQ(solution.poses.size(), 4u);
  for (int i = 1; i < 4; ++i) {
    const Pose3 expected = graph.initial_poses[0].inverse() * graph.initial_poses[i];
    const Pose3 actual = solution.poses[0].inverse() * solution.poses[i];
    EXPECT_TRUE(actual.isApprox(expected, 1e-6)) << "frame " << i;
  }
}

TEST_P(LoopOptimizerConformance, AnEdgeOutsideTheGraphIsRefusedByName) {
  Host host(GetParam());
  LoopGraph graph;
  graph.initial_poses.assign(2, Pose3::Identity());
  graph.edges.push_back({0, 5, Pose3::Identity(), Matrix6d::Identity(), {}});
  EXPECT_THROW(host.get<LoopOptimizer>().optimize(std::vector<PointCloud>(2), graph), InvalidInputError);
}

INSTANTIATE_TEST_SUITE_P(Found, LoopOptimizerConformance, ::testing::ValuesIn(pluginsOfKind("loop_optimizer")), nameOf);

class MesherConformance : public PluginSuite {};

TEST_P(MesherConformance, MeshesTheBoxIntoValidTrianglesNearItsPoints) {
  Host host(GetParam());
  const TriangleMesh mesh = host.get<Mesher>().reconstruct(referenceScene().object_W);
  ASSERT_FALSE(mesh.faces.empty());
  for (const auto& v : mesh.vertices) {  // within 2 cm of the box
    EXPECT_LE(std::abs(v.x()), 0.064f + 0.02f);
    EXPECT_LE(std::abs(v.y()), 0.1285f + 0.02f);
    EXPECT_GE(v.z(), -0.02f);
    EXPECT_LE(v.z(), 0.119f + 0.02f);
  }
}

INSTANTIATE_TEST_SUITE_P(Found, MesherConformance, ::testing::ValuesIn(pluginsOfKind("mesher")), nameOf);

}  // namespace
}  // namespace aom::conformance
