#pragma once
// sim_kinect_v1's look-at rule: the camera `distance` from (0, 0, 0.06),
// `elevation_deg` up, from `azimuth_deg`. The truth the calibration tests
// compare with; the calibration itself never sees it.
#include <cmath>

#include <aom/types.hpp>

namespace aom::test {

inline Pose3 simCameraPose(double distance, double elevation_deg, double azimuth_deg) {
  const Eigen::Vector3d target(0, 0, 0.06);
  const double e = elevation_deg * M_PI / 180, a = azimuth_deg * M_PI / 180;
  const Eigen::Vector3d eye = target + distance * Eigen::Vector3d(std::cos(e) * std::cos(a), std::cos(e) * std::sin(a), std::sin(e));
  return lookAt(eye, target);
}

}  // namespace aom::test
