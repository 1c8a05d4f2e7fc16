// The live cameras without hardware: raw depth to metres, invalid values,
// registration of depth to the colour camera against exact depth, intrinsics
// from fields of view, buffers with strides, fakenect raw dumps through the
// kinect_v1 and openni2 plugins, and the errors when no device is connected.
#include <fstream>

#include <gtest/gtest.h>

#include <aom/camera.hpp>

#include "aom/depth_camera/depth_sensor.hpp"
#include "plugin_host.hpp"
#include "test_support.hpp"

namespace aom::test {
namespace {
namespace fs = std::filesystem;
using namespace aom::depth_camera;

TEST(DepthUnits, KinectDisparityFollowsBurrusFitAndNoReturnIsNaN) {
  // 1 / z is linear in the raw value: 3.3309495161 - 0.0030711016 raw.
  for (const std::uint16_t raw : {0, 300, 600, 800, 1000, 1050}) {
    const float z = kinectRawToMetres(raw);
    ASSERT_TRUE(std::isfinite(z)) << raw;
    EXPECT_NEAR(1.0 / z, 3.3309495161 - 0.0030711016 * raw, 1e-6) << raw;
  }
  EXPECT_NEAR(kinectRawToMetres(600), 0.6719127, 1e-6);
  EXPECT_TRUE(std::isnan(kinectRawToMetres(2047))) << "FREENECT_DEPTH_RAW_NO_VALUE";
  EXPECT_TRUE(std::isnan(kinectRawToMetres(1053))) << "beyond 10 m the fit says nothing";
  EXPECT_TRUE(std::isnan(kinectRawToMetres(1200))) << "the fit turns negative";
  const std::uint16_t raws[] = {500, 2047, 700};
  const std::vector<float> depth = kinectRawToMetres(raws, 3);
  EXPECT_FLOAT_EQ(depth[0], kinectRawToMetres(500));
  EXPECT_TRUE(std::isnan(depth[1]));
}

TEST(DepthUnits, MillimetresAndTenthsOfMillimetresBecomeMetres) {
  const std::uint16_t mm[] = {0, 1234, 10000, 10001};
  const std::vector<float> depth = depthUnitsToMetres(mm, 4, 0.001, kKinectMmMax);
  EXPECT_TRUE(std::isnan(depth[0])) << "0 = no return";
  EXPECT_FLOAT_EQ(depth[1], 1.234f);
  EXPECT_FLOAT_EQ(depth[2], 10.0f);
  EXPECT_TRUE(std::isnan(depth[3])) << "above FREENECT_DEPTH_MM_MAX_VALUE";
  const std::uint16_t tenths[] = {12345};
  EXPECT_FLOAT_EQ(depthUnitsToMetres(tenths, 1, 1e-4, 65535)[0], 1.2345f);
}

Intrinsics kinectRgb(int width = 640, int height = 480) {
  Intrinsics K;
  K.width = width, K.height = height, K.fx = K.fy = 525.0 * width / 640, K.cx = (width - 1) / 2.0, K.cy = (height - 1) / 2.0;
  return K;
}

/// Exact depth of a scene in a camera at T_S_C (scene frame S): a wall at z_S = 1.0 and, in
/// front of it, a square plate at z_S = 0.7 spanning x_S, y_S in [-0.1, 0.1].
std::vector<float> renderScene(const Intrinsics& K, const Pose3& T_S_C) {
  std::vector<float> depth(K.pixelCount(), std::numeric_limits<float>::quiet_NaN());
  for (int v = 0; v < K.height; ++v)
    for (int u = 0; u < K.width; ++u) {
      const Eigen::Vector3d o = T_S_C.translation(), d = T_S_C.linear() * K.backProject(u, v, 1.0);
      double best = INFINITY;
      const double t_plate = (0.7 - o.z()) / d.z();
      const Eigen::Vector3d hit = o + t_plate * d;
      if (t_plate > 0 && std::abs(hit.x()) <= 0.1 && std::abs(hit.y()) <= 0.1) best = t_plate;
      const double t_wall = (1.0 - o.z()) / d.z();
      if (t_wall > 0) best = std::min(best, t_wall);
      if (std::isfinite(best)) depth[std::size_t(v) * K.width + u] = float(best);  // t along a z = 1 ray is depth
    }
  return depth;
}

/// True when pixel i of an exact depth image lies within a pixel of a depth step (an edge:
/// forward mapping rounds there, so the plate's outline may move by a pixel).
bool nearEdge(const std::vector<float>& exact, const Intrinsics& K, int u, int v) {
  const float z = exact[std::size_t(v) * K.width + u];
  for (int dv = -1; dv <= 1; ++dv)
    for (int du = -1; du <= 1; ++du) {
      const int uu = std::clamp(u + du, 0, K.width - 1), vv = std::clamp(v + dv, 0, K.height - 1);
      if (std::abs(exact[std::size_t(vv) * K.width + uu] - z) > 0.01f) return true;
    }
  return false;
}

TEST(DepthRegistration, DepthSeenFromTheColourCameraMatchesExactDepthThereAndOcclusionLeavesAShadow) {
  const Intrinsics K = kinectRgb(160, 120);
  // The colour camera (B) 25 mm to the right of the depth camera (A), both looking along +z.
  Pose3 T_S_A = Pose3::Identity(), T_S_B = Pose3::Identity();
  T_S_B.translation().x() = 0.025;
  const std::vector<float> depth_A = renderScene(K, T_S_A);
  const std::vector<float> registered = registerDepth(depth_A, K, K, T_S_B.inverse() * T_S_A);
  const std::vector<float> exact_B = renderScene(K, T_S_B);
  int compared = 0, shadow = 0;
  for (int v = 0; v < K.height; ++v)
    for (int u = 0; u < K.width; ++u) {
      const std::size_t i = std::size_t(v) * K.width + u;
      if (std::isnan(registered[i])) {
        ++shadow;
        continue;
      }
      if (nearEdge(exact_B, K, u, v)) continue;
      ASSERT_NEAR(registered[i], exact_B[i], 1e-5) << "pixel " << u << ", " << v;
      ++compared;
    }
  // The wall behind the plate's right edge (seen from B, hidden from A) and B's right border
  // (beyond A's view at the wall: f b / z = 131.25 * 0.025 = 3.3 px) have no depth.
  const int border = 120 * 3, plate_shadow_rows = int(0.2 / 0.7 * K.fy);
  const int plate_shadow_width = int(std::ceil(K.fx * 0.025 * (1 / 0.7 - 1 / 1.0)));  // 1.4 -> 2 px
  EXPECT_GE(shadow, border);
  EXPECT_LE(shadow, 120 * 4 + plate_shadow_rows * (plate_shadow_width + 1));
  EXPECT_GT(compared, int(0.9 * (int(K.pixelCount()) - shadow)));
  // The rows through the plate: just right of its right edge in B there is a hole, then the wall.
  const int v = K.height / 2;
  const double plate_right_B = K.cx + K.fx * (0.1 - 0.025) / 0.7;
  const int u_hole = int(std::ceil(plate_right_B + 0.5));
  EXPECT_TRUE(std::isnan(registered[std::size_t(v) * K.width + u_hole])) << u_hole;
  EXPECT_NEAR(registered[std::size_t(v) * K.width + u_hole + 3], 1.0f, 1e-5);
}

TEST(DepthRegistration, ARotatedColourCameraSeesTheTiltedWallAtItsExactDepth) {
  const Intrinsics K = kinectRgb(160, 120);
  Pose3 T_S_B(Eigen::AngleAxisd(1.0 * M_PI / 180, Eigen::Vector3d::UnitY()));
  T_S_B.translation() << 0.025, -0.001, 0.004;
  const std::vector<float> registered = registerDepth(renderScene(K, Pose3::Identity()), K, K, T_S_B.inverse());
  const std::vector<float> exact = renderScene(K, T_S_B);
  int holes = 0, checked = 0;
  for (int v = 10; v < K.height - 10; ++v)
    for (int u = 10; u < K.width - 10; ++u) {
      const std::size_t i = std::size_t(v) * K.width + u;
      if (std::isnan(registered[i])) {
        ++holes;
        continue;
      }
      if (nearEdge(exact, K, u, v)) continue;
      // A pixel takes the depth of the point landing within half a pixel of it: at most half a
      // pixel's worth of the tilted wall's depth gradient (1.3e-4 m a pixel) away.
      EXPECT_LT(std::abs(registered[i] - exact[i]), 2e-4f) << u << ", " << v;
      ++checked;
    }
  EXPECT_LT(holes, 140 * 100 / 20) << "forward mapping leaves few holes when the cameras are alike";
  EXPECT_GT(checked, 12000);
}

TEST(DepthGeometry, IntrinsicsFromFieldsOfViewAndTheirErrors) {
  const double h = 62.7 * M_PI / 180, v = 48.6 * M_PI / 180;  // what a Kinect v1 colour stream reports
  const Intrinsics K = intrinsicsFromFov(640, 480, h, v);
  EXPECT_NEAR(K.fx, 320.0 / std::tan(h / 2), 1e-9);
  EXPECT_NEAR(K.fx, 525.3, 0.1);
  EXPECT_NEAR(2 * std::atan(K.height / (2 * K.fy)), v, 1e-12);
  EXPECT_DOUBLE_EQ(K.cx, 319.5);
  EXPECT_NE(errorOf([] { intrinsicsFromFov(640, 480, 0.0, 1.0); }).find("angles in (0, pi)"), std::string::npos);
}

TEST(DepthBuffers, RowsWithPaddingAndChannelOrderArePacked) {
  // 2 x 2 pixels, rows 8 bytes apart (2 bytes of padding).
  const std::uint8_t bgr[] = {1, 2, 3, 4, 5, 6, 99, 99, 7, 8, 9, 10, 11, 12, 99, 99};
  EXPECT_EQ(packRgb(bgr, 2, 2, 8, true), (std::vector<std::uint8_t>{3, 2, 1, 6, 5, 4, 9, 8, 7, 12, 11, 10}));
  EXPECT_EQ(packRgb(bgr, 2, 2, 8, false), (std::vector<std::uint8_t>{1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12}));
  const std::uint16_t depth[] = {1, 2, 0xffff, 3, 4, 0xffff};
  EXPECT_EQ(packDepth(depth, 2, 2, 6), (std::vector<std::uint16_t>{1, 2, 3, 4}));
}

TEST(RawDumps, NetpbmRoundTripsInBothByteOrdersAndDamageIsNamed) {
  TempFolder folder("netpbm");
  NetpbmImage image;
  image.width = 3, image.height = 2, image.channels = 1, image.max_value = 65535;
  image.samples = {0, 1, 258, 2047, 40000, 65535};
  for (const bool little : {true, false}) {
    const std::string path = (folder.path() / (little ? "l.pgm" : "b.pgm")).string();
    writeNetpbm(path, image, little);
    EXPECT_EQ(readNetpbm(path, little).samples, image.samples);
    EXPECT_NE(readNetpbm(path, !little).samples, image.samples);
  }
  // The first sample of "258" in little-endian bytes is 02 01.
  std::ifstream in(folder.path() / "l.pgm", std::ios::binary);
  std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_EQ(bytes.substr(bytes.size() - 8, 2), std::string("\x02\x01", 2));
  std::ofstream(folder.path() / "comment.pgm", std::ios::binary) << "P5\n# fakenect\n2 1\n255\nab";
  EXPECT_EQ(readNetpbm((folder.path() / "comment.pgm").string(), true).samples, (std::vector<std::uint16_t>{'a', 'b'}));
  std::ofstream(folder.path() / "short.pgm", std::ios::binary) << "P5 4 4 255\nab";
  EXPECT_NE(errorOf([&] { readNetpbm((folder.path() / "short.pgm").string(), true); }).find("ends early: 2 of 16"),
            std::string::npos);
  std::ofstream(folder.path() / "text.pgm") << "P2 1 1 255 7";
  EXPECT_NE(errorOf([&] { readNetpbm((folder.path() / "text.pgm").string(), true); }).find("not a binary PGM or PPM"),
            std::string::npos);
}

/// A fakenect-layout dump: `frames` depth images (16-bit, `depth_of(u, v, n)`) and colour images.
template <class DepthOf>
void writeDump(const fs::path& folder, int width, int height, int frames, DepthOf depth_of) {
  fs::create_directories(folder);
  std::ofstream index(folder / "INDEX.txt");
  for (int n = 0; n < frames; ++n) {
    NetpbmImage depth, rgb;
    depth.width = rgb.width = width;
    depth.height = rgb.height = height;
    depth.channels = 1, depth.max_value = 65535;
    rgb.channels = 3, rgb.max_value = 255;
    for (int v = 0; v < height; ++v)
      for (int u = 0; u < width; ++u) {
        depth.samples.push_back(depth_of(u, v, n));
        rgb.samples.insert(rgb.samples.end(), {std::uint16_t((u * 8 + n) % 256), std::uint16_t(v * 10 % 256), 77});
      }
    char stamp[64];
    std::snprintf(stamp, sizeof stamp, "%.6f", 1000.0 + n / 30.0);
    const std::string d = std::string("d-") + stamp + "-" + std::to_string(n) + ".pgm";
    const std::string r = std::string("r-") + stamp + "-" + std::to_string(n) + ".ppm";
    const std::string a = std::string("a-") + stamp + "-" + std::to_string(n) + ".dump";
    writeNetpbm((folder / d).string(), depth, true);
    writeNetpbm((folder / r).string(), rgb, true);
    index << r << "\n" << d << "\n" << a << "\n";
  }
}

TEST(RawDumps, FakenectDumpsPairDepthWithTheNearestColourAndRepeat) {
  TempFolder folder("fakenect");
  writeDump(folder.path() / "dump", 4, 3, 2, [](int u, int, int n) { return std::uint16_t(1000 + u + 100 * n); });
  const RawDump dump((folder.path() / "dump").string());
  ASSERT_EQ(dump.size(), 2u);
  const RawDump::Frame second = dump.frame(1, true);
  EXPECT_EQ(second.depth.samples[0], 1100);
  EXPECT_EQ(second.rgb.samples[0], 1) << "colour of frame 1";
  EXPECT_NEAR(second.stamp, 1000.0 + 1 / 30.0, 1e-6);
  EXPECT_EQ(dump.frame(2, true).depth.samples[0], 1000) << "after the last frame the dump starts again";
  EXPECT_NE(errorOf([&] { RawDump((folder.path() / "none").string()); }).find("has no INDEX.txt"), std::string::npos);
  fs::create_directories(folder.path() / "empty");
  std::ofstream(folder.path() / "empty" / "INDEX.txt") << "a-1.0-1.dump\n";
  EXPECT_NE(errorOf([&] { RawDump((folder.path() / "empty").string()); }).find("lists 0 depth and 0 colour frames"),
            std::string::npos);
}

TEST(KinectV1, ARawDumpOfElevenBitDisparityBecomesDepthRegisteredToRgb) {
  if (!PluginHost::available("kinect_v1")) GTEST_SKIP() << "kinect_v1 is not built (libfreenect not found)";
  TempFolder folder("kinect_raw");
  // A wall facing the IR camera at the depth of raw value 700; RGB 20 mm to the IR camera's left.
  const float z = kinectRawToMetres(700);
  writeDump(folder.path() / "dump", 160, 120, 1, [](int u, int, int) { return std::uint16_t(u < 3 ? 2047 : 700); });
  PluginHost host("camera: {plugin: kinect_v1, pose_file: '', depth: raw, raw_dump: '" +
                  (folder.path() / "dump").string() +
                  "', fx: 131.25, fy: 131.25, cx: 79.5, cy: 59.5, ir_intrinsics: [131.25, 131.25, 79.5, 59.5], "
                  "ir_to_rgb: [0.02, 0, 0, 0, 0, 0]}\n");
  const RgbdFrame frame = host.get<Camera>().capture();
  ASSERT_EQ(frame.intrinsics.width, 160);
  const double shift = 131.25 * 0.02 / z;  // px: RGB sees the wall shifted right
  const int v = 60;
  for (int u = 0; u < 160; ++u) {
    const float depth = frame.depth[std::size_t(v) * 160 + u];
    if (u <= std::floor(shift) + 2) {
      EXPECT_TRUE(std::isnan(depth)) << u << ": left of the shifted image and the 3 no-return columns";
    }
    if (u > std::ceil(shift) + 3) {
      EXPECT_NEAR(depth, z, 1e-6) << u;
    }
  }
  EXPECT_EQ(frame.rgb[0], 0);  // colour is passed through as recorded
  EXPECT_EQ(frame.rgb[3], 8);
  EXPECT_TRUE(frame.T_W_C.isApprox(Pose3::Identity())) << "pose_file '' = not calibrated";
}

TEST(KinectV1, ARegisteredDumpIsInMillimetres) {
  if (!PluginHost::available("kinect_v1")) GTEST_SKIP() << "kinect_v1 is not built (libfreenect not found)";
  TempFolder folder("kinect_mm");
  writeDump(folder.path() / "dump", 32, 24, 1, [](int u, int, int) { return std::uint16_t(u == 0 ? 0 : u == 1 ? 10001 : 850 + u); });
  PluginHost host("camera: {plugin: kinect_v1, pose_file: '" + std::string(AOM_SOURCE_DIR) +
                  "/tests/replay/data/conformance_recording/camera.yaml', raw_dump: '" + (folder.path() / "dump").string() +
                  "', fx: 26.25, fy: 26.25, cx: 15.5, cy: 11.5}\n");
  const RgbdFrame frame = host.get<Camera>().capture();
  EXPECT_TRUE(std::isnan(frame.depth[0]));
  EXPECT_TRUE(std::isnan(frame.depth[1]));
  EXPECT_FLOAT_EQ(frame.depth[10], 0.860f);
  EXPECT_FALSE(frame.T_W_C.isApprox(Pose3::Identity())) << "the pose comes from pose_file";
}

TEST(LiveCameras, WithoutADeviceConfigurationSaysWhatWasFoundAndWhatToDo) {
  if (PluginHost::available("kinect_v1")) {
    const std::string error = errorOf([] { PluginHost("camera: {plugin: kinect_v1, pose_file: ''}\n"); });
    if (error.find("found: ") != std::string::npos && error.find("no Kinect v1 found") == std::string::npos)
      GTEST_SKIP() << "a Kinect is connected: " << error;
    EXPECT_TRUE(error.find("no Kinect v1 found: libfreenect sees 0 devices") != std::string::npos ||
                error.find("libfreenect could not start") != std::string::npos)
        << error;
    EXPECT_NE(error.find("raw_dump"), std::string::npos) << "names the way to run without hardware";
  }
  if (PluginHost::available("openni2")) {
    const std::string error = errorOf([] { PluginHost("camera: {plugin: openni2, pose_file: ''}\n"); });
    EXPECT_TRUE(error.find("no OpenNI2 device found (OpenNI2 sees 0 devices)") != std::string::npos ||
                error.find("OpenNI2 could not start") != std::string::npos)
        << error;
    const std::string file = errorOf([] { PluginHost("camera: {plugin: openni2, pose_file: '', device: /nonexistent/x.oni}\n"); });
    EXPECT_NE(file.find("cannot open '/nonexistent/x.oni'"), std::string::npos) << file;
  }
  const std::string pose = errorOf([] {
    PluginHost("camera: {plugin: kinect_v1, pose_file: /nonexistent/camera.yaml, raw_dump: " AOM_SOURCE_DIR
               "/tests/hardware/data/kinect_dump_mm, fx: 26.25, fy: 26.25, cx: 15.5, cy: 11.5}\n");
  });
  if (PluginHost::available("kinect_v1")) {
    EXPECT_NE(pose.find("pose_file: camera file '/nonexistent/camera.yaml' does not exist; `aom calibrate CONFIG` writes one"),
              std::string::npos)
        << pose;
  }
}

TEST(OpenNi2, ARawDumpInMillimetresNeedsItsIntrinsics) {
  if (!PluginHost::available("openni2")) GTEST_SKIP() << "openni2 is not built (libopenni2 not found)";
  const std::string dump = std::string(AOM_SOURCE_DIR) + "/tests/hardware/data/kinect_dump_mm";
  EXPECT_NE(errorOf([&] { PluginHost("camera: {plugin: openni2, pose_file: '', raw_dump: '" + dump + "'}\n"); })
                .find("fx: a raw dump has no fields of view: give fx, fy, cx and cy"),
            std::string::npos);
  PluginHost host("camera: {plugin: openni2, pose_file: '', raw_dump: '" + dump + "', fx: 26.25, fy: 26.25, cx: 15.5, cy: 11.5}\n");
  const RgbdFrame frame = host.get<Camera>().capture();
  EXPECT_EQ(frame.intrinsics.width, 32);
  EXPECT_DOUBLE_EQ(frame.intrinsics.fx, 26.25);
  EXPECT_FLOAT_EQ(frame.depth[32 + 5], 0.815f);  // row 1, column 5: 800 + 5 + 10 mm
  EXPECT_TRUE(std::isnan(frame.depth[5])) << "row 0 holds no returns";
}

// The conformance suites read tests/hardware/data/kinect_dump_mm (32 x 24, depth in mm:
// 800 + u + 10 v, no return in the first row); written by hand with
//   build/bin/aom_hardware_tests --gtest_also_run_disabled_tests --gtest_filter='*WriteConformanceDump'
TEST(RawDumps, DISABLED_WriteConformanceDump) {
  const fs::path folder = fs::path(AOM_SOURCE_DIR) / "tests/hardware/data/kinect_dump_mm";
  fs::remove_all(folder);
  writeDump(folder, 32, 24, 2, [](int u, int v, int n) { return std::uint16_t(v == 0 ? 0 : 800 + u + 10 * v + n); });
}

}  // namespace
}  // namespace aom::test
