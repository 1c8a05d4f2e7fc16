#pragma once
// The plane of depth points (the board's, the sheets', the table's) for both
// calibrations: least squares with outlier rejection.
#include <cmath>
#include <vector>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>

namespace aom::calibration {

/// n . p + distance = 0 with n towards the camera: n . p + distance is the height above it.
struct Plane {
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();
  double distance = 0.0;
  double height(const Eigen::Vector3d& p) const { return normal.dot(p) + distance; }
  /// Where the pixel's ray meets the plane lifted by `lift` towards the camera.
  Eigen::Vector3d intersect(const Eigen::Vector3d& ray, double lift) const {
    return ray * ((lift - distance) / normal.dot(ray));
  }
};

/// Least squares with three rounds of 3-sigma rejection.
inline Plane fitPlane(const std::vector<Eigen::Vector3d>& points, double& rms) {
  Plane plane;
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  std::vector<bool> use(points.size(), true);
  for (int round = 0; round < 3; ++round) {
    centroid.setZero();
    std::size_t n = 0;
    for (std::size_t i = 0; i < points.size(); ++i)
      if (use[i]) centroid += points[i], ++n;
    centroid /= double(n);
    Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero();
    for (std::size_t i = 0; i < points.size(); ++i)
      if (use[i]) scatter += (points[i] - centroid) * (points[i] - centroid).transpose();
    plane.normal = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(scatter).eigenvectors().col(0);
    double sum = 0;
    for (std::size_t i = 0; i < points.size(); ++i)
      if (use[i]) sum += std::pow(plane.normal.dot(points[i] - centroid), 2);
    rms = std::sqrt(sum / double(n));
    for (std::size_t i = 0; i < points.size(); ++i) use[i] = std::abs(plane.normal.dot(points[i] - centroid)) < 3 * rms;
  }
  if (plane.normal.dot(centroid) > 0) plane.normal = -plane.normal;  // towards the camera: the table's up
  plane.distance = -plane.normal.dot(centroid);
  return plane;
}

}  // namespace aom::calibration
