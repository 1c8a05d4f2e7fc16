// Surface metrics, pose errors and PLY files against analytic answers. The
// truth is a 100 x 80 x 60 mm box (12 triangles); the models are points on a
// 1 mm grid over its faces, on the surface, offset along the normals, or with
// faces missing.
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>

#include <gtest/gtest.h>

#include <aom/errors.hpp>

#include "aom/evaluation/metrics.hpp"
#include "shapes.hpp"

namespace aom::test {
namespace {

using evaluation::compareToTruth;
using evaluation::SurfaceMetrics;

const Eigen::Vector3f kBox(0.100f, 0.080f, 0.060f);
constexpr double kBoxAreaMm2 = 2.0 * (100 * 80 + 100 * 60 + 80 * 60);  // 37600
constexpr float kCell = 0.001f;

SurfaceMetrics timedCompare(const PointCloud& model, const std::vector<double>& thresholds = {2, 3, 5}) {
  const auto start = std::chrono::steady_clock::now();
  SurfaceMetrics m = compareToTruth(model, boxMesh(kBox), thresholds);
  const std::chrono::duration<double> elapsed = std::chrono::steady_clock::now() - start;
  std::cout << "[ metrics  ] " << m.model_points << " model points, " << m.truth_samples << " truth samples: "
            << elapsed.count() << " s\n";
  return m;
}

TEST(SurfaceMetrics, PointsOnTheSurfaceAreExactAndComplete) {
  const SurfaceMetrics m = timedCompare(boxGrid(kBox, kCell));
  EXPECT_LT(m.accuracy_mean_mm, 1e-3);
  EXPECT_LT(m.accuracy_p95_mm, 1e-3);
  EXPECT_EQ(m.model_points, std::size_t(kBoxAreaMm2));  // one point per mm² cell
  EXPECT_NEAR(double(m.truth_samples), kBoxAreaMm2, 1.0);  // sample_spacing 1 mm
  for (const double t : {2.0, 3.0, 5.0}) {
    EXPECT_DOUBLE_EQ(m.completeness.at(t), 1.0) << t;
    EXPECT_DOUBLE_EQ(m.precision.at(t), 1.0) << t;
    EXPECT_DOUBLE_EQ(m.fscore.at(t), 1.0) << t;
  }
  // Truth to model: the mean distance from a uniform point in a unit square to
  // its centre, (√2 + ln(1 + √2)) / 6 cells; model to truth 0.
  const double mean_to_centre_mm = (std::sqrt(2.0) + std::log(1.0 + std::sqrt(2.0))) / 6.0;
  EXPECT_NEAR(m.chamfer_mm, 0.5 * mean_to_centre_mm, 0.01);
}

TEST(SurfaceMetrics, AnOffsetAlongTheNormalsIsTheAccuracy) {
  const SurfaceMetrics m = timedCompare(boxGrid(kBox, kCell, 0.0015f), {1.0, 2.0});
  EXPECT_NEAR(m.accuracy_mean_mm, 1.5, 0.05);
  EXPECT_NEAR(m.accuracy_p95_mm, 1.5, 0.05);
  EXPECT_DOUBLE_EQ(m.completeness.at(2.0), 1.0);  // at most √(1.5² + 0.5² + 0.5²) = 1.66 mm away
  EXPECT_DOUBLE_EQ(m.completeness.at(1.0), 0.0);  // every model point is 1.5 mm off the surface
  EXPECT_DOUBLE_EQ(m.precision.at(2.0), 1.0);
  EXPECT_DOUBLE_EQ(m.precision.at(1.0), 0.0);
  EXPECT_DOUBLE_EQ(m.fscore.at(1.0), 0.0);
  EXPECT_GT(m.chamfer_mm, 1.5);
  EXPECT_LT(m.chamfer_mm, 0.5 * (1.5 + 1.66));
}

// +X, +Y and +Z missing: exactly half the area (one face of each pair). Truth
// samples on a missing face within τ of a shared edge still find model points
// on the neighbouring face: at most τ × (shared edge length) of extra area.
// 37600 random samples draw the half with σ = 0.0026: 3σ of slack.
TEST(SurfaceMetrics, MissingFacesLowerCompletenessByTheirArea) {
  const SurfaceMetrics m = timedCompare(boxGrid(kBox, kCell, 0.0f, 0x2a));
  const double shared_edges_mm = 2 * (100 + 80 + 60);  // each missing face shares two edges with present ones
  for (const double t : {2.0, 3.0, 5.0}) {
    EXPECT_DOUBLE_EQ(m.precision.at(t), 1.0);
    EXPECT_GE(m.completeness.at(t), 0.5 + (t - 0.3) * shared_edges_mm / kBoxAreaMm2 - 0.008) << t;
    EXPECT_LE(m.completeness.at(t), 0.5 + t * shared_edges_mm / kBoxAreaMm2 + 0.008) << t;
  }
}

TEST(SurfaceMetrics, FScoreIsTheHarmonicMeanOfPrecisionAndCompleteness) {
  PointCloud model = boxGrid(kBox, kCell, 0.0f, 0x2a);
  const std::size_t inliers = model.size();
  for (int i = 0; i < 2000; ++i) model.xyz.emplace_back(0.07f, -0.05f + 1e-5f * float(i), 0.0f);  // 20 mm off +X
  model.normals.resize(model.size(), Eigen::Vector3f::UnitX());
  const SurfaceMetrics m = timedCompare(model);
  for (const double t : {2.0, 3.0, 5.0}) {
    const double p = m.precision.at(t), r = m.completeness.at(t);
    EXPECT_DOUBLE_EQ(p, double(inliers) / double(model.size())) << t;
    EXPECT_LT(r, 0.6) << t;
    EXPECT_DOUBLE_EQ(m.fscore.at(t), 2 * p * r / (p + r)) << t;
  }
  EXPECT_GT(m.accuracy_p95_mm, 19.9);  // 2000 of 20800 points are 20 mm off
}

TEST(SurfaceMetrics, AnEmptyModelScoresZeroWithoutFailing) {
  const SurfaceMetrics m = compareToTruth(PointCloud{}, boxMesh(kBox));
  EXPECT_EQ(m.model_points, 0u);
  EXPECT_GT(m.truth_samples, 0u);
  EXPECT_EQ(m.accuracy_mean_mm, 0.0);
  EXPECT_EQ(m.chamfer_mm, 0.0);
  for (const double t : {2.0, 3.0, 5.0}) {
    EXPECT_EQ(m.completeness.at(t), 0.0);
    EXPECT_EQ(m.precision.at(t), 0.0);
    EXPECT_EQ(m.fscore.at(t), 0.0);
  }
}

TEST(SurfaceMetrics, AnEmptyMeshIsRefusedByName) {
  try {
    compareToTruth(boxGrid(kBox, 0.01f), TriangleMesh{});
    FAIL() << "an empty truth mesh was accepted";
  } catch (const InvalidInputError& e) {
    EXPECT_NE(std::string(e.what()).find("truth mesh is empty"), std::string::npos) << e.what();
  }
  EXPECT_THROW(compareToTruth(boxGrid(kBox, 0.01f), boxMesh(kBox), {0.0}), InvalidInputError);
  EXPECT_THROW(compareToTruth(boxGrid(kBox, 0.01f), boxMesh(kBox), {2.0}, -1.0), InvalidInputError);
}

TEST(SurfaceMetrics, SameSeedSameResult) {
  const PointCloud model = boxGrid(kBox, 0.002f, 0.0005f, 0x1f);
  const SurfaceMetrics a = compareToTruth(model, boxMesh(kBox), {2.0}, 0.002, 7);
  const SurfaceMetrics b = compareToTruth(model, boxMesh(kBox), {2.0}, 0.002, 7);
  const SurfaceMetrics c = compareToTruth(model, boxMesh(kBox), {2.0}, 0.002, 8);
  EXPECT_EQ(a.completeness, b.completeness);
  EXPECT_EQ(a.chamfer_mm, b.chamfer_mm);
  EXPECT_EQ(a.accuracy_mean_mm, b.accuracy_mean_mm);
  EXPECT_NE(a.chamfer_mm, c.chamfer_mm);  // other samples ...
  EXPECT_NEAR(a.completeness.at(2.0), c.completeness.at(2.0), 0.02);  // ... same answer
  const auto samples = evaluation::sampleSurface(boxMesh(kBox), 0.002, 7);
  EXPECT_EQ(samples, evaluation::sampleSurface(boxMesh(kBox), 0.002, 7));
}

TEST(PoseError, KnownRotationAndTranslation) {
  Pose3 truth = Pose3::Identity();
  truth.linear() = Eigen::AngleAxisd(0.3, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  truth.translation() = Eigen::Vector3d(0.1, -0.2, 0.3);
  Pose3 estimate = truth;
  estimate.linear() = Eigen::AngleAxisd(10.0 * M_PI / 180.0, Eigen::Vector3d::UnitZ()) * truth.linear();
  estimate.translation() += Eigen::Vector3d(0.003, 0.004, 0.0);
  const auto e = evaluation::poseError(estimate, truth);
  EXPECT_NEAR(e.rotation_deg, 10.0, 1e-9);
  EXPECT_NEAR(e.translation_mm, 5.0, 1e-9);
  estimate.linear() = Eigen::AngleAxisd(1e-7, Eigen::Vector3d::UnitX()) * truth.linear();  // acos would lose this
  EXPECT_NEAR(evaluation::poseError(estimate, truth).rotation_deg, 1e-7 * 180.0 / M_PI, 1e-12);
  EXPECT_NEAR(evaluation::poseError(truth, truth).rotation_deg, 0.0, 1e-12);
}

class PlyFiles : public ::testing::Test {
 protected:
  void SetUp() override {
    folder_ = std::filesystem::temp_directory_path() / ("aom_ply_" + std::to_string(::getpid()));
    std::filesystem::create_directories(folder_);
  }
  void TearDown() override { std::filesystem::remove_all(folder_); }
  std::string file(const std::string& name) const { return (folder_ / name).string(); }
  std::filesystem::path folder_;
};

TEST_F(PlyFiles, ACloudComesBackExactly) {
  PointCloud cloud = boxGrid(kBox, 0.01f, 0.0003f);
  for (std::size_t i = 0; i < cloud.size(); ++i) cloud.rgb.push_back({std::uint8_t(i), std::uint8_t(3 * i), 200});
  evaluation::writePly(file("cloud.ply"), cloud);
  const PointCloud back = evaluation::readPlyCloud(file("cloud.ply"));
  EXPECT_EQ(back.xyz, cloud.xyz);
  EXPECT_EQ(back.rgb, cloud.rgb);
  EXPECT_EQ(back.normals, cloud.normals);

  cloud.rgb.clear(), cloud.normals.clear();
  evaluation::writePly(file("bare.ply"), cloud);
  const PointCloud bare = evaluation::readPlyCloud(file("bare.ply"));
  EXPECT_EQ(bare.xyz, cloud.xyz);
  EXPECT_FALSE(bare.hasColors());
  EXPECT_FALSE(bare.hasNormals());
}

TEST_F(PlyFiles, AMeshKeepsVerticesColoursAndFaceCount) {
  TriangleMesh mesh = boxMesh(kBox);
  for (std::size_t i = 0; i < mesh.vertices.size(); ++i) mesh.colors.push_back({std::uint8_t(30 * i), 7, 9});
  evaluation::writePly(file("mesh.ply"), mesh);
  const PointCloud vertices = evaluation::readPlyCloud(file("mesh.ply"));
  EXPECT_EQ(vertices.xyz, mesh.vertices);
  EXPECT_EQ(vertices.rgb, mesh.colors);
  // 8 vertices of 15 bytes, 12 faces of 13 bytes after the header.
  std::ifstream in(file("mesh.ply"), std::ios::binary);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::size_t header_end = text.find("end_header\n") + 11;
  EXPECT_NE(text.find("element face 12\n"), std::string::npos);
  EXPECT_EQ(text.size() - header_end, 8u * 15u + 12u * 13u);
}

TEST_F(PlyFiles, ErrorsNameTheFile) {
  const std::string missing = file("no_such_folder/model.ply");
  try {
    evaluation::writePly(missing, boxGrid(kBox, 0.02f));
    FAIL() << "writing into a missing folder succeeded";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(missing), std::string::npos) << e.what();
  }
  try {
    evaluation::readPlyCloud(missing);
    FAIL() << "reading a missing file succeeded";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(missing), std::string::npos) << e.what();
  }
  std::ofstream(file("text.ply")) << "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nend_header\n0\n";
  EXPECT_THROW(evaluation::readPlyCloud(file("text.ply")), Error);
}

}  // namespace
}  // namespace aom::test
