// Model merging, quality figures and inter-loop registration.
#include <filesystem>
#include <fstream>
#include <numeric>
#include <random>

#include <gtest/gtest.h>
#include <pcl/filters/statistical_outlier_removal.h>
#include <pcl/point_types.h>

#include <aom/registration.hpp>

#include "aom/perception/inter_loop.hpp"
#include "aom/perception/model.hpp"
#include "aom/perception/quality.hpp"
#include "perception_support.hpp"
#include "plugin_host.hpp"

namespace {

using namespace aom;
namespace fs = std::filesystem;

/// A square grid of points on z = 0 with the given spacing.
PointCloud grid(int n, double spacing) {
  PointCloud cloud;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) cloud.xyz.emplace_back(float(i * spacing), float(j * spacing), 0.0f);
  return cloud;
}

TEST(ModelFusion, AveragesPositionColourAndNormalPerVoxel) {
  PointCloud a = grid(10, 0.01), b = a;
  a.rgb.assign(a.size(), {10, 20, 30});
  b.rgb.assign(b.size(), {30, 40, 50});
  a.normals.assign(a.size(), Eigen::Vector3f::UnitZ());
  b.normals.assign(b.size(), Eigen::Vector3f::UnitX());
  const PointCloud fused = perception::fuseVoxelGrid({a, b}, 0.005);
  ASSERT_EQ(fused.size(), 100u);  // one voxel per grid point
  for (std::size_t i = 0; i < fused.size(); ++i) {
    EXPECT_EQ(fused.rgb[i], (Rgb{20, 30, 40}));
    EXPECT_TRUE(fused.normals[i].isApprox(Eigen::Vector3f(1, 0, 1).normalized(), 1e-5f));
  }
  EXPECT_THROW(perception::fuseVoxelGrid({a}, 0.0), InvalidInputError);
}

TEST(ModelFusion, StatisticalOutlierRemovalDropsStrayPoints) {
  PointCloud cloud = grid(40, 0.002);
  for (int i = 0; i < 10; ++i) cloud.xyz.emplace_back(0.04f, 0.04f, 0.05f + 0.02f * float(i));
  const PointCloud kept = perception::removeStatisticalOutliers(cloud, 20, 2.0);
  for (const auto& p : kept.xyz) EXPECT_LT(p.z(), 0.01f);
  EXPECT_GE(kept.size(), 1600u * 98 / 100);
}

// The parallel filter is PCL's rule for rule: the same points survive, in
// the same order, on a noisy sphere with strays around it.
/// A noisy sphere shell with stray points around it.
PointCloud shellWithStrays() {
  std::mt19937 rng(5);
  std::normal_distribution<float> noise(0.0f, 0.001f);
  std::uniform_real_distribution<float> stray(-0.1f, 0.1f);
  PointCloud cloud;
  for (int i = 0; i < 30000; ++i) {
    const Eigen::Vector3f d = Eigen::Vector3f(noise(rng), noise(rng), noise(rng)).normalized();
    cloud.xyz.push_back(d * (0.05f + noise(rng)));
  }
  for (int i = 0; i < 300; ++i) cloud.xyz.push_back({stray(rng), stray(rng), stray(rng)});
  return cloud;
}

/// A 2 mm grid (as a fused model: many neighbours at exactly equal
/// distances), some points twice, strays above it and one 5 m away.
PointCloud gridWithTiesAndAFarPoint() {
  PointCloud cloud = grid(120, 0.002);
  for (int i = 0; i < 60; ++i) cloud.xyz.push_back(cloud.xyz[std::size_t(i * 97)]);
  for (int i = 0; i < 40; ++i) cloud.xyz.emplace_back(0.003f * float(i), 0.11f, 0.01f + 0.002f * float(i % 5));
  cloud.xyz.emplace_back(5.0f, -3.0f, 2.0f);
  return cloud;
}

