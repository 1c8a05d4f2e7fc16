#pragma once
// `aom import SRC --out RECORDING`: real frames into the recording layout
// (aom/recording: rgb/, depth/, rgb.txt, depth.txt, associations.txt,
// camera.yaml) that the replay plugins read. Sources: organised PCD files
// (one, or a folder of them), a folder of TIFF pairs (*_rgb.tiff +
// *_depth.tiff), a TUM RGB-D folder (associations.txt, or rgb.txt + depth.txt).
#include <optional>
#include <string>
#include <vector>

#include <aom/types.hpp>

namespace aom::scene {

struct ImportOptions {
  std::optional<double> fx, fy, cx, cy;  ///< all four, or none
  std::string intrinsics_file;           ///< camera.yaml, PCL grabber .xml or an organised .pcd
  std::string tum_camera;                ///< fr1, fr2, fr3: the TUM benchmark's published colour calibrations
  std::string calibration;               ///< a camera.yaml whose T_W_C is used (checked against the data)
};

struct ImportResult {
  std::string format;  ///< "pcd", "tiff", "tum"
  std::size_t frames = 0;
  Intrinsics K;
  std::string intrinsics_source;
  Pose3 T_W_C = Pose3::Identity();
  std::string pose_source;
  std::vector<std::string> notes, warnings;
};

/// Throws Error naming the file, what is wrong and what to do.
ImportResult importFrames(const std::string& source, const std::string& out, const ImportOptions& options);

/// The TUM benchmark's published calibration by name (fr1, fr2, fr3), 640 x 480; throws Error for another name.
Intrinsics tumCamera(const std::string& name);

}  // namespace aom::scene
