// aom calibrate: board files, the board frame, and the camera's pose recovered
// in simulation (mujoco_world lays the ChArUco board on the table) within 2 mm
// and 0.3 deg of the truth, written where a camera plugin reads it.
#include <fstream>

#include <gtest/gtest.h>

#include <aom/camera.hpp>

#include "aom/calibration/charuco.hpp"
#include "aom/recording/recording.hpp"
#include "plugin_host.hpp"
#include "sim_camera_pose.hpp"
#include "test_support.hpp"

namespace aom::test {
namespace {
namespace fs = std::filesystem;

struct PoseError {
  double mm, deg;
};
PoseError errorBetween(const Pose3& a, const Pose3& b) {
  const Pose3 gap = a.inverse() * b;
  return {(a.translation() - b.translation()).norm() * 1e3, Eigen::AngleAxisd(gap.linear()).angle() * 180 / M_PI};
}

TEST(CalibrationBoard, FileProblemsNameFileLineAndKey) {
  TempFolder folder("board_file");
  const std::string path = (folder.path() / "board.yaml").string();
  const auto problem = [&](const std::string& text) {
    std::ofstream(path) << text;
    return errorOf([&] { calibration::readBoard(path); });
  };
  EXPECT_EQ(problem("squares: [5, 4]\nsize: 3\n"), path + ":2: size: unknown key (a board file holds squares, square, "
                                                          "marker, dictionary, centre, yaw_deg, height)");
  EXPECT_EQ(problem("squares: [5, 2]\n"), path + ":1: squares: two whole numbers in [3, 30]; got [5.000000, 2.000000]");
  EXPECT_EQ(problem("square: 0.03\nmarker: 0.04\n"),
            path + ": marker (0.040000 m) must be smaller than square (0.030000 m): the marker sits inside a white square");
  EXPECT_NE(problem("dictionary: DICT_3X3\n").find(":1: dictionary: unknown 'DICT_3X3'"), std::string::npos);
  EXPECT_NE(problem("square: big\n").find(":1: square: expected a number; got 'big'"), std::string::npos);
  EXPECT_NE(problem("centre: 3\n").find(":1: centre: expected two numbers like [6, 4]"), std::string::npos);
  EXPECT_NE(errorOf([&] { calibration::readBoard((folder.path() / "none.yaml").string()); }).find("cannot be read"),
            std::string::npos);
  // The repository's board file is the built-in default.
  const calibration::Board file = calibration::readBoard(std::string(AOM_SOURCE_DIR) + "/configs/boards/charuco_board.yaml");
  const calibration::Board builtin;
  EXPECT_EQ(file.squares_x, builtin.squares_x);
  EXPECT_EQ(file.squares_y, builtin.squares_y);
  EXPECT_DOUBLE_EQ(file.square, builtin.square);
  EXPECT_DOUBLE_EQ(file.marker, builtin.marker);
  EXPECT_EQ(file.dictionary, builtin.dictionary);
  EXPECT_EQ(file.centre, builtin.centre);
  EXPECT_DOUBLE_EQ(file.yaw_deg, builtin.yaw_deg);
  EXPECT_DOUBLE_EQ(file.height, builtin.height);
}

TEST(CalibrationBoard, TheBoardFrameLiesFaceUpWithItsCentreWhereTheFileSays) {
  calibration::Board board;
  board.centre = {0.1, -0.05};
  board.yaw_deg = 30;
  const Pose3 T_W_B = boardPose(board);
  EXPECT_TRUE(isRigid(T_W_B, 1e-12));
  const Eigen::Vector3d centre = T_W_B * Eigen::Vector3d(board.squares_x * board.square / 2, board.squares_y * board.square / 2, 0);
  EXPECT_LT((centre - Eigen::Vector3d(0.1, -0.05, board.height)).norm(), 1e-12);
  EXPECT_LT((T_W_B.linear().col(0) - Eigen::Vector3d(std::cos(M_PI / 6), std::sin(M_PI / 6), 0)).norm(), 1e-12);
  EXPECT_LT((T_W_B.linear().col(2) - Eigen::Vector3d(0, 0, -1)).norm(), 1e-12) << "z into the board: down";
}

/// Runs `aom calibrate` and returns the written pose.
Pose3 calibrate(const std::string& arguments, const fs::path& out, std::string* log = nullptr) {
  const CommandResult result = runAom("calibrate " + arguments + " --out " + out.string());
  EXPECT_EQ(result.exit_code, 0) << result.err;
  if (log != nullptr) *log = result.err + result.out;
  return recording::readCameraFile(out.string()).T_W_C;
}

/// Where the simulated camera is put: metres from the table centre, degrees
/// above the table, degrees about it.
struct Placement {
  double distance, elevation, azimuth;
};

/// `aom calibrate ARGUMENTS` with the simulated camera at `p`, expected within
/// 2 mm and 0.3 deg of the pose the world put it at; returns the written file.
fs::path expectCalibratedWithin2MmAnd03Degrees(const std::string& arguments, const Placement& p,
                                               const fs::path& folder, const std::string& what) {
  std::ostringstream settings;
  settings << arguments << " --set camera.distance=" << p.distance << " --set camera.elevation_deg=" << p.elevation
           << " --set camera.azimuth_deg=" << p.azimuth;
  std::string log;
  const fs::path out = folder / ("camera_" + std::to_string(int(p.azimuth)) + ".yaml");
  const Pose3 found = calibrate(settings.str(), out, &log);
  const PoseError error = errorBetween(simCameraPose(p.distance, p.elevation, p.azimuth), found);
  std::cout << what << ", camera at " << p.distance << " m, " << p.elevation << " deg up, azimuth " << p.azimuth
            << " deg: recovered within " << error.mm << " mm and " << error.deg << " deg\n";
  EXPECT_LT(error.mm, 2.0) << log;
  EXPECT_LT(error.deg, 0.3) << log;
  return out;
}

TEST(Calibration, TheSimulatedCameraIsFoundWithin2MmAnd03DegreesOfTheTruth) {
  TempFolder folder("calibrate_sim");
  for (const Placement& p : {Placement{0.8, 35, 180}, Placement{0.9, 45, 160}, Placement{0.7, 28, 195}}) {
    const fs::path out = expectCalibratedWithin2MmAnd03Degrees("tests/hardware/configs/calibrate_sim.yaml", p,
                                                               folder.path(), "board");
    const recording::CameraFile file = recording::readCameraFile(out.string());
    ASSERT_TRUE(file.intrinsics);
    EXPECT_EQ(file.intrinsics->width, 640);
    EXPECT_NE(file.source.find("aom calibrate"), std::string::npos);
  }
}

// The sheets laid by mujoco_world itself (landmark_sheets), found by the
// sheet method: the whole path a lab without a printed board takes.
TEST(Calibration, TheSimulatedWorldsLandmarkSheetsGiveTheCameraWithin2MmAnd03Degrees) {
  TempFolder folder("calibrate_sim_sheets");
  for (const Placement& p : {Placement{0.8, 35, 180}, Placement{0.95, 45, 165}})
    expectCalibratedWithin2MmAnd03Degrees(
        "tests/hardware/configs/calibrate_sim_sheets.yaml --sheets configs/boards/landmark_sheets.yaml", p,
        folder.path(), "sheets");
}

TEST(Calibration, LandmarkSheetsThatAreNotFivePerSheetAreANamedError) {
  const std::string message =
      errorOf([] { PluginHost("world: {plugin: mujoco_world, landmark_sheets: [0.1, 0.2, 0, 0.21]}\n"); });
  EXPECT_NE(message.find("landmark_sheets"), std::string::npos) << message;
  EXPECT_NE(message.find("five per sheet"), std::string::npos) << message;
}

TEST(Calibration, WritesThePoseFileTheCameraReadsAndTheCameraThenUsesIt) {
  TempFolder folder("calibrate_pose_file");
  // Frames of the board from the simulated Kinect, kept as a recording (its camera.yaml holds the truth).
  const fs::path recorded = folder.path() / "board_frames";
  {
    PluginHost sim("world: {plugin: mujoco_world, calibration_board: true, settle_seconds: 0.5}\n"
                   "camera: {plugin: sim_kinect_v1, world: world, azimuth_deg: 170, distance: 0.75}\n");
    recording::Writer writer(recorded.string(), "simulated board frames");
    for (int i = 0; i < 3; ++i) writer.addFrame(sim.get<Camera>().capture(), nullptr);
  }
  const Pose3 truth = recording::readCameraFile((recorded / "camera.yaml").string()).T_W_C;
  const fs::path pose_file = folder.path() / "calibrated.yaml", config = folder.path() / "replay.yaml";
  std::ofstream(config) << "camera: {plugin: replay_camera, recording: '" << recorded.string() << "', pose_file: '"
                        << pose_file.string() << "'}\n";
  // No --out: the pose goes to the camera's pose_file (which need not exist yet).
  const CommandResult result = runAom("calibrate " + config.string() + " --frames 3");
  ASSERT_EQ(result.exit_code, 0) << result.err;
  ASSERT_TRUE(fs::exists(pose_file));
  const PoseError error = errorBetween(truth, recording::readCameraFile(pose_file.string()).T_W_C);
  EXPECT_LT(error.mm, 2.0);
  EXPECT_LT(error.deg, 0.3);
  // The camera configured with that pose file reports the calibrated pose.
  PluginHost replay("camera: {plugin: replay_camera, recording: '" + recorded.string() + "', pose_file: '" +
                    pose_file.string() + "'}\n");
  const RgbdFrame frame = replay.get<Camera>().capture();
  EXPECT_LT((frame.T_W_C.matrix() - recording::readCameraFile(pose_file.string()).T_W_C.matrix()).cwiseAbs().maxCoeff(),
            1e-12);
}

TEST(Calibration, NoBoardInViewIsANamedErrorListingWhatWasSeen) {
  TempFolder folder("calibrate_no_board");
  const CommandResult result = runAom("calibrate tests/hardware/configs/calibrate_sim.yaml --set world.calibration_board=false "
                                      "--frames 2 --out " + (folder.path() / "x.yaml").string());
  EXPECT_EQ(result.exit_code, 1);
  EXPECT_NE(result.err.find("was not found well enough: frame 0: 0 markers, 0 corners, frame 1: 0 markers, 0 corners"),
            std::string::npos)
      << result.err;
  EXPECT_FALSE(fs::exists(folder.path() / "x.yaml"));
}

TEST(Calibration, WithoutAPlaceForThePoseTheCommandSaysWhatToGive) {
  const CommandResult result = runAom("calibrate tests/hardware/configs/calibrate_sim.yaml");
  EXPECT_EQ(result.exit_code, 2);
  EXPECT_NE(result.err.find("has no pose_file parameter; give --out FILE"), std::string::npos) << result.err;
  TempFolder folder("board_image");
  const CommandResult image = runAom("calibrate --board-image " + (folder.path() / "board.png").string());
  EXPECT_EQ(image.exit_code, 0) << image.err;
  EXPECT_TRUE(fs::exists(folder.path() / "board.png"));
}

TEST(CalibrationBoard, TheSimulatedBoardMustNotLieUnderTheObject) {
  EXPECT_NE(errorOf([] { PluginHost("world: {plugin: mujoco_world, calibration_board: true, board_pose: [0, 0, 0]}\n"); })
                .find("board_pose: the board (with its white margin) would lie under the object"),
            std::string::npos);
  EXPECT_NE(errorOf([] { PluginHost("world: {plugin: mujoco_world, calibration_board: true, board_pose: [0.55, 0, 0]}\n"); })
                .find("board_pose: the board reaches beyond the table"),
            std::string::npos);
}

}  // namespace
}  // namespace aom::test