// The searches run on NeighbourGrid, not PCL's kd-tree: the kept points must
// be PCL's, one for one, including where distances tie.
TEST(ModelFusion, StatisticalOutlierRemovalKeepsExactlyWhatPclKeeps) {
  // Strays each filter drops at least: the grid's far point stretches the
  // deviation so far that only it goes.
  for (auto [cloud, strays] : {std::pair{shellWithStrays(), 200}, std::pair{gridWithTiesAndAFarPoint(), 1}}) {
    cloud.rgb.assign(cloud.size(), {1, 2, 3});
    for (const auto& [neighbours, ratio] : {std::pair{20, 2.0}, std::pair{50, 1.0}, std::pair{8, 0.5}}) {
      pcl::PointCloud<pcl::PointXYZ>::Ptr points(new pcl::PointCloud<pcl::PointXYZ>);
      for (const auto& p : cloud.xyz) points->push_back({p.x(), p.y(), p.z()});
      pcl::StatisticalOutlierRemoval<pcl::PointXYZ> filter;
      filter.setInputCloud(points);
      filter.setMeanK(neighbours);
      filter.setStddevMulThresh(ratio);
      pcl::Indices pcl_kept;
      filter.filter(pcl_kept);
      const PointCloud kept = perception::removeStatisticalOutliers(cloud, neighbours, ratio);
      ASSERT_EQ(kept.size(), pcl_kept.size()) << cloud.size() << " points, " << neighbours << " neighbours, ratio " << ratio;
      for (std::size_t i = 0; i < kept.size(); ++i) ASSERT_EQ(kept.xyz[i], cloud.xyz[std::size_t(pcl_kept[i])]) << i;
      EXPECT_EQ(kept.rgb.size(), kept.size());
      EXPECT_LE(kept.size(), cloud.size() - strays) << "strays are dropped";
    }
  }
}

// A dense patch (2 mm apart, as the fused model of many frames) beside a
// sparse one (5 mm apart, a face seen only at a grazing angle), and stray
// points above both. The global filter thins out the sparse, real surface;
// the local one keeps it whole and still drops the strays.
TEST(ModelFusion, LocalOutlierRemovalKeepsSparselySeenSurfaces) {
  PointCloud cloud = grid(60, 0.002);  // x, y in [0, 0.118]
  for (int i = 0; i < 12; ++i)
    for (int j = 0; j < 12; ++j) cloud.xyz.emplace_back(0.13f + 0.005f * float(i), 0.005f * float(j), 0.0f);
  const std::size_t surface = cloud.size(), sparse = 12 * 12;
  for (int i = 0; i < 10; ++i) cloud.xyz.emplace_back(0.01f + 0.02f * float(i), 0.05f, 0.03f + 0.01f * float(i % 3));
  cloud.rgb.assign(cloud.size(), {1, 2, 3});
  cloud.normals.assign(cloud.size(), Eigen::Vector3f::UnitZ());
  const auto count = [&](const PointCloud& kept) {
    std::size_t on_sparse = 0, strays = 0;
    for (const auto& p : kept.xyz) {
      if (p.z() > 0.01f) ++strays;
      else if (p.x() > 0.125f) ++on_sparse;
    }
    return std::pair<std::size_t, std::size_t>{on_sparse, strays};
  };
  const auto [global_sparse, global_strays] = count(perception::removeStatisticalOutliers(cloud, 20, 2.0));
  EXPECT_LT(global_sparse, sparse / 2) << "the global filter takes the sparse surface for outliers";
  const PointCloud local = perception::removeLocalOutliers(cloud, 20, 2.0);
  const auto [local_sparse, local_strays] = count(local);
  EXPECT_EQ(local_strays, 0u);
  EXPECT_GE(local_sparse, sparse * 9 / 10) << "the sparse surface stays (its edge may go)";
  EXPECT_GE(local.size(), (surface - sparse) * 9 / 10 + local_sparse);
  ASSERT_EQ(local.rgb.size(), local.size());
  ASSERT_EQ(local.normals.size(), local.size());
  EXPECT_EQ(local.rgb.front(), (Rgb{1, 2, 3}));
  EXPECT_EQ(perception::removeLocalOutliers(grid(4, 0.01), 20, 2.0).size(), 16u) << "too few points: unchanged";
  EXPECT_THROW(perception::removeLocalOutliers(cloud, 0, 2.0), InvalidInputError);
}

