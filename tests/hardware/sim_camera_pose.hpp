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
  const Eigen::Vector3d forward = (target - eye).normalized();
  const Eigen::Vector3d right = forward.cross(Eigen::Vector3d::UnitZ()).normalized();
  Pose3 pose = Pose3::Identity();
  pose.linear() << right, forward.cross(right), forward;
  pose.translation() = eye;
  return pose;
}

}  // namespace aom::test
