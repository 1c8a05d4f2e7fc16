#pragma once
// Pieces shared by the live camera plugins: the pose file and the intrinsics parameters.
#include <string>

#include <aom/context.hpp>
#include <aom/errors.hpp>
#include <aom/params.hpp>

#include "aom/recording/recording.hpp"

namespace aom::sensors {

/// The camera's pose from `pose_file` (a camera.yaml of `aom calibrate`); an
/// empty path means "not calibrated": identity, with a warning (aom calibrate
/// itself runs the camera that way).
inline Pose3 readPoseFile(const std::string& path, Logger& log) {
  if (path.empty()) {
    log.warn("pose_file is empty: the camera is not calibrated and reports T_W_C = identity; run `aom calibrate "
             "CONFIG` before modelling");
    return Pose3::Identity();
  }
  try {
    return recording::readCameraFile(path).T_W_C;
  } catch (const Error& error) {
    throw ConfigError("pose_file", std::string(error.what()));
  }
}

/// Declares the pose file parameter every live camera has.
inline void declarePoseFile(ParamSchema& s) {
  s.path("pose_file", "", "camera.yaml with the camera's pose in the table frame, written by `aom calibrate CONFIG`; "
                          "empty: not calibrated (identity)")
      .required();
}

}  // namespace aom::sensors
