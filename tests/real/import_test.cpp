// aom import on folders the tests write themselves: a TUM RGB-D layout of an
// exactly rendered table-top scene, and the bad inputs that must be refused
// with a message naming the file, the problem and the fix.
#include <gtest/gtest.h>

#include <filesystem>

#include <opencv2/imgcodecs.hpp>

#include "aom/recording/recording.hpp"
#include "aom/scene/import.hpp"
#include "aom/scene/frame_sources.hpp"
#include "aom/scene/scene_objects.hpp"
#include "aom/scene/table_frame.hpp"
#include "aom/scene/table_plane.hpp"
#include "synthetic_scene.hpp"
#include "test_support.hpp"

namespace aom::test {
namespace {
namespace fs = std::filesystem;

void expectHas(const std::string& text, const std::string& part) {
  EXPECT_NE(text.find(part), std::string::npos) << "expected '" << part << "' in:\n" << text;
}

TEST(TumImport, ATumFolderBecomesARecordingWithTheNamedCameraAndTheTableFoundInIt) {
  const TempFolder folder("tum_import");
  SyntheticScene scene = SyntheticScene::looking(0.6, 0.7);
  scene.K = scene::tumCamera("fr1");  // rendered with the camera it is imported as
  scene.writeTum(folder.path() / "tum", 3);
  const std::string rec = (folder.path() / "rec").string();
  const CommandResult missing = runAom("import " + (folder.path() / "tum").string() + " --out " + rec);
  EXPECT_EQ(missing.exit_code, 2);
  expectHas(missing.err, "a TUM folder does not carry its intrinsics; give --tum-camera fr1, fr2 or fr3");

  const CommandResult r = runAom("import " + (folder.path() / "tum").string() + " --tum-camera fr1 --out " + rec);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const recording::Reader reader(rec);
  ASSERT_EQ(reader.frameCount(), 3u);
  EXPECT_DOUBLE_EQ(reader.intrinsics().fx, 517.3);
  EXPECT_DOUBLE_EQ(reader.intrinsics().cy, 255.3);
  // Stamps relative to the first colour image, paired with the depth 10 ms later.
  const auto rgb = recording::readFileList(rec + "/rgb.txt");
  EXPECT_NEAR(rgb[2].stamp, 2.0, 1e-6);
  // The depth round-trips at its 0.2 mm step.
  const RgbdFrame truth = scene.frame(), frame = reader.frame(1);
  for (std::size_t i = 0; i < truth.depth.size(); i += 101)
    if (std::isfinite(truth.depth[i])) EXPECT_NEAR(frame.depth[i], truth.depth[i], 1.01e-4);

  // T_W_C from the table in the data: z up through the camera height (0.6 m), x away from the camera, the
  // origin under the box (it stands at the table origin of the scene, nearest the image centre).
  const Pose3& T = reader.camera().T_W_C;
  EXPECT_NEAR(T.translation().z(), 0.6, 1e-3);
  // The origin lies under the centroid of the box's visible faces (front and top), up to its half-depth of
  // 5 cm nearer the camera than the box's centre 0.7 m away.
  EXPECT_GT(T.translation().head<2>().norm(), 0.65);
  EXPECT_LT(T.translation().head<2>().norm(), 0.70);
  const Eigen::Vector3d up_C = T.linear().transpose() * Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d true_up_C = scene.T_W_C.linear().transpose() * Eigen::Vector3d::UnitZ();
  EXPECT_LT(std::acos(std::min(1.0, up_C.dot(true_up_C))) * 180 / M_PI, 0.05);
  EXPECT_LT(T.translation().x(), -0.5);  // the camera stands on -x: x points away from it
  EXPECT_NEAR(T.translation().y(), 0.0, 1e-3);
}

TEST(TumImport, TheTablePlaneOfAnExactSceneIsItsTrueTable) {
  const SyntheticScene scene = SyntheticScene::looking(0.8, 0.6);
  const RgbdFrame frame = scene.frame();
  const scene::TablePlane plane = scene::estimateTablePlane(frame);
  const Eigen::Vector3d true_up_C = scene.T_W_C.linear().transpose() * Eigen::Vector3d::UnitZ();
  EXPECT_LT(std::acos(std::min(1.0, plane.normal_C.dot(true_up_C))) * 180 / M_PI, 1e-3);
  EXPECT_NEAR(plane.distance, 0.8, 1e-5);
  EXPECT_LT(plane.rms_mm, 0.2);  // exact table; the box's sides within the 1 cm band above it add 0.1 mm
  const auto objects = scene::objectsAbovePlane(frame, plane, {});
  ASSERT_EQ(objects.size(), 1u);
  EXPECT_NEAR(objects[0].top_m, 0.12, 1e-3);
  EXPECT_TRUE(scene::checkCalibration(frame, plane, scene.T_W_C).agrees);
}

TEST(ImportErrors, AnUnorganisedCloudIsRefusedNamingTheFileAndTheFix) {
  const TempFolder folder("import_unorganised");
  const fs::path cloud = folder.path() / "scan.pcd";
  writeAsciiPcd(cloud, 64 * 48, 1, projectiveCloud(64, 48));
  const CommandResult r = runAom("import " + cloud.string() + " --out " + (folder.path() / "rec").string());
  EXPECT_EQ(r.exit_code, 2);
  expectHas(r.err, cloud.string() + ": an unorganised point cloud (WIDTH 3072, HEIGHT 1): aom import needs an organised cloud");
  EXPECT_FALSE(fs::exists(folder.path() / "rec" / "camera.yaml"));
}

TEST(ImportErrors, CloudsOfDifferentSizesInOneFolderAreRefused) {
  const TempFolder folder("import_sizes");
  const SyntheticScene scene = SyntheticScene::looking(0.6, 0.7);
  const RgbdFrame frame = scene.frame();
  std::vector<Eigen::Vector3f> points;
  for (int v = 0; v < frame.intrinsics.height; ++v)
    for (int u = 0; u < frame.intrinsics.width; ++u) {
      const float z = frame.depthAt(u, v);
      points.push_back(frame.intrinsics.backProject(u, v, z).cast<float>());
    }
  writeAsciiPcd(folder.path() / "a.pcd", 640, 480, points);
  writeAsciiPcd(folder.path() / "b.pcd", 64, 48, projectiveCloud(64, 48));
  const CommandResult r = runAom("import " + folder.path().string() + " --out " + (folder.path() / "rec").string());
  EXPECT_EQ(r.exit_code, 2);
  expectHas(r.err, (folder.path() / "b.pcd").string() + ": 64 x 48 points but the first frame is 640 x 480");
}

TEST(ImportErrors, TheIntrinsicsOfTheGridAreFittedExactlyAndANonProjectiveCloudIsRefused) {
  const TempFolder folder("import_grid");
  writeAsciiPcd(folder.path() / "grid.pcd", 64, 48, projectiveCloud(64, 48));
  const scene::IntrinsicsFit fit = scene::fitIntrinsics(scene::readOrganisedPcd((folder.path() / "grid.pcd").string()));
  EXPECT_NEAR(fit.K.fx, 64.0, 1e-3);
  EXPECT_NEAR(fit.K.cx, 32.0, 1e-3);
  EXPECT_NEAR(fit.K.cy, 24.0, 1e-3);
  std::vector<Eigen::Vector3f> bent = projectiveCloud(64, 48);
  for (auto& p : bent) p.x() += 0.5f * p.y() * p.y();  // not a pinhole image of its grid
  writeAsciiPcd(folder.path() / "bent.pcd", 64, 48, bent);
  const std::string error =
      errorOf([&] { scene::fitIntrinsics(scene::readOrganisedPcd((folder.path() / "bent.pcd").string())); });
  expectHas(error, "bent.pcd: the points are not a pinhole projection of the grid");
  expectHas(error, "give the intrinsics (--fx --fy --cx --cy or --intrinsics FILE)");
}

TEST(ImportErrors, MissingDepthIsRefusedForTiffPairsAndTumFolders) {
  const TempFolder folder("import_missing_depth");
  fs::create_directories(folder.path() / "tiff");
  cv::imwrite((folder.path() / "tiff" / "frame_20121214T142255.814212_rgb.tiff").string(), cv::Mat(48, 64, CV_8UC3, cv::Scalar(1, 2, 3)));
  const CommandResult tiff = runAom("import " + (folder.path() / "tiff").string() + " --fx 64 --fy 64 --cx 32 --cy 24 --out " +
                                    (folder.path() / "rec1").string());
  EXPECT_EQ(tiff.exit_code, 2);
  expectHas(tiff.err, "frame_20121214T142255.814212_depth.tiff: missing: the colour image");

  const SyntheticScene scene = SyntheticScene::looking(0.6, 0.7);
  scene.writeTum(folder.path() / "tum", 2, /*with_depth_list=*/false);
  const CommandResult tum = runAom("import " + (folder.path() / "tum").string() + " --tum-camera fr2 --out " +
                                   (folder.path() / "rec2").string());
  EXPECT_EQ(tum.exit_code, 2);
  expectHas(tum.err, "depth.txt: missing: a TUM folder with rgb.txt needs depth.txt");

  scene.writeTum(folder.path() / "tum3", 2);
  fs::remove(folder.path() / "tum3" / "depth" / "1305031103.100000.png");
  const CommandResult gone = runAom("import " + (folder.path() / "tum3").string() + " --tum-camera fr3 --out " +
                                    (folder.path() / "rec3").string());
  EXPECT_EQ(gone.exit_code, 2);
  expectHas(gone.err, "1305031103.100000.png: missing: the depth image listed for");
}

TEST(ImportErrors, ATiffPairOfTwoSizesIsRefused) {
  const TempFolder folder("import_tiff_sizes");
  cv::imwrite((folder.path() / "f_rgb.tiff").string(), cv::Mat(48, 64, CV_8UC3, cv::Scalar(1, 2, 3)));
  cv::imwrite((folder.path() / "f_depth.tiff").string(), cv::Mat(24, 32, CV_16U, cv::Scalar(1000)));
  const CommandResult r = runAom("import " + folder.path().string() + " --fx 64 --fy 64 --cx 32 --cy 24 --out " +
                                 (folder.path() / "rec").string());
  EXPECT_EQ(r.exit_code, 2);
  expectHas(r.err, "f_depth.tiff: depth is 32 x 24 but its colour image");
}

TEST(ImportErrors, PartialIntrinsicsAndAFullOutputFolderAreRefused) {
  const TempFolder folder("import_options");
  const SyntheticScene scene = SyntheticScene::looking(0.6, 0.7);
  scene.writeTum(folder.path() / "tum", 1);
  const CommandResult partial = runAom("import " + (folder.path() / "tum").string() + " --fx 500 --out " +
                                       (folder.path() / "rec").string());
  EXPECT_EQ(partial.exit_code, 2);
  expectHas(partial.err, "--fx --fy --cx --cy: give all four or none");
  const CommandResult full = runAom("import " + (folder.path() / "tum").string() + " --tum-camera fr1 --out " +
                                    (folder.path() / "tum").string());
  EXPECT_EQ(full.exit_code, 2);
  expectHas(full.err, "exists and is not an empty folder");
}

}  // namespace
}  // namespace aom::test
