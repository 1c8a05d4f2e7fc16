// aom calibrate --sheets: the camera's pose from plain white sheets of known
// size lying at known places. The frames are rendered by the simulation's own
// renderer and Kinect v1 model (aom_sim_core: the table, three random printed
// sheets as distractors, the landmark sheets of decor.cpp) from a camera whose
// pose only the assertions know; the pose must come back within 2 mm and 0.3 deg.
#include <fstream>
#include <random>

#include <gtest/gtest.h>

#include "aom/calibration/sheets.hpp"
#include "aom/recording/recording.hpp"
#include "decor.hpp"
#include "kinect_model.hpp"
#include "renderer.hpp"
#include "sim_camera_pose.hpp"
#include "test_support.hpp"

namespace aom::test {
namespace {
namespace fs = std::filesystem;

const std::string kLayout = "configs/boards/landmark_sheets.yaml";

std::vector<sim::LandmarkSheet> simSheets(const calibration::SheetLayout& layout) {
  std::vector<sim::LandmarkSheet> sheets;
  for (const auto& s : layout.sheets) sheets.push_back({s.centre, s.yaw_deg, s.size, layout.height});
  return sheets;
}

/// Frames of the scene as sim_kinect_v1 forms them (same shading, lateral
/// jitter, axial noise and quantisation, RGB noise and 1 px RGB-to-depth
/// offset; no edge dropouts), the true pose in T_W_C for the test only.
class SheetScene {
 public:
  SheetScene(const std::vector<sim::LandmarkSheet>& sheets, int distractors) {
    sim::DecorConfig decor;
    decor.sheets = distractors;
    decor.keep_clear_radius = 0.05;
    decor.landmark_sheets = sheets;
    std::mt19937_64 rng(11);
    for (const sim::Decor& d : sim::makeDecor(decor, rng)) renderer_.add(d.mesh, d.texture, d.color);
    renderer_.commit();
  }

  std::vector<RgbdFrame> capture(const Pose3& T_W_C, int count, bool noise) const {
    sim::KinectNoise model;
    model.enabled = noise;
    sim::FastNormal normal(5);
    const Intrinsics K;
    std::vector<RgbdFrame> frames;
    std::vector<std::uint8_t> rgb(3 * K.pixelCount(), 0);
    std::vector<float> exact(K.pixelCount(), NAN), cosine(K.pixelCount(), 0);
    const Eigen::Vector3d light = Eigen::Vector3d(-0.3, -0.2, 1.0).normalized();
    for (int v = 0; v < K.height; ++v)
      for (int u = 0; u < K.width; ++u) {
        const Eigen::Vector3d ray_C = K.backProject(u, v, 1.0);
        const Eigen::Vector3d direction = T_W_C.linear() * ray_C.normalized();
        const sim::Renderer::Hit hit = renderer_.cast(T_W_C.translation(), direction);
        if (!hit.valid()) continue;
        const std::size_t i = std::size_t(v) * K.width + u;
        exact[i] = float(hit.t / ray_C.norm());
        cosine[i] = float(std::clamp(-hit.normal_W.dot(direction), 0.0, 1.0));
        const double lambert = 0.35 + 0.65 * std::max(0.0, hit.normal_W.dot(light));
        rgb[3 * i] = std::uint8_t(std::min(255.0, hit.albedo.r * lambert));
        rgb[3 * i + 1] = std::uint8_t(std::min(255.0, hit.albedo.g * lambert));
        rgb[3 * i + 2] = std::uint8_t(std::min(255.0, hit.albedo.b * lambert));
      }
    for (int n = 0; n < count; ++n) {
      RgbdFrame frame;
      frame.intrinsics = K;
      frame.T_W_C = T_W_C;
      frame.index = std::uint64_t(n);
      frame.stamp = 0.1 * n;
      frame.depth.assign(K.pixelCount(), NAN);
      frame.rgb.assign(3 * K.pixelCount(), 0);
      for (int v = 0; v < K.height; ++v)
        for (int u = 0; u < K.width; ++u) {
          const std::size_t i = std::size_t(v) * K.width + u;
          const int su = noise ? std::clamp(int(std::lround(u + model.lateral_sigma_px * normal())), 0, K.width - 1) : u;
          const int sv = noise ? std::clamp(int(std::lround(v + model.lateral_sigma_px * normal())), 0, K.height - 1) : v;
          const std::size_t s = std::size_t(sv) * K.width + su;
          if (std::isfinite(exact[s])) frame.depth[i] = sim::measureDepth(exact[s], std::acos(cosine[s]), model, normal());
          const std::size_t c = std::size_t(v) * K.width + std::clamp(u + (noise ? model.rgb_offset_u_px : 0), 0, K.width - 1);
          for (int k = 0; k < 3; ++k)
            frame.rgb[3 * i + k] = std::uint8_t(std::clamp(
                int(std::lround(rgb[3 * c + k] + (noise ? model.rgb_sigma * normal() : 0.0))), 0, 255));
        }
      frames.push_back(std::move(frame));
    }
    return frames;
  }

