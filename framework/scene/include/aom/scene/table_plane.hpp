#pragma once
// The table found in the data: the largest plane facing the camera in one
// depth frame (PCL's RANSAC plane model on a subsampled grid, fixed seed),
// refined by least squares on its inliers at full resolution. Camera frame C
// throughout (x right, y down, z forward, metres). std and Eigen only.
#include <cstdint>
#include <vector>

#include <aom/types.hpp>

namespace aom::scene {

struct PlaneSettings {
  double distance_threshold = 0.01;  ///< RANSAC inlier band, m (Kinect v1 noise is ~3 mm at 1 m, ~1 cm at 2.5 m)
  int max_iterations = 1000;         ///< RANSAC hypotheses per plane
  int stride = 4;                    ///< every stride-th pixel in u and v goes into RANSAC
  double max_facing_deg = 75.0;      ///< a plane seen more obliquely than this is not the table
  int max_planes = 4;                ///< planes tried, largest first, before giving up
};

struct TablePlane {
  Eigen::Vector3d normal_C = Eigen::Vector3d::UnitZ();  ///< unit, pointing towards the camera (up from the table)
  double distance = 0.0;             ///< camera centre to the plane, m: height(p) = normal·p + distance
  std::vector<std::int32_t> inliers; ///< pixels (v * width + u) within the band of the refined plane
  std::size_t valid_pixels = 0;      ///< pixels with depth
  double inlier_share = 0.0;         ///< inliers / valid_pixels
  double rms_mm = 0.0;               ///< inliers' RMS distance to the refined plane
  double facing_deg = 0.0;           ///< angle between the normal and the direction from the inliers' centre to the camera
  Eigen::Vector3d centre_C = Eigen::Vector3d::Zero();  ///< mean of the inliers
  int planes_refused = 0;            ///< larger planes refused as too oblique (walls seen edge-on)

  double height(const Eigen::Vector3d& p_C) const { return normal_C.dot(p_C) + distance; }
};

/// Throws Error when the frame has too few depth pixels or no plane facing the camera.
TablePlane estimateTablePlane(const RgbdFrame& frame, const PlaneSettings& settings = {});

}  // namespace aom::scene
