#pragma once
// Real frames read from files into RgbdFrame (T_W_C left at identity):
// organised PCD clouds (PCL), TIFF colour + depth pairs (OpenCV) and the
// intrinsics an organised cloud's grid gives.
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include <aom/types.hpp>

namespace aom::scene {

/// One point per pixel, camera frame, NaN where there is no return.
struct OrganisedCloud {
  std::string path;
  int width = 0, height = 0;
  std::vector<Eigen::Vector3f> xyz;
  std::vector<std::uint8_t> rgb;  ///< 3 bytes per pixel; grey when the file has no colour
  bool has_colour = false;
};
/// Throws Error naming the file when it is unreadable, unorganised (height 1) or has no x y z.
OrganisedCloud readOrganisedPcd(const std::string& path);

struct IntrinsicsFit {
  Intrinsics K;
  double rms_px = 0.0;     ///< residual of u = fx x/z + cx, v = fy y/z + cy over the points
  std::size_t points = 0;
};
/// Least squares over the valid points; exact for a projective cloud. Throws
/// Error when fewer than 100 points have depth or the residual exceeds 0.5 px
/// (not a pinhole projection: give the intrinsics instead).
IntrinsicsFit fitIntrinsics(const OrganisedCloud& cloud);

/// depth = z of each point, colour as stored.
RgbdFrame frameFromCloud(const OrganisedCloud& cloud, const Intrinsics& K);

/// PCL's ImageGrabber pair FRAME_rgb.tiff + FRAME_depth.tiff (16-bit mm or
/// 32-bit float metres). Throws Error naming the file when either is missing,
/// unreadable or the sizes differ.
RgbdFrame readTiffPair(const std::string& rgb_path, const std::string& depth_path, const Intrinsics& K);

/// Width and height of an image file; throws Error naming it when it cannot be read.
std::pair<int, int> imageSize(const std::string& path);

/// Intrinsics from a file: a camera.yaml with intrinsics, a PCL grabber
/// .xml (focal_length_x, ...; width and height from `width`, `height`), or an
/// organised .pcd (its grid). Throws Error naming the file.
Intrinsics intrinsicsFromFile(const std::string& path, int width, int height, std::string* how = nullptr);

}  // namespace aom::scene
