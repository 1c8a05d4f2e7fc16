// Real Kinect frames (../shared/data/real, PCL's test data; BSD licence, credit
// the Point Cloud Library): import, the table plane, the segmentation of the box
// in the floor scene, the check of a wrong calibration. Skipped when the data
// is absent.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include <opencv2/imgcodecs.hpp>

#include "aom/recording/recording.hpp"
#include "aom/scene/frame_sources.hpp"
#include "aom/scene/table_frame.hpp"
#include "aom/scene/table_plane.hpp"
#include "shared_data.hpp"
#include "test_support.hpp"

namespace aom::test {
namespace {
namespace fs = std::filesystem;

fs::path grabberSequence() { return sharedDataFolder() / "real" / "pcl_grabber_sequence"; }
const char* kFirstFrame = "frame_20121214T142255.814212";

#define REQUIRE_REAL_DATA()                                                                                       \
  if (!fs::is_directory(grabberSequence()))                                                                       \
  GTEST_SKIP() << "../shared/data absent (" << grabberSequence().string() << "): set AOM_SHARED_DATA to run this test"

std::string pcd(const char* frame = kFirstFrame) { return (grabberSequence() / "pcd" / (std::string(frame) + ".pcd")).string(); }

void expectKinectIntrinsics(const Intrinsics& K) {
  EXPECT_EQ(K.width, 640);
  EXPECT_EQ(K.height, 480);
  EXPECT_LT(std::abs(K.fx - 525.0) / 525.0, 0.005) << K.fx;
  EXPECT_LT(std::abs(K.fy - 525.0) / 525.0, 0.005) << K.fy;
  EXPECT_NEAR(K.cx, 320.0, 3.2);  // within 0.5 % of the width too
  EXPECT_NEAR(K.cy, 240.0, 2.4);
}

TEST(RealFrames, ImportsTheKinectPcdFramesInStampOrderWithTheIntrinsicsOfTheirGrid) {
  REQUIRE_REAL_DATA();
  const TempFolder out("import_pcd");
  const CommandResult r = runAom("import " + (grabberSequence() / "pcd").string() + " --out " + (out.path() / "rec").string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const recording::Reader reader((out.path() / "rec").string());
  ASSERT_EQ(reader.frameCount(), 3u);
  expectKinectIntrinsics(reader.intrinsics());
  // Frame 0's depth is the first cloud's z to the 0.2 mm step of the 16-bit layout.
  const scene::OrganisedCloud cloud = scene::readOrganisedPcd(pcd());
  const RgbdFrame frame = reader.frame(0);
  std::size_t both = 0, far = 0;
  for (std::size_t i = 0; i < cloud.xyz.size(); ++i) {
    if (!std::isfinite(cloud.xyz[i].z()) || !std::isfinite(frame.depth[i])) continue;
    ++both;
    far += std::abs(frame.depth[i] - cloud.xyz[i].z()) > 1.0e-4f;
  }
  EXPECT_GT(both, 250000u);
  EXPECT_EQ(far, 0u);
  // The stamps in the names: 0.254 s and 0.518 s after the first.
  const auto rgb = recording::readFileList((out.path() / "rec" / "rgb.txt").string());
  ASSERT_EQ(rgb.size(), 3u);
  EXPECT_NEAR(rgb[1].stamp, 0.254471, 1e-6);
  EXPECT_NEAR(rgb[2].stamp, 0.518183, 1e-6);
}

TEST(RealFrames, ImportsTheTiffPairsWithIntrinsicsFromTheCloudOfTheSameCamera) {
  REQUIRE_REAL_DATA();
  const TempFolder out("import_tiff");
  const std::string tiff = (grabberSequence() / "tiff").string(), rec = (out.path() / "rec").string();
  const CommandResult without = runAom("import " + tiff + " --out " + rec);
  EXPECT_EQ(without.exit_code, 2);
  EXPECT_NE(without.err.find("TIFF pairs do not carry their intrinsics; give --fx --fy --cx --cy, or --intrinsics FILE"),
            std::string::npos)
      << without.err;
  const CommandResult r = runAom("import " + tiff + " --intrinsics " + pcd() + " --out " + rec);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const recording::Reader reader(rec);
  ASSERT_EQ(reader.frameCount(), 3u);
  expectKinectIntrinsics(reader.intrinsics());
  // The TIFF depth (16-bit mm) is the same measurement as the cloud's z: within 1 mm wherever both have one.
  const scene::OrganisedCloud cloud = scene::readOrganisedPcd(pcd());
  const RgbdFrame frame = reader.frame(0);
  std::size_t both = 0, far = 0, only_cloud = 0;
  for (std::size_t i = 0; i < cloud.xyz.size(); ++i) {
    const bool in_cloud = std::isfinite(cloud.xyz[i].z()), in_tiff = std::isfinite(frame.depth[i]);
    only_cloud += in_cloud && !in_tiff;
    if (!in_cloud || !in_tiff) continue;
    ++both;
    far += std::abs(frame.depth[i] - cloud.xyz[i].z()) > 1.0e-3f;
  }
  EXPECT_GT(both, 250000u);
  EXPECT_LT(double(far) / double(both), 0.001);
  EXPECT_LT(only_cloud, both / 100);
}

struct PlaneCase {
  std::string file;  ///< relative to ../shared/data/real
  double min_share;  ///< measured share minus a margin (see the comment below)
};

class RealTablePlane : public ::testing::TestWithParam<PlaneCase> {};

// Measured: the three Kinect frames 72.7 %, 72.5 %, 72.5 % of their pixels
// with depth within 1 cm of the floor (RMS 2.3-2.9 mm, camera 0.71 m above it,
// seen at 44-45 deg); the stereo mug scene 59.1 % (RMS 1.0 mm, 0.53 m, 52 deg).
// The floor or table fills most of each view, so a plane below 65 % / 52 %
// would be another plane or a broken fit.
TEST_P(RealTablePlane, IsTheLargestPlaneFacingTheCameraAndFitsItsInliers) {
  REQUIRE_REAL_DATA();
  const fs::path path = sharedDataFolder() / "real" / GetParam().file;
  const scene::OrganisedCloud cloud = scene::readOrganisedPcd(path.string());
  const RgbdFrame frame = scene::frameFromCloud(cloud, scene::fitIntrinsics(cloud).K);
  const scene::TablePlane plane = scene::estimateTablePlane(frame);
  EXPECT_GT(plane.inlier_share, GetParam().min_share);
  EXPECT_LT(plane.inlier_share, 0.95);  // the objects are not plane
  EXPECT_LT(plane.rms_mm, 4.0);
  // Facing the camera: the normal points back towards it, within 60 deg of the line of sight, and up in the
  // image (the camera looks down at the floor or table: image y is down).
  EXPECT_GT(plane.normal_C.dot(-plane.centre_C.normalized()), std::cos(60.0 * M_PI / 180.0));
  EXPECT_LT(plane.normal_C.y(), -0.5);
  EXPECT_GT(plane.distance, 0.3);
  EXPECT_LT(plane.distance, 1.5);
  // Every inlier lies within the 1 cm band; the same frame gives the same plane (RANSAC seeded).
  for (std::size_t k = 0; k < plane.inliers.size(); k += 997) {
    const auto i = plane.inliers[k];
    const int w = frame.intrinsics.width;
    EXPECT_LE(std::abs(plane.height(frame.intrinsics.backProject(i % w, i / w, frame.depth[std::size_t(i)]))), 0.01);
  }
  const scene::TablePlane again = scene::estimateTablePlane(frame);
  EXPECT_EQ(again.inliers, plane.inliers);
  EXPECT_EQ(again.normal_C, plane.normal_C);
}

INSTANTIATE_TEST_SUITE_P(
    EachRealFrame, RealTablePlane,
    ::testing::Values(PlaneCase{"pcl_grabber_sequence/pcd/frame_20121214T142255.814212.pcd", 0.65},
                      PlaneCase{"pcl_grabber_sequence/pcd/frame_20121214T142256.068683.pcd", 0.65},
                      PlaneCase{"pcl_grabber_sequence/pcd/frame_20121214T142256.332395.pcd", 0.65},
                      PlaneCase{"table_scene_mug_stereo_textured.pcd", 0.52}),
    [](const auto& info) { return "frame" + std::to_string(info.index); });

/// Pixels of the image rectangle [u0, u1] x [v0, v1] (inclusive) that have depth, and how many the mask covers.
struct Coverage {
  std::size_t pixels = 0, covered = 0;
  double share() const { return pixels ? double(covered) / double(pixels) : 0.0; }
};
Coverage coverage(const cv::Mat& mask, const scene::OrganisedCloud& cloud, int u0, int v0, int u1, int v1) {
  Coverage c;
  for (int v = v0; v <= v1; ++v)
    for (int u = u0; u <= u1; ++u) {
      if (!std::isfinite(cloud.xyz[std::size_t(v) * cloud.width + u].z())) continue;
      ++c.pixels;
      c.covered += mask.at<std::uint8_t>(v, u) != 0;
    }
  return c;
}

// The box and the laptop of the floor scene, hand-measured on the first frame's
// colour image (rgb/000000.png of its import, viewed 3x enlarged with a 10 px grid):
// the box's top and front faces cover u 378-500, v 176-312 (a rotated box), and the
// rectangle u 400-450, v 200-290 lies inside them; the laptop lid covers u 135-372,
// v 150-318, and u 150-360, v 165-300 lies inside it. The segmenter is aimed at the
// box by `--at 425,245` (a pixel inside it); its mask must cover the box's rectangle
// and leave the laptop's alone.
TEST(RealFrames, SegmentsTheBoxInTheFloorSceneAndNotTheLaptopBesideIt) {
  REQUIRE_REAL_DATA();
  const TempFolder out("segment_box");
  const CommandResult r = runAom("segment " + pcd() + " --at 425,245 --out " + out.path().string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  for (const char* file : {"segmentation.png", "table.yaml", "mask.png", "segmentation.txt"})
    EXPECT_TRUE(fs::exists(out.path() / file)) << file;
  const cv::Mat mask = cv::imread((out.path() / "mask.png").string(), cv::IMREAD_UNCHANGED);
  ASSERT_EQ(mask.cols, 640);
  const scene::OrganisedCloud cloud = scene::readOrganisedPcd(pcd());
  const Coverage box = coverage(mask, cloud, 400, 200, 450, 290), laptop = coverage(mask, cloud, 150, 165, 360, 300);
  std::printf("mask covers %zu of %zu box pixels, %zu of %zu laptop pixels\n", box.covered, box.pixels, laptop.covered,
              laptop.pixels);
  EXPECT_GT(box.pixels, 4000u);
  EXPECT_GT(laptop.pixels, 25000u);
  EXPECT_GT(box.share(), 0.95) << box.covered << " of " << box.pixels;
  EXPECT_LT(laptop.share(), 0.01) << laptop.covered << " of " << laptop.pixels;
  // Nothing far outside the box's extent: the mask stays within its hand-measured bounds plus 10 px.
  std::size_t outside = 0, inside = 0;
  for (int v = 0; v < mask.rows; ++v)
    for (int u = 0; u < mask.cols; ++u) {
      if (!mask.at<std::uint8_t>(v, u)) continue;
      (u >= 368 && u <= 510 && v >= 166 && v <= 322 ? inside : outside)++;
    }
  std::printf("mask pixels within the box's bounds %zu, outside %zu\n", inside, outside);
  EXPECT_LT(double(outside), 0.01 * double(inside)) << outside << " mask pixels outside the box's bounds";
  // The laptop is outlined as another object, and the box was chosen as the nearest to the workspace centre.
  const std::string summary = readFile(out.path() / "segmentation.txt");
  EXPECT_NE(summary.find("chosen as the cluster nearest the workspace centre"), std::string::npos) << summary;
  EXPECT_NE(summary.find("other objects above the table"), std::string::npos) << summary;
}

TEST(RealFrames, WithoutAimTheObjectNearestTheImageCentreIsTheOriginAndIsSegmented) {
  REQUIRE_REAL_DATA();
  const TempFolder out("segment_centre");
  const CommandResult r = runAom("segment " + pcd() + " --out " + out.path().string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const cv::Mat mask = cv::imread((out.path() / "mask.png").string(), cv::IMREAD_UNCHANGED);
  const scene::OrganisedCloud cloud = scene::readOrganisedPcd(pcd());
  EXPECT_GT(coverage(mask, cloud, 150, 165, 360, 300).share(), 0.95);  // the laptop (nearest the centre)
  EXPECT_LT(coverage(mask, cloud, 400, 200, 450, 290).share(), 0.01);
}

/// A calibration off by `degrees` of tilt about the table's y axis through `pivot_W` (on the table, so the
/// table there stays put) and raised by `lift_m`: what a slightly wrong camera.yaml looks like.
Pose3 perturbed(const Pose3& T_W_C, const Eigen::Vector3d& pivot_W, double degrees, double lift_m) {
  Pose3 change = Pose3::Identity();
  change.linear() = Eigen::AngleAxisd(degrees * M_PI / 180.0, Eigen::Vector3d::UnitY()).toRotationMatrix();
  change.translation() = pivot_W - change.linear() * pivot_W + Eigen::Vector3d(0, 0, lift_m);
  return change * T_W_C;
}

TEST(RealFrames, ACalibrationThreeDegreesOffIsFlaggedWithItsAngleAndOffset) {
  REQUIRE_REAL_DATA();
  const TempFolder out("calibration_check");
  const scene::OrganisedCloud cloud = scene::readOrganisedPcd(pcd());
  const RgbdFrame frame = scene::frameFromCloud(cloud, scene::fitIntrinsics(cloud).K);
  const scene::TablePlane plane = scene::estimateTablePlane(frame);
  const Pose3 truth = scene::tableFrameFromData(frame, plane, scene::objectsAbovePlane(frame, plane, {})).T_W_C;
  Eigen::Vector3d pivot = truth * plane.centre_C;  // the middle of the floor seen
  pivot.z() = 0.0;

  recording::CameraFile camera;
  camera.T_W_C = perturbed(truth, pivot, 3.0, 0.0);
  recording::writeCameraFile((out.path() / "tilted.yaml").string(), camera);
  const CommandResult r = runAom("segment " + pcd() + " --calibration " + (out.path() / "tilted.yaml").string() +
                                 " --out " + (out.path() / "tilted").string());
  EXPECT_NE(r.err.find("differ by 3.00 deg"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("more than 2 deg or 5 mm"), std::string::npos) << r.err;
  const std::string table = readFile(out.path() / "tilted" / "table.yaml");
  EXPECT_NE(table.find("agrees: false"), std::string::npos) << table;

  // The library's figures: 1 deg and 3 mm pass, 3 deg or 8 mm do not.
  EXPECT_TRUE(scene::checkCalibration(frame, plane, truth).agrees);
  EXPECT_LT(scene::checkCalibration(frame, plane, truth).angle_deg, 1e-6);
  const scene::CalibrationCheck small = scene::checkCalibration(frame, plane, perturbed(truth, pivot, 1.0, 0.003));
  EXPECT_TRUE(small.agrees) << small.message;
  EXPECT_NEAR(small.angle_deg, 1.0, 1e-6);
  EXPECT_NEAR(small.offset_mm, 3.0, 0.05);
  const scene::CalibrationCheck lifted = scene::checkCalibration(frame, plane, perturbed(truth, pivot, 0.0, 0.008));
  EXPECT_FALSE(lifted.agrees) << lifted.message;
  EXPECT_NEAR(lifted.offset_mm, 8.0, 0.01);
  const scene::CalibrationCheck tilted = scene::checkCalibration(frame, plane, perturbed(truth, pivot, 3.0, 0.0));
  EXPECT_FALSE(tilted.agrees);
  EXPECT_NEAR(tilted.angle_deg, 3.0, 1e-6);

  // aom import with the tilted calibration warns too, and keeps the given pose.
  const CommandResult imported = runAom("import " + pcd() + " --calibration " + (out.path() / "tilted.yaml").string() +
                                        " --out " + (out.path() / "rec").string());
  ASSERT_EQ(imported.exit_code, 0) << imported.err;
  EXPECT_NE(imported.err.find("warning: the calibration's table and the plane found in the data differ by 3.00 deg"),
            std::string::npos)
      << imported.err;
  const Pose3 kept = recording::readCameraFile((out.path() / "rec" / "camera.yaml").string()).T_W_C;
  EXPECT_LT((kept.matrix() - camera.T_W_C.matrix()).cwiseAbs().maxCoeff(), 1e-9);
}

// One real frame, no actions: the replay's pushes fail, and the run keeps the
// frame's points as model.ply and says so; its first frame is shown.
TEST(RealFrames, AOneFrameRunKeepsItsPointsAsTheModelAndShowsTheSegmentation) {
  REQUIRE_REAL_DATA();
  const TempFolder out("one_frame_run");
  const std::string rec = (out.path() / "rec").string(), run = (out.path() / "run").string();
  ASSERT_EQ(runAom("import " + pcd() + " --out " + rec).exit_code, 0);
  const CommandResult r = runAom("run configs/replay.yaml --set camera.recording=" + rec + " --out " + run);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string log = readFile(fs::path(run) / "aom.log");
  EXPECT_NE(log.find("model.ply holds the 1 frame(s) that loop kept"), std::string::npos) << log;
  EXPECT_GT(fs::file_size(fs::path(run) / "model.ply"), 100000u);
  EXPECT_TRUE(fs::exists(fs::path(run) / "segmentation.png"));
  const std::string table = readFile(fs::path(run) / "table.yaml");
  EXPECT_NE(table.find("agrees: true"), std::string::npos) << table;  // the import's own table
  EXPECT_NE(log.find("first frame: object: "), std::string::npos);
}

}  // namespace
}  // namespace aom::test