// Depth noise of 1 mm on a plane and on a sphere (r = 5 cm), 1.5 mm apart:
// projected onto their local planes the points return to the true surface.
// Two loops of a 0.15 x 0.15 m plate at z = 0 (points every 1 mm): loop 1's
// frames saw x <= 0.10 m, loop 2's x >= 0.06 m; the model has a point every
// 2 mm, 1 mm off the plate (smoothing leaves such offsets), and one 5 cm above.
TEST(ModelLoopLabels, EachPointGetsTheFirstLoopThatSawItWithinTheRadius) {
  const auto strip = [](double x0, double x1, double spacing, float z) {
    std::vector<Eigen::Vector3f> points;
    for (double x = x0; x <= x1 + 1e-9; x += spacing)
      for (double y = 0; y <= 0.15 + 1e-9; y += spacing) points.emplace_back(float(x), float(y), z);
    return points;
  };
  const std::vector<std::vector<Eigen::Vector3f>> loops{strip(0.0, 0.10, 0.001, 0.0f), strip(0.06, 0.15, 0.001, 0.0f)};
  std::vector<Eigen::Vector3f> model = strip(0.0, 0.15, 0.002, 0.001f);
  model.emplace_back(0.05f, 0.05f, 0.05f);
  const double radius = 0.004;
  const std::vector<std::uint8_t> label = perception::firstLoopLabels(model, loops, radius);
  ASSERT_EQ(label.size(), model.size());
  // Within the radius of loop 1's edge (x = 0.10, offset 1 mm in z): loop 1; beyond it, loop 2 only.
  const double reach = std::sqrt(radius * radius - 0.001 * 0.001);
  std::size_t ones = 0, twos = 0;
  for (std::size_t i = 0; i + 1 < model.size(); ++i) {
    const double x = model[i].x();
    if (x < 0.10 + reach - 1e-4) {
      EXPECT_EQ(label[i], 1) << "x = " << x;
      ++ones;
    } else if (x > 0.10 + reach + 1e-4) {
      EXPECT_EQ(label[i], 2) << "x = " << x;
      ++twos;
    }
  }
  EXPECT_GT(ones, 3000u);
  EXPECT_GT(twos, 1500u);
  EXPECT_EQ(label.back(), 0) << "a point 5 cm from every loop's frames";
  // The order of the loops decides: loop 2 first claims everything it saw.
  const std::vector<std::uint8_t> swapped = perception::firstLoopLabels(model, {loops[1], loops[0]}, radius);
  for (std::size_t i = 0; i + 1 < model.size(); ++i) {
    const double x = model[i].x();
    if (x > 0.06 - reach + 1e-4) {
      EXPECT_EQ(swapped[i], 1) << "x = " << x;
    } else if (x < 0.06 - reach - 1e-4) {
      EXPECT_EQ(swapped[i], 2) << "x = " << x;
    }
  }
  EXPECT_EQ(perception::firstLoopLabels(model, loops, radius), label) << "the same input gave other labels";
  EXPECT_THROW(perception::firstLoopLabels(model, loops, 0.0), InvalidInputError);
}

TEST(ModelSmoothing, PullsNoiseOntoTheSurfaceAndKeepsItsShape) {
  std::mt19937 rng(3);
  std::normal_distribution<float> noise(0.0f, 0.001f);
  PointCloud plane, sphere;
  for (int i = 0; i < 80; ++i)
    for (int j = 0; j < 80; ++j) plane.xyz.push_back({0.0015f * i, 0.0015f * j, noise(rng)});
  for (int i = 0; i < 20000; ++i) {
    const Eigen::Vector3f d = Eigen::Vector3f(noise(rng), noise(rng), noise(rng)).normalized();
    sphere.xyz.push_back(d * (0.05f + noise(rng)));
  }
  const auto rms = [](const PointCloud& cloud, auto&& distance) {
    double sum = 0;
    for (const auto& p : cloud.xyz) sum += std::pow(distance(p), 2);
    return std::sqrt(sum / double(cloud.size()));
  };
  const auto to_plane = [](const Eigen::Vector3f& p) { return double(p.z()); };
  const auto to_sphere = [](const Eigen::Vector3f& p) { return double(p.norm()) - 0.05; };
  const PointCloud flat = perception::smoothSurface(plane, 0.006);
  const PointCloud round = perception::smoothSurface(sphere, 0.006);
  ASSERT_EQ(flat.size(), plane.size());
  EXPECT_NEAR(rms(plane, to_plane), 0.001, 0.0001);
  EXPECT_LT(rms(flat, to_plane), 0.0004);  // measured 0.35 mm: a third of the noise
  EXPECT_LT(rms(round, to_sphere), 0.0004) << "the sphere keeps its radius";
  EXPECT_LT(std::abs(flat.normals[3240].z()), 1.0f + 1e-6f);
  EXPECT_GT(std::abs(flat.normals[3240].z()), 0.98f) << "normals from the fitted planes";
  EXPECT_EQ(perception::smoothSurface(plane, 0.0).xyz, plane.xyz) << "radius 0 is off";
}

