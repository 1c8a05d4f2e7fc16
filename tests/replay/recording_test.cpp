// The recording format (sdk/support/recording): depth encoding, TUM lists,
// camera files, actions, meshes, and a written recording read back exactly.
#include <fstream>

#include <gtest/gtest.h>
#include <aom/errors.hpp>
#include <opencv2/imgcodecs.hpp>

#include "synthetic_recording.hpp"
#include "test_support.hpp"

namespace aom::test {
namespace {
namespace fs = std::filesystem;
using namespace aom::recording;

void write(const fs::path& path, const std::string& text) { std::ofstream(path) << text; }

TEST(RecordingDepth, IsStoredAsTumValuesAtFactor5000WithZeroForNoReturn) {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const std::vector<float> depth{1.0f, 0.61237f, nan, -1.0f, 0.0f, 13.107f, 13.2f, 0.00005f, 0.00011f};
  std::size_t dropped = 0;
  const std::vector<std::uint16_t> values = encodeDepth(depth, kDepthFactor, &dropped);
  EXPECT_EQ(values, (std::vector<std::uint16_t>{5000, 3062, 0, 0, 0, 65535, 0, 0, 1}));
  EXPECT_EQ(dropped, 2u);  // 13.2 m does not fit 16 bits; 0.05 mm rounds to 0
  const std::vector<float> back = decodeDepth(values, kDepthFactor);
  EXPECT_FLOAT_EQ(back[0], 1.0f);
  EXPECT_FLOAT_EQ(back[1], 0.6124f);
  EXPECT_TRUE(std::isnan(back[2]));
  EXPECT_FLOAT_EQ(back[5], 13.107f);
  EXPECT_FLOAT_EQ(back[8], 0.0002f);
}

TEST(RecordingLists, AssociateLikeTumsAssociatePy) {
  // associate.py pairs closest first, each stamp once, within max_difference, in colour order.
  // Candidates within 0.02 s: r1-d1 0.012, r2-d1 0.008, r2-d2 0.010, r4-d4 0.005. Closest first:
  // r4-d4, then r2-d1; r2-d2 and r1-d1 find their partner taken; r3 and d3 have none.
  const std::vector<StampedFile> rgb{{1.000, "r1"}, {1.020, "r2"}, {1.100, "r3"}, {2.000, "r4"}};
  const std::vector<StampedFile> depth{{1.012, "d1"}, {1.030, "d2"}, {1.500, "d3"}, {1.995, "d4"}};
  const std::vector<FramePair> pairs = associate(rgb, depth, 0.02);
  ASSERT_EQ(pairs.size(), 2u);
  EXPECT_EQ(pairs[0].rgb.file, "r2");
  EXPECT_EQ(pairs[0].depth.file, "d1");
  EXPECT_EQ(pairs[1].rgb.file, "r4");
  EXPECT_EQ(pairs[1].depth.file, "d4");
}

TEST(RecordingLists, TrajectoryLinesRoundTripToTheMicrosecondAndNanometre) {
  TempFolder folder("trajectory");
  const Pose3 pose = syntheticObjectPose(7);
  write(folder.path() / "t.txt", "# comment\n" + trajectoryLine(12.3456789, pose) + "\n");
  const auto poses = readTrajectory((folder.path() / "t.txt").string());
  ASSERT_EQ(poses.size(), 1u);
  EXPECT_DOUBLE_EQ(poses[0].stamp, 12.345679);
  EXPECT_LT((poses[0].pose.matrix() - pose.matrix()).cwiseAbs().maxCoeff(), 1e-8);
  write(folder.path() / "bad.txt", "1.0 0 0 0 0 0 0 2\n");
  EXPECT_NE(errorOf([&] { readTrajectory((folder.path() / "bad.txt").string()); }).find("bad.txt:1: the quaternion"),
            std::string::npos);
}

TEST(RecordingCameraFile, RoundTripsAndNamesFileLineKeyAndFix) {
  TempFolder folder("camera_file");
  CameraFile camera;
  camera.intrinsics = syntheticIntrinsics();
  camera.T_W_C = syntheticCameraPose();
  camera.source = "test";
  const std::string path = (folder.path() / "camera.yaml").string();
  writeCameraFile(path, camera);
  const CameraFile back = readCameraFile(path);
  ASSERT_TRUE(back.intrinsics);
  EXPECT_EQ(back.intrinsics->width, 64);
  EXPECT_DOUBLE_EQ(back.intrinsics->fx, 52.5);
  EXPECT_LT((back.T_W_C.matrix() - camera.T_W_C.matrix()).cwiseAbs().maxCoeff(), 1e-14);
  EXPECT_EQ(back.source, "test");

  const auto problem = [&](const std::string& text) {
    write(folder.path() / "bad.yaml", text);
    return errorOf([&] { readCameraFile((folder.path() / "bad.yaml").string()); });
  };
  const std::string bad = (folder.path() / "bad.yaml").string();
  EXPECT_EQ(problem("width: 64\n"), bad + ": intrinsics are all of width, height, fx, fy, cx, cy or none; missing height, fx, fy, cx, cy");
  EXPECT_NE(problem("fx: 1\n").find("missing width"), std::string::npos);
  EXPECT_NE(problem("{}\n").find(bad + ": T_W_C missing"), std::string::npos);
  EXPECT_EQ(problem("source: x\nT_W_C: [1, 0, 0]\n"), bad + ":2: T_W_C: expected 16 numbers (4 x 4, row-major); got 3 items");
  EXPECT_NE(problem("T_W_C: [2,0,0,0, 0,1,0,0, 0,0,1,0, 0,0,0,1]\n").find(":1: T_W_C: rotation part is not a rotation"),
            std::string::npos);
  EXPECT_EQ(problem("T_W_C: [1,0,0,0, 0,1,0,0, 0,0,1,0, 0,0,1,1]\n"), bad + ":1: T_W_C: last row must be 0 0 0 1");
  EXPECT_EQ(problem("fov: 3\n"), bad + ":1: fov: unknown key (camera files hold source, width, height, fx, fy, cx, cy, "
                                       "depth_factor, T_W_C)");
  EXPECT_NE(problem("T_W_C: [1,0,0,0, 0,1,0,0, 0,0,1,0, 0,0,0,x]\n").find("T_W_C: 'x' is not a number"), std::string::npos);
  EXPECT_NE(errorOf([&] { readCameraFile((folder.path() / "absent.yaml").string()); }).find("does not exist; `aom calibrate"),
            std::string::npos);
  // A hand-written rotation with 5 digits is accepted and made exactly rigid.
  const CameraFile rounded = readCameraFile(
      [&] { write(folder.path() / "r.yaml", "T_W_C: [0.70711, -0.70711, 0, 0.1, 0.70711, 0.70711, 0, 0, 0, 0, 1, 0.5, 0, 0, 0, 1]\n");
            return (folder.path() / "r.yaml").string(); }());
  EXPECT_TRUE(isRigid(rounded.T_W_C, 1e-12));
  EXPECT_FALSE(rounded.intrinsics);
}

// Recordings made before the arms reported only what they sensed carry
// failures the simulator read from the object's true state; those are
// ignored on reading (the pipeline judges the frames), the sensed ones kept.
TEST(RecordingActions, TruthBasedFailuresOfOlderRecordingsAreIgnoredAndSensedOnesKept) {
  TempFolder folder("old_actions");
  const auto withoutOutcome = [](std::string line) {
    const std::string key = ",\"outcome\":\"sensed\"";
    const std::size_t at = line.find(key);
    EXPECT_NE(at, std::string::npos) << line;
    return at == std::string::npos ? line : line.erase(at, key.size());
  };
  RecordedAction tipped = recordedPush(0, 0, false, "object fell or tipped: it no longer stands on the side it stood on");
  RecordedAction missed = recordedPush(0, 1, false, "no contact: the gripper never touched the object");
  missed.index = 1;
  RecordedAction sensed = recordedPush(0, 2, false, "object fell or tipped: a sensed message kept as it is");
  sensed.index = 2;
  write(folder.path() / "actions.jsonl",
        withoutOutcome(toJsonLine(tipped)) + "\n" + withoutOutcome(toJsonLine(missed)) + "\n" + toJsonLine(sensed) + "\n");
  const auto actions = readActions((folder.path() / "actions.jsonl").string());
  ASSERT_EQ(actions.size(), 3u);
  EXPECT_TRUE(actions[0].result.success) << actions[0].result.message;
  EXPECT_NE(actions[0].result.message.find("came from the simulator's truth"), std::string::npos);
  EXPECT_FALSE(actions[1].result.success) << "contact is what an arm senses";
  EXPECT_FALSE(actions[2].result.success) << "a line with \"outcome\" is taken as written";
}

TEST(RecordingActions, RoundTripAndRefuseIncompleteLines) {
  TempFolder folder("actions");
  RecordedAction push = recordedPush(1, 3, false, "no contact");
  push.index = 0;
  push.frames_before = 4;
  push.stamp = 2.5;
  RecordedAction change = recordedChange(1, 0, {ObbSide::NegY, ObbSide::PosZ}, true, "support changed");
  change.index = 1;
  change.frames_before = 5;
  write(folder.path() / "actions.jsonl", toJsonLine(push) + "\n" + toJsonLine(change) + "\n");
  const auto actions = readActions((folder.path() / "actions.jsonl").string());
  ASSERT_EQ(actions.size(), 2u);
  EXPECT_EQ(actions[0].type, RecordedAction::Type::Push);
  EXPECT_EQ(actions[0].loop, 1);
  EXPECT_EQ(actions[0].attempt, 3);
  EXPECT_EQ(actions[0].frames_before, 4u);
  EXPECT_EQ(actions[0].push.contact_W, push.push.contact_W);
  EXPECT_EQ(actions[0].result.message, "no contact");
  EXPECT_FALSE(actions[0].result.success);
  EXPECT_EQ(actions[1].support_change.task, (SupportTask{ObbSide::NegY, ObbSide::PosZ}));
  EXPECT_LT((actions[1].result.intended_motion_W.matrix() - change.result.intended_motion_W.matrix()).norm(), 1e-15);
  EXPECT_EQ(actions[1].support_change.obb.extents, change.support_change.obb.extents);

  const std::string path = (folder.path() / "bad.jsonl").string();
  const auto problem = [&](const std::string& text) {
    write(path, text);
    return errorOf([&] { readActions(path); });
  };
  EXPECT_EQ(problem("{\"type\": \"wave\"}\n"), path + ":1: type: expected \"push\" or \"support_change\"; got \"wave\"");
  std::string line = toJsonLine(push);
  EXPECT_EQ(problem(line.replace(line.find("\"distance\""), 10, "\"dist\"") + "\n"), path + ":1: key 'distance' missing");
  EXPECT_EQ(problem("\n" + toJsonLine(change) + "\n"), path + ":2: index: expected 0 (actions are numbered 0, 1, ... in order); got 1");
  EXPECT_NE(problem("not json\n").find(path + ":1: not a JSON object"), std::string::npos);
}

TEST(RecordingMesh, PlyRoundTripsExactly) {
  TempFolder folder("mesh");
  const TriangleMesh mesh = syntheticBoxMesh();
  writeMeshPly((folder.path() / "m.ply").string(), mesh);
  const TriangleMesh back = readMeshPly((folder.path() / "m.ply").string());
  EXPECT_EQ(back.vertices, mesh.vertices);
  EXPECT_EQ(back.faces, mesh.faces);
}

TEST(Recording, IsWrittenInTheTumLayoutAndReadBackFrameForFrame) {
  TempFolder folder("recording");
  writeSyntheticRecording(folder.path());
  for (const char* file : {"rgb.txt", "depth.txt", "associations.txt", "camera.yaml", "actions.jsonl", "groundtruth.txt",
                           "object_mesh.ply", "motion_estimates.jsonl", "rgb/000000.png", "depth/000005.png"})
    EXPECT_TRUE(fs::exists(folder.path() / file)) << file;
  // TUM: the first three lines of rgb.txt are comments, then "timestamp file".
  const auto rgb_lines = lines(readFile(folder.path() / "rgb.txt"));
  ASSERT_EQ(rgb_lines.size(), 3u + 6u);
  EXPECT_EQ(rgb_lines[0], "# color images");
  EXPECT_EQ(rgb_lines[3], "1.500000 rgb/000000.png");
  EXPECT_EQ(lines(readFile(folder.path() / "associations.txt"))[1], "1.750000 rgb/000001.png 1.750000 depth/000001.png");
  const cv::Mat depth_png = cv::imread((folder.path() / "depth/000001.png").string(), cv::IMREAD_UNCHANGED);
  EXPECT_EQ(depth_png.type(), CV_16UC1);
  EXPECT_EQ(depth_png.at<std::uint16_t>(0, 2), 3187);  // (0.6 + 2 x 0.0137 + 0.01) m x 5000

  const Reader reader(folder.path().string());
  ASSERT_EQ(reader.frameCount(), 6u);
  ASSERT_EQ(reader.actions().size(), 5u);
  EXPECT_EQ(reader.actions()[2].frames_before, 4u);
  EXPECT_EQ(reader.actions()[4].frames_before, 5u);
  EXPECT_DOUBLE_EQ(reader.actions()[2].stamp, 2.25);
  ASSERT_TRUE(reader.hasTruth());
  EXPECT_EQ(reader.objectName(), "synthetic_box");
  ASSERT_TRUE(reader.objectMesh());
  EXPECT_EQ(reader.objectMesh()->faces.size(), 12u);
  ASSERT_TRUE(reader.estimate(0, {ObbSide::PosY, ObbSide::PosZ}));
  EXPECT_DOUBLE_EQ(reader.estimate(0, {ObbSide::PosY, ObbSide::PosZ})->path_cost, 2.5);
  EXPECT_EQ(reader.estimate(1, {ObbSide::PosY, ObbSide::PosZ}), nullptr);
  for (int n = 0; n < 6; ++n) {
    const RgbdFrame original = syntheticFrame(n);
    const RgbdFrame frame = reader.frame(std::size_t(n));
    EXPECT_EQ(frame.rgb, original.rgb) << n;
    ASSERT_EQ(frame.depth.size(), original.depth.size());
    for (std::size_t i = 0; i < frame.depth.size(); ++i) {
      ASSERT_EQ(std::isnan(frame.depth[i]), std::isnan(original.depth[i])) << "frame " << n << " pixel " << i;
      if (!std::isnan(original.depth[i])) {
        ASSERT_LE(std::abs(frame.depth[i] - original.depth[i]), 0.5f / 5000 + 1e-6f);
      }
    }
    EXPECT_DOUBLE_EQ(frame.stamp, original.stamp);
    EXPECT_LT((frame.T_W_C.matrix() - original.T_W_C.matrix()).cwiseAbs().maxCoeff(), 1e-14);
    EXPECT_LT((reader.truth(std::size_t(n)).matrix() - syntheticObjectPose(n).matrix()).cwiseAbs().maxCoeff(), 1e-8);
  }
}

TEST(Recording, StampsAreMadeStrictlyIncreasingAndAMovedCameraIsRefused) {
  TempFolder folder("stamps");
  Writer writer(folder.path().string(), "test");
  RgbdFrame a = syntheticFrame(0), b = syntheticFrame(1);
  b.stamp = a.stamp;  // two captures with no time between them
  writer.addFrame(a, nullptr);
  writer.addFrame(b, nullptr);
  const auto list = readFileList((folder.path() / "rgb.txt").string());
  ASSERT_EQ(list.size(), 2u);
  EXPECT_DOUBLE_EQ(list[1].stamp, a.stamp + 1e-6);
  RgbdFrame moved = syntheticFrame(2);
  moved.T_W_C.translation().x() += 0.01;
  EXPECT_NE(errorOf([&] { writer.addFrame(moved, nullptr); }).find("frame 2 has other camera pose than the first frame"),
            std::string::npos);
}

TEST(Recording, ReaderNamesWhatIsMissingOrInconsistent) {
  TempFolder folder("reader_errors");
  EXPECT_NE(errorOf([&] { Reader((folder.path() / "absent").string()); }).find("is not a folder"), std::string::npos);
  EXPECT_NE(errorOf([&] { Reader(folder.path().string()); }).find("has no camera.yaml"), std::string::npos);
  writeSyntheticRecording(folder.path());
  // A list cut short: the actions refer to frames that are not there.
  const auto all = lines(readFile(folder.path() / "associations.txt"));
  write(folder.path() / "associations.txt", all[0] + "\n" + all[1] + "\n");
  EXPECT_NE(errorOf([&] { Reader(folder.path().string()); }).find("the lists were cut short"), std::string::npos);
  // Without associations.txt the frames pair by time, as associate.py does.
  fs::remove(folder.path() / "associations.txt");
  EXPECT_EQ(Reader(folder.path().string()).frameCount(), 6u);
  // A frame image of the wrong size names the file and what camera.yaml says.
  cv::imwrite((folder.path() / "rgb/000002.png").string(), cv::Mat(10, 10, CV_8UC3, cv::Scalar(0, 0, 0)));
  EXPECT_NE(errorOf([&] { Reader(folder.path().string()).frame(2); })
                .find("rgb/000002.png' is 10 x 10, 8-bit, 3 channel(s); camera.yaml says 64 x 48"),
            std::string::npos);
}

// A damaged recording is refused before a replay starts (issue 20, item 7).
TEST(Recording, CheckImagesNamesAMissingForeignOrCutShortImage) {
  TempFolder folder("damaged_images");
  writeSyntheticRecording(folder.path());
  const Reader reader(folder.path().string());
  EXPECT_NO_THROW(reader.checkImages());
  const fs::path rgb = folder.path() / "rgb/000002.png";
  const std::string png = readFile(rgb);
  write(rgb, png.substr(0, png.size() / 2));
  EXPECT_NE(errorOf([&] { reader.checkImages(); }).find("rgb/000002.png' is cut short"), std::string::npos);
  write(rgb, std::string(100, 'x'));
  EXPECT_NE(errorOf([&] { reader.checkImages(); }).find("rgb/000002.png' is not a PNG image"), std::string::npos);
  fs::remove(rgb);
  EXPECT_NE(errorOf([&] { reader.checkImages(); }).find("rgb/000002.png' (missing)"), std::string::npos);
}

TEST(Recording, ReplayingADamagedRecordingFailsAtConfigureWithStatus1) {
  TempFolder folder("damaged_replay");
  const fs::path recording = folder.path() / "recording";
  fs::copy("tests/replay/data/conformance_recording", recording, fs::copy_options::recursive);
  const fs::path depth = recording / "depth" / fs::directory_iterator(recording / "depth")->path().filename();
  fs::resize_file(depth, fs::file_size(depth) - 5);
  const CommandResult result = runAom("run tests/replay/configs/short_replay.yaml --set camera.recording=" +
                                      recording.string() + " --out " + (folder.path() / "run").string());
  EXPECT_EQ(result.exit_code, 1) << result.err;
  EXPECT_NE(result.err.find("is cut short (no IEND chunk at its end); the recording is damaged"), std::string::npos)
      << result.err;
}

}  // namespace
}  // namespace aom::test

namespace aom::test {
namespace {

// The conformance suites replay tests/replay/data/conformance_recording (their
// configs tests/conformance/configs/replay_*.yaml). Written by this test, run by hand:
//   build/bin/aom_hardware_tests --gtest_also_run_disabled_tests --gtest_filter='*WriteConformanceRecording'
TEST(RecordingData, DISABLED_WriteConformanceRecording) {
  const std::filesystem::path folder = std::filesystem::path(AOM_SOURCE_DIR) / "tests/replay/data/conformance_recording";
  std::filesystem::remove_all(folder);
  writeSyntheticRecording(folder, 32, 24);
}

TEST(RecordingData, TheConformanceRecordingIsTheSyntheticScript) {
  const recording::Reader reader(std::string(AOM_SOURCE_DIR) + "/tests/replay/data/conformance_recording");
  EXPECT_EQ(reader.frameCount(), 6u);
  EXPECT_EQ(reader.actions().size(), 5u);
  EXPECT_TRUE(reader.hasTruth());
  EXPECT_EQ(reader.frame(3).rgb, syntheticFrame(3, syntheticIntrinsics(32, 24)).rgb);
}

}  // namespace
}  // namespace aom::test
