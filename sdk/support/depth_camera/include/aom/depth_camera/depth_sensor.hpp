#pragma once
// What the live RGB-D cameras (kinect_v1, openni2) do besides talking to the
// device, as pure functions tested without hardware: raw depth to metres,
// invalid values to NaN, depth registered to the colour camera, intrinsics
// from fields of view, colour buffers with strides, and raw dumps (libfreenect's
// fakenect layout) that stand in for a device.
#include <cstdint>
#include <string>
#include <vector>

#include <aom/types.hpp>

namespace aom::depth_camera {

// ------------------------------------------------------------ depth units

constexpr std::uint16_t kKinectRawNoReturn = 2047;  ///< libfreenect FREENECT_DEPTH_RAW_NO_VALUE
constexpr std::uint16_t kKinectMmMax = 10000;       ///< libfreenect FREENECT_DEPTH_MM_MAX_VALUE

/// Kinect v1 11-bit disparity to metres: z = 1 / (3.3309495161 - 0.0030711016 raw)
/// (N. Burrus' fit, used by OpenKinect and ROS). 2047 (no return), values
/// beyond 2047, and disparities giving z outside (0, 10] m are NaN.
float kinectRawToMetres(std::uint16_t raw);
std::vector<float> kinectRawToMetres(const std::uint16_t* raw, std::size_t count);

/// Integer depth (1 mm for FREENECT_DEPTH_REGISTERED and OpenNI's
/// DEPTH_1_MM, 0.1 mm for DEPTH_100_UM) to metres; 0 (no return) and values
/// above `max_valid` are NaN.
std::vector<float> depthUnitsToMetres(const std::uint16_t* values, std::size_t count, double metres_per_unit,
                                      std::uint16_t max_valid);

// ------------------------------------------------------------ geometry

/// The depth image of camera A as camera B sees it (depth along B's optical
/// axis), by forward projection with a z-buffer: each A pixel lands on the B
/// pixel its point projects to (rounded), the nearest point wins, pixels no
/// point reaches are NaN. Registration of a Kinect's IR depth to its RGB camera.
std::vector<float> registerDepth(const std::vector<float>& depth_A, const Intrinsics& K_A, const Intrinsics& K_B,
                                 const Pose3& T_B_A);

/// Pinhole intrinsics from horizontal and vertical fields of view (what
/// OpenNI2 streams report), principal point at the image centre.
Intrinsics intrinsicsFromFov(int width, int height, double horizontal_rad, double vertical_rad);

/// A colour buffer (3 bytes a pixel, rows `stride` bytes apart) as RGB rows
/// without padding; `bgr` swaps the channels.
std::vector<std::uint8_t> packRgb(const std::uint8_t* data, int width, int height, std::size_t stride, bool bgr);

/// A 16-bit buffer with rows `stride` bytes apart, without padding.
std::vector<std::uint16_t> packDepth(const std::uint16_t* data, int width, int height, std::size_t stride);

// ------------------------------------------------------------ raw dumps

/// A binary PGM (P5, 8 or 16 bit) or PPM (P6, 8 bit). `little_endian`: 16-bit
/// samples in little-endian order, as libfreenect's fakenect-record writes
/// them (the PGM standard says big-endian). Throws Error naming the file.
struct NetpbmImage {
  int width = 0, height = 0, channels = 0, max_value = 0;
  std::vector<std::uint16_t> samples;  ///< width * height * channels
};
NetpbmImage readNetpbm(const std::string& path, bool little_endian);
void writeNetpbm(const std::string& path, const NetpbmImage& image, bool little_endian);

/// A folder in libfreenect's fakenect layout: INDEX.txt listing
/// d-<time>-<n>.pgm (raw depth), r-<time>-<n>.ppm (RGB) and a-<time>-<n>.dump
/// (accelerometer, ignored). Each depth frame is paired with the colour frame
/// nearest in time.
class RawDump {
 public:
  explicit RawDump(std::string folder);
  std::size_t size() const { return pairs_.size(); }
  struct Frame {
    NetpbmImage depth, rgb;
    double stamp = 0.0;  ///< the depth file's time, seconds
  };
  /// Frame i (the dump repeats from the start after its last frame).
  Frame frame(std::size_t i, bool little_endian) const;
  const std::string& folder() const { return folder_; }

 private:
  struct Entry {
    double stamp;
    std::string file;
  };
  std::string folder_;
  std::vector<std::pair<Entry, Entry>> pairs_;  ///< depth, rgb
};

}  // namespace aom::depth_camera
