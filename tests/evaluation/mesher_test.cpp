// The mesher plugins (cgal_poisson, cgal_advancing_front), built through the
// host, on analytic shapes: a sphere of r = 5 cm and the 128 x 257 x 119 mm
// box, sampled with normals. Poisson must be closed (every edge in exactly
// two faces), lie on the true surface (mean vertex distance < 1 mm) and
// enclose the true volume within 3 %.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <map>

#include <gtest/gtest.h>

#include <aom/errors.hpp>
#include <aom/mesher.hpp>

#include "aom/evaluation/metrics.hpp"
#include "plugin_host.hpp"
#include "shapes.hpp"
#include "../support/shared_data.hpp"

namespace aom::test {
namespace {

constexpr float kRadius = 0.05f;
const Eigen::Vector3f kBox(0.128f, 0.257f, 0.119f);

std::size_t openEdges(const TriangleMesh& mesh) {
  std::map<std::pair<int, int>, int> uses;
  for (const auto& f : mesh.faces)
    for (int k = 0; k < 3; ++k) ++uses[{std::min(f[k], f[(k + 1) % 3]), std::max(f[k], f[(k + 1) % 3])}];
  std::size_t open = 0;
  for (const auto& [edge, count] : uses) open += count != 2;
  return open;
}

// Divergence theorem: Σ a·(b×c)/6 over outward-wound faces.
double volume(const TriangleMesh& mesh) {
  double sum = 0.0;
  for (const auto& f : mesh.faces)
    sum += mesh.vertices[f[0]].cast<double>().dot(mesh.vertices[f[1]].cast<double>().cross(mesh.vertices[f[2]].cast<double>()));
  return sum / 6.0;
}

TriangleMesh reconstruct(const std::string& plugin, const PointCloud& cloud, const std::string& extra = "") {
  if (!PluginHost::available(plugin)) throw Error(plugin + " is not in this build (aom_meshers)");
  PluginHost host("mesher: {plugin: " + plugin + extra + "}");
  const auto start = std::chrono::steady_clock::now();
  TriangleMesh mesh = host.get<Mesher>().reconstruct(cloud);
  const std::chrono::duration<double> elapsed = std::chrono::steady_clock::now() - start;
  std::cout << "[ mesher   ] " << plugin << ": " << cloud.size() << " points -> " << mesh.vertices.size() << " vertices, "
            << mesh.faces.size() << " faces in " << elapsed.count() << " s\n";
  return mesh;
}

double meanSphereDistanceMm(const TriangleMesh& mesh) {
  double sum = 0.0;
  for (const auto& v : mesh.vertices) sum += std::abs(double(v.norm()) - kRadius);
  return 1000.0 * sum / double(mesh.vertices.size());
}

// Vertex colours: red above the equator, blue below (1 cm clear of it).
void expectHemisphereColours(const TriangleMesh& mesh) {
  ASSERT_EQ(mesh.colors.size(), mesh.vertices.size());
  for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
    if (std::abs(mesh.vertices[i].z()) < 0.01f) continue;
    EXPECT_EQ(mesh.colors[i], mesh.vertices[i].z() > 0 ? (Rgb{220, 30, 30}) : (Rgb{30, 30, 220})) << i;
  }
}

TEST(CgalPoisson, SphereIsClosedOnTheSurfaceWithItsVolumeAndColours) {
  const TriangleMesh mesh = reconstruct("cgal_poisson", spherePoints(kRadius, 5000));
  EXPECT_EQ(openEdges(mesh), 0u);
  EXPECT_LT(meanSphereDistanceMm(mesh), 1.0);
  const double truth = 4.0 / 3.0 * M_PI * std::pow(double(kRadius), 3);
  EXPECT_NEAR(volume(mesh) / truth, 1.0, 0.03);
  expectHemisphereColours(mesh);
  std::cout << "[ figures  ] sphere: mean vertex distance " << meanSphereDistanceMm(mesh) << " mm, volume ratio "
            << volume(mesh) / truth << "\n";
}

/// A closed mesh on the surface of the kBox box (mean vertex distance below
/// 1 mm) with the box's volume within 3 %; prints the figures under `label`.
void expectClosedBoxWithItsVolume(const TriangleMesh& mesh, const std::string& label) {
  EXPECT_EQ(openEdges(mesh), 0u);
  PointCloud vertices;
  vertices.xyz = mesh.vertices;
  const auto metrics = evaluation::compareToTruth(vertices, boxMesh(kBox), {1.0}, 0.004);
  EXPECT_LT(metrics.accuracy_mean_mm, 1.0);
  const double truth = double(kBox.x()) * kBox.y() * kBox.z();
  EXPECT_NEAR(volume(mesh) / truth, 1.0, 0.03);
  std::cout << "[ figures  ] " << label << ": mean vertex distance " << metrics.accuracy_mean_mm << " mm, p95 "
            << metrics.accuracy_p95_mm << " mm, volume ratio " << volume(mesh) / truth << "\n";
}

TEST(CgalPoisson, BoxIsClosedOnTheSurfaceWithItsVolume) {
  for (const std::string trim : {"", ", trim_distance: 0"})
    expectClosedBoxWithItsVolume(reconstruct("cgal_poisson", boxGrid(kBox, 0.004f), trim), "box" + trim);
}

// input_cell thins the input (one point per 3 mm cell): the milk box sampled
// every 1.5 mm (~70 k points, like a fused model) still gives a closed box on
// its surface with its volume.
TEST(CgalPoisson, AThinnedDenseBoxIsStillClosedOnTheSurfaceWithItsVolume) {
  const PointCloud dense = boxGrid(kBox, 0.0015f);
  expectClosedBoxWithItsVolume(reconstruct("cgal_poisson", dense, ", input_cell: 0.003"),
                               "box of " + std::to_string(dense.size()) + " points, input_cell 3 mm");
}

// Only the upper half seen (a single view): Poisson would close it with a
// bulge centimetres below the equator; the default trimming removes that.
TEST(CgalPoisson, AnUnseenSideIsTrimmedNotInvented) {
  PointCloud half;
  const PointCloud sphere = spherePoints(kRadius, 5000);
  for (std::size_t i = 0; i < sphere.size(); ++i)
    if (sphere.xyz[i].z() > 0.0f) half.xyz.push_back(sphere.xyz[i]), half.normals.push_back(sphere.normals[i]);
  const TriangleMesh trimmed = reconstruct("cgal_poisson", half);
  for (const auto& v : trimmed.vertices) {
    EXPECT_GT(v.z(), -0.011f);  // trim_distance 1 cm from the lowest points (z ≈ 0)
    EXPECT_LT(std::abs(v.norm() - kRadius), 0.011f);
  }
  EXPECT_GT(openEdges(trimmed), 0u);
  const TriangleMesh closed = reconstruct("cgal_poisson", half, ", trim_distance: 0");
  EXPECT_EQ(openEdges(closed), 0u);
}

// Without normals: jet-fitted, oriented by the MST; still closed and outward.
TEST(CgalPoisson, EstimatesNormalsWhenTheCloudHasNone) {
  PointCloud cloud = spherePoints(kRadius, 5000);
  cloud.normals.clear();
  const TriangleMesh mesh = reconstruct("cgal_poisson", cloud);
  EXPECT_EQ(openEdges(mesh), 0u);
  EXPECT_LT(meanSphereDistanceMm(mesh), 1.0);
  const double truth = 4.0 / 3.0 * M_PI * std::pow(double(kRadius), 3);
  EXPECT_NEAR(volume(mesh) / truth, 1.0, 0.03);
}

// A model.ply of a first loop that kept 4 frames of an unseen object:
// partial and open. CGAL's surface mesher ran for over six minutes on it (2.5
// GB) before the budget; now it ends with a mesh through the points.
TEST(CgalPoisson, ThePartialOpenRegressionModelEndsWithAMeshNearItsPoints) {
  const std::string path = (sharedDataFolder() / "regressions" / "partial_open_model.ply").string();
  if (!std::ifstream(path)) GTEST_SKIP() << "../shared/data absent (" << path << "): set AOM_SHARED_DATA to run this test";
  const PointCloud model = evaluation::readPlyCloud(path);
  const TriangleMesh mesh = reconstruct("cgal_poisson", model);
  ASSERT_GT(mesh.faces.size(), 100u);
  std::size_t far = 0;
  for (const auto& v : mesh.vertices) {
    float nearest = INFINITY;
    for (const auto& p : model.xyz) nearest = std::min(nearest, (p - v).squaredNorm());
    far += std::sqrt(nearest) > 0.01f;
  }
  EXPECT_EQ(far, 0u) << "vertices farther than 1 cm from every point (trim_distance) are invented surface";
}

// Over its budget (here a vertex bound no surface meets), Poisson falls back
// to advancing front, whose vertices are the input points, or says so.
TEST(CgalPoisson, OverItsBudgetItFallsBackToAdvancingFrontOrSaysWhy) {
  const PointCloud sphere = spherePoints(kRadius, 3000);
  const TriangleMesh mesh = reconstruct("cgal_poisson", sphere, ", max_vertices_per_point: 0.01");
  ASSERT_FALSE(mesh.faces.empty());
  for (const auto& v : mesh.vertices)
    EXPECT_TRUE(std::any_of(sphere.xyz.begin(), sphere.xyz.end(), [&](const Eigen::Vector3f& p) { return p == v; }))
        << "an advancing-front vertex is an input point";
  try {
    reconstruct("cgal_poisson", sphere, ", max_vertices_per_point: 0.01, fallback: none");
    FAIL() << "fallback none gives no mesh";
  } catch (const Error& error) {
    EXPECT_NE(std::string(error.what()).find("max_vertices_per_point"), std::string::npos) << error.what();
    EXPECT_NE(std::string(error.what()).find("without a mesh"), std::string::npos) << error.what();
  }
}

TEST(CgalAdvancingFront, SphereThroughItsOwnPointsWithColours) {
  PointCloud cloud = spherePoints(kRadius, 5000);
  cloud.normals.clear();  // not needed
  const TriangleMesh mesh = reconstruct("cgal_advancing_front", cloud);
  ASSERT_GT(mesh.faces.size(), 9000u);  // a closed triangulation of n points has 2n − 4 faces
  EXPECT_LT(meanSphereDistanceMm(mesh), 1e-3);  // the vertices are the input points
  EXPECT_LT(openEdges(mesh), mesh.faces.size() / 100);
  const double truth = 4.0 / 3.0 * M_PI * std::pow(double(kRadius), 3);
  EXPECT_NEAR(volume(mesh) / truth, 1.0, 0.03);  // positive: wound outwards
  expectHemisphereColours(mesh);
}

// Not run by default (timings only, no criteria): prints the cost of the
// metrics and of both meshers on about 50k points of the box.
//   aom_evaluation_tests --gtest_also_run_disabled_tests --gtest_filter='*Figures*'
TEST(MesherFigures, DISABLED_FiftyThousandPoints) {
  PointCloud cloud = boxGrid(kBox, 0.00177f);
  cloud.rgb.assign(cloud.size(), Rgb{90, 140, 200});
  const auto start = std::chrono::steady_clock::now();
  const auto metrics = evaluation::compareToTruth(cloud, boxMesh(kBox));
  const std::chrono::duration<double> elapsed = std::chrono::steady_clock::now() - start;
  std::cout << "[ figures  ] compareToTruth: " << metrics.model_points << " points, " << metrics.truth_samples
            << " samples: " << elapsed.count() << " s\n";
  reconstruct("cgal_poisson", cloud);
  reconstruct("cgal_poisson", cloud, ", sm_radius: 2");
  PointCloud bare = cloud;
  bare.normals.clear();
  reconstruct("cgal_poisson", bare);
  const TriangleMesh fine = reconstruct("cgal_advancing_front", bare);
  const auto again = std::chrono::steady_clock::now();
  const auto against_fine = evaluation::compareToTruth(cloud, fine);  // a truth of 100k triangles
  const std::chrono::duration<double> fine_elapsed = std::chrono::steady_clock::now() - again;
  std::cout << "[ figures  ] compareToTruth against " << fine.faces.size() << " triangles: " << against_fine.model_points
            << " points, " << against_fine.truth_samples << " samples: " << fine_elapsed.count() << " s\n";
}

class EveryMesher : public ::testing::TestWithParam<std::string> {};

TEST_P(EveryMesher, AnEmptyCloudIsRefusedByTheSdk) {
  EXPECT_THROW(reconstruct(GetParam(), PointCloud{}), InvalidInputError);
}

TEST_P(EveryMesher, ThreePointsGiveANamedError) {
  PointCloud cloud;
  cloud.xyz = {{0, 0, 0}, {0.01f, 0, 0}, {0, 0.01f, 0}};
  try {
    reconstruct(GetParam(), cloud);
    FAIL() << "three points were meshed";
  } catch (const InvalidInputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("plugin " + GetParam()), std::string::npos) << what;
    EXPECT_NE(what.find("at least"), std::string::npos) << what;
    EXPECT_NE(what.find("got 3"), std::string::npos) << what;
  }
}

// CGAL seeds its default generator from the clock; the plugins reseed it from the instance's seed.
TEST_P(EveryMesher, SameCloudSameMesh) {
  PointCloud cloud = spherePoints(kRadius, 2000);
  const TriangleMesh a = reconstruct(GetParam(), cloud), b = reconstruct(GetParam(), cloud);
  EXPECT_EQ(a.vertices, b.vertices);
  EXPECT_EQ(a.faces, b.faces);
  EXPECT_EQ(a.colors, b.colors);
}

INSTANTIATE_TEST_SUITE_P(Meshers, EveryMesher, ::testing::Values("cgal_poisson", "cgal_advancing_front"),
                         [](const auto& info) { return info.param; });

}  // namespace
}  // namespace aom::test
