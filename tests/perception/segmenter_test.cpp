// table_cluster against the simulated world's ground truth.
#include <chrono>

#include <gtest/gtest.h>

#include <aom/segmenter.hpp>

#include "perception_support.hpp"
#include "plugin_host.hpp"

namespace {

using namespace aom;
using test::PluginHost;

const char* const kTableCluster = "segmenter: {plugin: table_cluster}\n";

bool insideBox(const Eigen::Vector3f& p_W, const Pose3& T_W_O, double margin) {
  const Eigen::Vector3d p = T_W_O.inverse() * p_W.cast<double>();
  return std::abs(p.x()) < 0.064 + margin && std::abs(p.y()) < 0.1285 + margin && std::abs(p.z()) < 0.0595 + margin;
}

TEST(TableCluster, FindsTheMilkBoxWithItsPixelsNormalsAndColours) {
  const test::TruthFrame truth = test::frameAtYaw(20.0, "kinect_v1");
  PluginHost host(kTableCluster);
  const auto start = std::chrono::steady_clock::now();
  const Segmentation result = host.get<Segmenter>().segment(truth.frame);
  std::cout << "table_cluster: " << result.object_W.size() << " points in "
            << std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count() << " ms\n";
  ASSERT_TRUE(result.found) << result.reason;
  ASSERT_TRUE(result.object_W.hasNormals() && result.object_W.hasColors() && result.object_W.hasPixels());
  std::size_t inside = 0;
  for (const auto& p : result.object_W.xyz) inside += insideBox(p, truth.T_W_O, 0.01);
  EXPECT_GT(double(inside) / double(result.object_W.size()), 0.98) << "points on the box, 1 cm tolerance";
  // Recall: the object pixels of ground truth (above the table, near the box) are in the mask.
  std::size_t found = 0, total = 0;
  for (std::size_t i = 0; i < truth.object_W.size(); ++i) {
    if (!insideBox(truth.object_W.xyz[i], truth.T_W_O, 0.0)) continue;
    ++total;
    found += result.mask.data[std::size_t(truth.object_W.pixel[i])];
  }
  ASSERT_GT(total, 5000u);
  EXPECT_GT(double(found) / double(total), 0.97) << found << " of " << total;
  // Normals on the top face point up.
  std::vector<double> top_angles;
  for (std::size_t i = 0; i < result.object_W.size(); ++i) {
    const Eigen::Vector3d p = truth.T_W_O.inverse() * result.object_W.xyz[i].cast<double>();
    if (p.z() > 0.055 && std::abs(p.x()) < 0.05 && std::abs(p.y()) < 0.11)
      top_angles.push_back(std::acos(std::clamp(double(result.object_W.normals[i].z()), -1.0, 1.0)) * 180 / M_PI);
  }
  ASSERT_GT(top_angles.size(), 500u);
  std::nth_element(top_angles.begin(), top_angles.begin() + long(top_angles.size() / 2), top_angles.end());
  EXPECT_LT(top_angles[top_angles.size() / 2], 10.0) << "median normal angle on the top face, deg";
  // The centroid of the visible surface lies towards the camera from the box centre.
  EXPECT_LT((result.centroid_W - truth.T_W_O.translation()).head<2>().norm(), 0.07);
}

TEST(TableCluster, NoDepthOrNoObjectIsANamedObjectLostResult) {
  test::TruthFrame truth = test::frameAtYaw(0.0, "none");
  PluginHost host(kTableCluster);
  RgbdFrame empty = truth.frame;
  std::fill(empty.depth.begin(), empty.depth.end(), NAN);
  const Segmentation none = host.get<Segmenter>().segment(empty);
  EXPECT_FALSE(none.found);
  EXPECT_EQ(none.reason.rfind("object lost: ", 0), 0u) << none.reason;

  // Only the table in the crop: the object stands far from where we look.
  PluginHost elsewhere("segmenter: {plugin: table_cluster, start_position: [0.45, -0.3], workspace_radius: 0.1}\n");
  const Segmentation table_only = elsewhere.get<Segmenter>().segment(truth.frame);
  EXPECT_FALSE(table_only.found);
  EXPECT_FALSE(table_only.reason.empty());
}

}  // namespace

namespace {

TEST(TableCluster, ThePclMethodFindsTheSameObject) {
  const aom::test::TruthFrame truth = aom::test::frameAtYaw(20.0, "kinect_v1");
  aom::test::PluginHost organised(kTableCluster), pcl("segmenter: {plugin: table_cluster, method: pcl}\n");
  const aom::Segmentation a = organised.get<aom::Segmenter>().segment(truth.frame),
                          b = pcl.get<aom::Segmenter>().segment(truth.frame);
  ASSERT_TRUE(a.found && b.found);
  std::size_t common = 0;
  for (std::size_t i = 0; i < a.mask.data.size(); ++i) common += a.mask.data[i] && b.mask.data[i];
  EXPECT_GT(double(common), 0.97 * double(std::max(a.object_W.size(), b.object_W.size())));
}

}  // namespace