// An edge of a box: the floor z = 0 (normals +z) meets the wall x = 0 (normals
// +x), both sampled 1.5 mm apart without noise. Plain MLS fits planes across
// the edge and rounds it off; with the normal limit each face is fitted on its
// own and the points stay where they are.
TEST(ModelSmoothing, NormalLimitKeepsEdgesSharp) {
  PointCloud edge;
  for (int i = 1; i <= 30; ++i)
    for (int j = 0; j < 40; ++j) {
      edge.xyz.push_back({0.0015f * float(i), 0.0015f * float(j), 0.0f});
      edge.normals.push_back(Eigen::Vector3f::UnitZ());
      edge.xyz.push_back({0.0f, 0.0015f * float(j), 0.0015f * float(i)});
      edge.normals.push_back(Eigen::Vector3f::UnitX());
    }
  const auto worst = [&](const PointCloud& smoothed) {
    double moved = 0;
    for (std::size_t i = 0; i < edge.size(); ++i)
      moved = std::max(moved, double((smoothed.xyz[i] - edge.xyz[i]).norm()));
    return moved;
  };
  const PointCloud rounded = perception::smoothSurface(edge, 0.009);
  const PointCloud sharp = perception::smoothSurface(edge, 0.009, 1, 45.0);
  ASSERT_EQ(sharp.size(), edge.size());
  EXPECT_GT(worst(rounded), 0.001) << "fitted across the edge, points near it move by millimetres";
  EXPECT_LT(worst(sharp), 1e-5);
  EXPECT_GT(sharp.normals[0].z(), 0.999f) << "the floor's normal comes from the floor alone";
  EXPECT_EQ(perception::smoothSurface(edge, 0.009, 1, 180.0).xyz, rounded.xyz) << "180 deg: every neighbour";
}

TEST(QualityFigures, MatchTheLatticeAnalytically) {
  const PointCloud cloud = grid(41, 0.001);
  // 2.5 mm: no lattice point lies on the circle, so float rounding cannot flip a count.
  const auto figures = perception::computeQuality(cloud, 100, 0.0025);
  // The centre point: the 100 nearest lattice offsets and those within 2.5 mm.
  std::vector<double> offsets;
  int within = 0;
  for (int i = -10; i <= 10; ++i)
    for (int j = -10; j <= 10; ++j) {
      if (i == 0 && j == 0) continue;
      const double d = 0.001 * std::hypot(i, j);
      offsets.push_back(d);
      within += d <= 0.0025;
    }
  std::sort(offsets.begin(), offsets.end());
  const double expected_mean = std::accumulate(offsets.begin(), offsets.begin() + 100, 0.0) / 100.0;
  const std::size_t centre = 20 * 41 + 20;
  EXPECT_NEAR(figures.mean_knn_distance[centre], expected_mean, 1e-6);
  EXPECT_EQ(figures.neighbours_within[centre], within);
  EXPECT_EQ(within, 20);  // 4 at 1 mm, 4 at 1.41, 4 at 2, 8 at 2.24

  // 7.5 mm holds more than K points: the count comes from a radius search,
  // and the mean must still be that of the K nearest.
  const auto dense = perception::computeQuality(cloud, 100, 0.0075);
  int within_dense = 0;
  for (const double d : offsets) within_dense += d <= 0.0075;
  ASSERT_GT(within_dense, 100);
  EXPECT_EQ(dense.neighbours_within[centre], within_dense);
  EXPECT_NEAR(dense.mean_knn_distance[centre], expected_mean, 1e-6);
}

