#pragma once
// What stands on the table: connected groups of pixels above the plane (the
// image grid gives the neighbours), found without any calibration.
#include <cstdint>
#include <vector>

#include "aom/scene/table_plane.hpp"

namespace aom::scene {

struct ObjectSettings {
  double min_height = 0.01;  ///< m above the plane; raised to 3 x the plane's RMS when that is larger (noise)
  double max_height = 0.6;   ///< m
  double gap = 0.01;         ///< largest 3-D step between neighbouring pixels of one object, m
  int min_pixels = 300;      ///< smaller groups are noise
};

struct SceneObject {
  std::vector<std::int32_t> pixels;  ///< v * width + u, ascending
  Eigen::Vector3d centroid_C = Eigen::Vector3d::Zero();
  Eigen::Vector2d centroid_px = Eigen::Vector2d::Zero();
  double top_m = 0.0;                ///< highest point above the plane
};

/// The groups, largest first; `used_min_height` (optional) receives the height threshold applied.
std::vector<SceneObject> objectsAbovePlane(const RgbdFrame& frame, const TablePlane& plane, const ObjectSettings& settings,
                                           double* used_min_height = nullptr);

}  // namespace aom::scene