 private:
  sim::Renderer renderer_;
};

struct PoseError {
  double mm, deg;
};
PoseError errorBetween(const Pose3& a, const Pose3& b) {
  const Pose3 gap = a.inverse() * b;
  return {(a.translation() - b.translation()).norm() * 1e3, Eigen::AngleAxisd(gap.linear()).angle() * 180 / M_PI};
}

/// The frames as a recording whose camera.yaml holds a wrong pose, so that
/// `aom calibrate` through replay_camera cannot pass the truth on.
fs::path recordFrames(std::vector<RgbdFrame> frames, const fs::path& folder) {
  for (auto& frame : frames) frame.T_W_C = simCameraPose(1.0, 60, 90);
  recording::Writer writer(folder.string(), "rendered landmark sheets");
  for (const auto& frame : frames) writer.addFrame(frame, nullptr);
  return folder;
}

TEST(SheetLayout, FileProblemsNameFileLineKeyAndFix) {
  TempFolder folder("sheet_layout");
  const std::string path = (folder.path() / "sheets.yaml").string();
  const auto problem = [&](const std::string& text) {
    std::ofstream(path) << text;
    return errorOf([&] { calibration::readSheetLayout(path); });
  };
  EXPECT_EQ(problem("sheets:\n  - {centre: [0, 0], size: A4}\n"),
            path + ":2: sheets: a list of at least two sheets ({centre: [x, y], yaw_deg: A, size: A4}); one rectangle "
                   "alone fits the camera in two poses half a turn apart");
  EXPECT_EQ(problem("sheets:\n  - {centre: [0, 0]}\n  - {centre: [0.3, 0], size: B7}\n"),
            path + ":3: sheets[2].size: A3, A4, A5, letter or [w, l] in metres, each in [0.05, 1.5]; got 'B7'");
  EXPECT_EQ(problem("sheets:\n  - {centre: [0, 0], colour: white}\n  - {centre: [0.3, 0]}\n"),
            path + ":2: sheets[1].colour: unknown key (a sheet has centre, yaw_deg, size)");
  EXPECT_EQ(problem("sheets:\n  - {yaw_deg: 3}\n  - {centre: [0.3, 0]}\n"),
            path + ":2: sheets[1].centre: missing: the sheet's centre [x, y] on the table, m");
  EXPECT_EQ(problem("height: thick\nsheets: []\n"),
            path + ":1: height: the sheets' surface above the table top in metres, in [0, 0.05] (paper: 0.0001); got 'thick'");
  EXPECT_EQ(problem("sheet: []\n"), path + ":1: sheet: unknown key (a sheet layout holds height, sheets)");
  const calibration::SheetLayout layout = calibration::readSheetLayout(std::string(AOM_SOURCE_DIR) + "/" + kLayout);
  ASSERT_EQ(layout.sheets.size(), 3u);
  EXPECT_EQ(layout.sheets[2].size, Eigen::Vector2d(0.148, 0.210));  // A5
  EXPECT_EQ(layout.sheets[0].size, Eigen::Vector2d(0.210, 0.297));  // A4
  const auto corners = calibration::sheetCorners(layout.sheets[0], layout.height);
  EXPECT_LT(((corners[0] + corners[2]).head<2>() / 2 - layout.sheets[0].centre).norm(), 1e-12);
  EXPECT_NEAR((corners[1] - corners[0]).norm(), layout.sheets[0].size.x(), 1e-12);  // side 0 is size[0]
}

TEST(SheetCalibration, TheCameraIsFoundWithin2MmAnd03DegreesOfTheTruth) {
  const calibration::SheetLayout layout = calibration::readSheetLayout(std::string(AOM_SOURCE_DIR) + "/" + kLayout);
  const SheetScene scene(simSheets(layout), 3);
  struct Placement {
    double distance, elevation, azimuth;
  };
  for (const bool noise : {false, true})
    for (const Placement& p : {Placement{0.8, 35, 180}, Placement{0.9, 45, 160}, Placement{0.7, 28, 195},
                               Placement{1.0, 50, 175}}) {
      const Pose3 truth = simCameraPose(p.distance, p.elevation, p.azimuth);
      const calibration::SheetFit fit = calibration::fitCameraPoseToSheets(scene.capture(truth, 3, noise), layout);
      const PoseError error = errorBetween(truth, fit.T_W_C);
      std::cout << (noise ? "kinect noise" : "exact     ") << ": camera at " << p.distance << " m, " << p.elevation
                << " deg up, azimuth " << p.azimuth << " deg: " << fit.sheets_matched << " sheets, corners "
                << fit.corner_rms_mm << " mm RMS, " << fit.rms_px << " px; recovered within " << error.mm << " mm and "
                << error.deg << " deg\n";
      EXPECT_GE(fit.sheets_matched, 2);
      EXPECT_LT(error.mm, 2.0) << p.distance << " m, azimuth " << p.azimuth;
      EXPECT_LT(error.deg, 0.3) << p.distance << " m, azimuth " << p.azimuth;
    }
}

TEST(SheetCalibration, AomCalibrateWritesThePoseFromTheSheets) {
  TempFolder folder("sheet_calibrate");
  const calibration::SheetLayout layout = calibration::readSheetLayout(std::string(AOM_SOURCE_DIR) + "/" + kLayout);
  const Pose3 truth = simCameraPose(0.85, 40, 185);
  const fs::path recorded = recordFrames(SheetScene(simSheets(layout), 3).capture(truth, 3, true), folder.path() / "frames");
  const fs::path config = folder.path() / "replay.yaml", out = folder.path() / "camera.yaml";
  std::ofstream(config) << "camera: {plugin: replay_camera, recording: '" << recorded.string() << "'}\n";
  const CommandResult result =
      runAom("calibrate " + config.string() + " --sheets " + kLayout + " --frames 3 --out " + out.string());
  ASSERT_EQ(result.exit_code, 0) << result.err;
  const recording::CameraFile file = recording::readCameraFile(out.string());
  const PoseError error = errorBetween(truth, file.T_W_C);
  EXPECT_LT(error.mm, 2.0);
  EXPECT_LT(error.deg, 0.3);
  EXPECT_NE(file.source.find("sheet layout " + kLayout), std::string::npos) << file.source;
  EXPECT_NE(result.err.find("landmark sheets"), std::string::npos) << result.err;
  // --sheets and --board are two targets: one at a time.
  EXPECT_EQ(runAom("calibrate " + config.string() + " --sheets " + kLayout + " --board configs/boards/charuco_board.yaml")
                .exit_code,
            2);
}

TEST(SheetCalibration, NoSheetInViewIsAnErrorNamingWhatWasSearched) {
  const calibration::SheetLayout layout = calibration::readSheetLayout(std::string(AOM_SOURCE_DIR) + "/" + kLayout);
  const SheetScene bare({}, 0);
  const std::string error =
      errorOf([&] { calibration::fitCameraPoseToSheets(bare.capture(simCameraPose(0.8, 35, 180), 1, true), layout); });
  EXPECT_NE(error.find("no landmark sheet found: searched the colour image for bright, unsaturated quadrilaterals on the "
                       "table plane (min(R, G, B) above "),
            std::string::npos)
      << error;
  EXPECT_NE(error.find("for the sheets of sheet layout " + std::string(AOM_SOURCE_DIR) + "/" + kLayout +
                       " (210 x 297 mm at ("),
            std::string::npos)
      << error;
  EXPECT_NE(error.find("Check that the sheets are white"), std::string::npos) << error;
}

TEST(SheetCalibration, ASymmetricLayoutOrTooFewSheetsAreRefused) {
  TempFolder folder("sheet_symmetric");
  // Two A4 sheets side by side, turned alike: a half turn about their midpoint maps the layout onto itself.
  const fs::path path = folder.path() / "symmetric.yaml";
  std::ofstream(path) << "sheets:\n  - {centre: [-0.1, 0.19], size: A4}\n  - {centre: [-0.1, -0.19], size: A4}\n";
  const calibration::SheetLayout symmetric = calibration::readSheetLayout(path.string());
  const SheetScene scene(simSheets(symmetric), 0);
  const auto frames = scene.capture(simCameraPose(0.8, 35, 180), 1, false);
  EXPECT_NE(errorOf([&] { calibration::fitCameraPoseToSheets(frames, symmetric); })
                .find("fits the 2 sheets found in more than one camera pose (it is symmetric"),
            std::string::npos);
  // The layout file says the sheets lie elsewhere: none matches.
  std::ofstream(path) << "sheets:\n  - {centre: [0.4, 0.3], size: A5}\n  - {centre: [0.4, -0.3], size: A5, yaw_deg: 45}\n";
  const std::string elsewhere = errorOf([&] { calibration::fitCameraPoseToSheets(frames, calibration::readSheetLayout(path.string())); });
  EXPECT_NE(elsewhere.find("landmark sheets: 2 quadrilaterals found ("), std::string::npos) << elsewhere;
  EXPECT_NE(elsewhere.find(") but none can be matched to the sheets of sheet layout "), std::string::npos) << elsewhere;
}

}  // namespace
}  // namespace aom::test