TEST(QualityFigures, HistogramsShowMisalignmentAndAreWrittenAsCsvAndSvg) {
  // Two copies of a surface: aligned, and 2 mm apart (like two frames before optimisation).
  const PointCloud surface = grid(60, 0.002);
  PointCloud aligned = surface, misaligned = surface;
  for (const auto& p : surface.xyz) {
    aligned.xyz.push_back(p + Eigen::Vector3f(0.0005f, 0.0005f, 0.0f));
    misaligned.xyz.push_back(p + Eigen::Vector3f(0.0f, 0.0f, 0.002f));
  }
  const auto before = perception::computeQuality(misaligned), after = perception::computeQuality(aligned);
  const auto h_before = perception::histogram(before.mean_knn_distance, 0.0, 0.02, 40);
  const auto h_after = perception::histogram(after.mean_knn_distance, 0.0, 0.02, 40);
  EXPECT_LT(h_after.mean(), h_before.mean());
  const fs::path folder = fs::temp_directory_path() / "aom_quality_test";
  fs::create_directories(folder);
  perception::writeHistogramCsv((folder / "q.csv").string(), h_before, h_after);
  perception::writeHistogramSvg((folder / "q.svg").string(), h_before, h_after, "mean distance to K = 100 neighbours",
                                "metres");
  std::ifstream csv(folder / "q.csv");
  std::string header;
  std::getline(csv, header);
  EXPECT_EQ(header, "bin_start,bin_end,before,after");
  EXPECT_GT(fs::file_size(folder / "q.svg"), 1000u);
  fs::remove_all(folder);
}

/// The milk box's side and top faces as one loop would see them, in its own frame.
PointCloud loopModelOfBox() {
  std::vector<PointCloud> views;
  for (const double yaw : {0.0, 90.0, 180.0, 270.0}) {
    const test::TruthFrame f = test::frameAtYaw(yaw, "none");
    views.push_back(perception::transformed(f.object_W, f.T_W_O.inverse()));
  }
  return perception::fuseVoxelGrid(views, 0.003);
}

struct FlipCase {
  PointCloud model, loop;
  Pose3 truth;  ///< T_model_loop
};

/// The box turned over (+Z down): its second loop sees everything but the old top.
FlipCase flipCase() {
  FlipCase c;
  const PointCloud box = loopModelOfBox();
  c.model = box;
  PointCloud unseen_top_removed;
  for (std::size_t i = 0; i < box.size(); ++i)
    if (box.xyz[i].z() < 0.055f) {
      unseen_top_removed.xyz.push_back(box.xyz[i]);
      unseen_top_removed.rgb.push_back(box.rgb[i]);
    }
  Pose3 flip(Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()));
  flip.translation() = Eigen::Vector3d(0.05, -0.02, 0.0);
  c.loop = perception::transformed(unseen_top_removed, flip);
  c.truth = flip.inverse();
  return c;
}

Pose3 offPrior(const Pose3& truth, double degrees, double metres) {
  Pose3 error(Eigen::AngleAxisd(degrees * M_PI / 180, Eigen::Vector3d(0.3, 0.2, 1).normalized()));
  error.translation() = Eigen::Vector3d(metres, 0, 0);
  return error * truth;
}

TEST(InterLoopRegistration, RecoversAFlipFromAPriorOff30DegreesAnd3cm) {
  const FlipCase c = flipCase();
  test::PluginHost icp("registration: {plugin: icp_color_point_to_plane}\n");
  const auto result = perception::registerLoop(c.loop, c.model, offPrior(c.truth, 30, 0.03), icp.get<Registration>());
  ASSERT_TRUE(result.succeeded) << "fitness " << result.registration.fitness;
  EXPECT_LT(test::rotationErrorDeg(result.registration.T_target_source, c.truth), 2.0);
  EXPECT_LT(test::translationError(result.registration.T_target_source, c.truth), 0.005);
  std::cout << "fallback used: " << (result.used_global ? "yes" : "no") << "\n";
}

