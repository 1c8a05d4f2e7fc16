// The table plane: PCL's RANSAC plane model on every stride-th pixel (fixed
// seed: SACSegmentation seeds its generator with 12345 unless asked for a
// random seed, single-threaded), the largest plane that faces the camera, then
// two least-squares refits on the full-resolution pixels within the band.
#include "aom/scene/table_plane.hpp"

#include <cmath>

#include <Eigen/Eigenvalues>
#include <pcl/ModelCoefficients.h>
#include <pcl/point_types.h>
#include <pcl/sample_consensus/method_types.h>
#include <pcl/sample_consensus/model_types.h>
#include <pcl/segmentation/sac_segmentation.h>

#include <aom/errors.hpp>

namespace aom::scene {
namespace {

constexpr double kDeg = M_PI / 180.0;

struct Plane {
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();
  double distance = 0.0;
};

/// Normal pointing towards the camera (the origin): height of the origin > 0.
Plane facingCamera(const Eigen::Vector3d& normal, double d) {
  const double length = normal.norm();
  Plane plane{normal / length, d / length};
  if (plane.distance < 0) plane.normal = -plane.normal, plane.distance = -plane.distance;
  return plane;
}

Eigen::Vector3d pointAt(const RgbdFrame& frame, std::int32_t pixel) {
  const int u = pixel % frame.intrinsics.width, v = pixel / frame.intrinsics.width;
  return frame.intrinsics.backProject(u, v, frame.depth[std::size_t(pixel)]);
}

bool hasDepth(float z) { return std::isfinite(z) && z > 0.0f; }

/// Least squares plane (smallest eigenvector of the covariance) of the given pixels.
Plane fitPlane(const RgbdFrame& frame, const std::vector<std::int32_t>& pixels) {
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto i : pixels) mean += pointAt(frame, i);
  mean /= double(pixels.size());
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
  for (const auto i : pixels) {
    const Eigen::Vector3d d = pointAt(frame, i) - mean;
    covariance += d * d.transpose();
  }
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(covariance);
  const Eigen::Vector3d normal = solver.eigenvectors().col(0);
  return facingCamera(normal, -normal.dot(mean));
}

std::vector<std::int32_t> pixelsWithin(const RgbdFrame& frame, const Plane& plane, double band) {
  std::vector<std::int32_t> pixels;
  for (std::int32_t i = 0; i < std::int32_t(frame.depth.size()); ++i)
    if (hasDepth(frame.depth[std::size_t(i)]) && std::abs(plane.normal.dot(pointAt(frame, i)) + plane.distance) <= band)
      pixels.push_back(i);
  return pixels;
}

double facingDeg(const Plane& plane, const Eigen::Vector3d& centre) {
  return std::acos(std::clamp(plane.normal.dot(-centre.normalized()), -1.0, 1.0)) / kDeg;
}

}  // namespace

TablePlane estimateTablePlane(const RgbdFrame& frame, const PlaneSettings& settings) {
  const Intrinsics& K = frame.intrinsics;
  pcl::PointCloud<pcl::PointXYZ>::Ptr cloud(new pcl::PointCloud<pcl::PointXYZ>);
  std::size_t valid = 0;
  for (int v = 0; v < K.height; ++v)
    for (int u = 0; u < K.width; ++u) {
      const float z = frame.depthAt(u, v);
      if (!hasDepth(z)) continue;
      ++valid;
      if (u % settings.stride || v % settings.stride) continue;
      const Eigen::Vector3f p = K.backProject(u, v, z).cast<float>();
      cloud->push_back({p.x(), p.y(), p.z()});
    }
  if (cloud->size() < 100)
    throw Error("table plane: the frame has " + std::to_string(valid) + " pixels with depth; at least " +
                std::to_string(100 * settings.stride * settings.stride) + " are needed to find the table");

  pcl::SACSegmentation<pcl::PointXYZ> sac;  // seed 12345 (random = false)
  sac.setModelType(pcl::SACMODEL_PLANE);
  sac.setMethodType(pcl::SAC_RANSAC);
  sac.setDistanceThreshold(settings.distance_threshold);
  sac.setMaxIterations(settings.max_iterations);
  sac.setOptimizeCoefficients(false);  // refined below on the full-resolution inliers
  TablePlane result;
  result.valid_pixels = valid;
  for (int attempt = 0; attempt < settings.max_planes && cloud->size() >= 100; ++attempt) {
    pcl::PointIndices inliers;
    pcl::ModelCoefficients coefficients;
    sac.setInputCloud(cloud);
    sac.segment(inliers, coefficients);
    if (inliers.indices.size() < 3) break;
    const auto& c = coefficients.values;
    Plane plane = facingCamera({c[0], c[1], c[2]}, c[3]);
    Eigen::Vector3d centre = Eigen::Vector3d::Zero();
    for (const int i : inliers.indices) centre += (*cloud)[std::size_t(i)].getVector3fMap().cast<double>();
    centre /= double(inliers.indices.size());
    if (facingDeg(plane, centre) > settings.max_facing_deg) {  // a wall seen edge-on: drop its points, try the next
      ++result.planes_refused;
      pcl::PointCloud<pcl::PointXYZ>::Ptr rest(new pcl::PointCloud<pcl::PointXYZ>);
      std::vector<bool> drop(cloud->size(), false);
      for (const int i : inliers.indices) drop[std::size_t(i)] = true;
      for (std::size_t i = 0; i < cloud->size(); ++i)
        if (!drop[i]) rest->push_back((*cloud)[i]);
      cloud = rest;
      continue;
    }
    for (int refit = 0; refit < 2; ++refit) plane = fitPlane(frame, pixelsWithin(frame, plane, settings.distance_threshold));
    result.inliers = pixelsWithin(frame, plane, settings.distance_threshold);
    result.normal_C = plane.normal;
    result.distance = plane.distance;
    result.inlier_share = double(result.inliers.size()) / double(valid);
    double sum2 = 0.0;
    result.centre_C.setZero();
    for (const auto i : result.inliers) {
      const Eigen::Vector3d p = pointAt(frame, i);
      sum2 += std::pow(result.height(p), 2);
      result.centre_C += p;
    }
    result.centre_C /= double(result.inliers.size());
    result.rms_mm = std::sqrt(sum2 / double(result.inliers.size())) * 1e3;
    result.facing_deg = facingDeg(plane, result.centre_C);
    return result;
  }
  throw Error("table plane: no plane facing the camera within " + std::to_string(int(settings.max_facing_deg)) +
              " deg among the " + std::to_string(settings.max_planes) + " largest (" +
              std::to_string(result.planes_refused) + " refused as seen edge-on); the table must fill a good part of "
              "the view");
}

}  // namespace aom::scene