TEST(InterLoopRegistration, FallsBackToGlobalRegistrationWhenIcpCannotConverge) {
  const FlipCase c = flipCase();
  test::PluginHost icp("registration: {plugin: icp_color_point_to_plane}\n");
  const auto result = perception::registerLoop(c.loop, c.model, offPrior(c.truth, 70, 0.06), icp.get<Registration>());
  EXPECT_TRUE(result.used_global);
  ASSERT_TRUE(result.succeeded) << "fitness " << result.registration.fitness;
  EXPECT_LT(test::rotationErrorDeg(result.registration.T_target_source, c.truth), 2.0);
  EXPECT_LT(test::translationError(result.registration.T_target_source, c.truth), 0.005);
}

// A can (radius 33 mm, 102 mm tall) seen upright in loop 1: its side and top.
// Put on its top for loop 2, the top rests on the table at z = 0.
PointCloud canSideAndTop() {
  PointCloud can;
  const double radius = 0.033, height = 0.102;
  for (int a = 0; a < 360; a += 3)
    for (int k = 0; k <= 50; ++k) {
      const double phi = a * M_PI / 180;
      can.xyz.emplace_back(float(radius * std::cos(phi)), float(radius * std::sin(phi)), float(0.005 + k * 0.00194));
    }
  for (double x = -radius; x <= radius; x += 0.003)
    for (double y = -radius; y <= radius; y += 0.003)
      if (std::hypot(x, y) < radius) can.xyz.emplace_back(float(x), float(y), float(height));
  can.rgb.assign(can.xyz.size(), Rgb{200, 30, 30});
  return can;
}

TEST(InterLoopLevelling, PutsASupportFaceThatStandsOffTheTableBackOnIt) {
  const PointCloud model = canSideAndTop();
  Pose3 T_L_M(Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()));  // upside down
  T_L_M.translation() = Eigen::Vector3d(0.02, -0.01, 0.102);        // the top on the table
  const Pose3 truth = T_L_M.inverse();                              // T_M_L
  EXPECT_NEAR(perception::supportHeightAboveTable(model, truth), 0.0, 0.0005);

  Pose3 slid = Pose3::Identity();
  slid.translation().z() = 0.0065;  // ICP slid it 6.5 mm up along the axis
  const Pose3 off = (slid * T_L_M).inverse();
  const double height = perception::supportHeightAboveTable(model, off);
  EXPECT_NEAR(height, 0.0065, 0.0005);
  const Pose3 levelled = perception::levelledOnTable(off, height);
  EXPECT_LT(test::translationError(levelled, truth), 0.0005);
  EXPECT_LT(test::rotationErrorDeg(levelled, truth), 1e-6);
}

TEST(PlanarMotion, ATiltedPoseBecomesTheTurnAboutTheNormalWithThePivotsShiftAlongTheTable) {
  const Eigen::Vector3d pivot(0.1, -0.05, 0.04);
  Pose3 planar = Pose3::Identity();  // 30 deg about the table normal through the pivot, then 2 cm along x
  planar.linear() = Eigen::AngleAxisd(30.0 * M_PI / 180.0, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  planar.translation() = pivot - planar.linear() * pivot + Eigen::Vector3d(0.02, 0.0, 0.0);
  // Registration's version: tilted 2 deg about a horizontal axis through the pivot and lifted 3 mm.
  Pose3 tilt = Pose3::Identity();
  tilt.linear() = Eigen::AngleAxisd(2.0 * M_PI / 180.0, Eigen::Vector3d(1, 1, 0).normalized()).toRotationMatrix();
  tilt.translation() = planar * pivot - tilt.linear() * (planar * pivot) + Eigen::Vector3d(0, 0, 0.003);
  const Pose3 projected = perception::planarMotion(tilt * planar, pivot);
  // The yaw of a tilted rotation differs from the untilted one in second order of the tilt (~0.02 deg at 2 deg).
  EXPECT_LT(test::rotationErrorDeg(projected, planar), 0.05);
  EXPECT_LT((projected * pivot - planar * pivot).norm(), 1e-9) << "the pivot lands where the pose put it, at its height";
  EXPECT_NEAR(projected.linear()(2, 2), 1.0, 1e-12);
  const Pose3 again = perception::planarMotion(projected, pivot);
  EXPECT_LT((again.matrix() - projected.matrix()).norm(), 1e-12) << "a planar motion is its own projection";
}

}  // namespace
