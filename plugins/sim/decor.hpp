#pragma once
// The static scenery: table top and sides, floor, and colourful paper sheets
// lying on the table as landmarks for the camera.
#include <random>
#include <vector>

#include "sim_world.hpp"

namespace aom::sim {

struct DecorConfig {
  Eigen::Vector2d table_size{1.2, 0.8};
  double table_height = 0.75;
  int sheets = 5;
  Eigen::Vector2d keep_clear_centre = Eigen::Vector2d::Zero();  ///< no sheet under the object
  double keep_clear_radius = 0.2;
};

std::vector<Decor> makeDecor(const DecorConfig& config, std::mt19937_64& rng);

/// An axis-aligned box as 12 triangles, centred at the origin with the given half extents.
RenderMesh boxMesh(const Eigen::Vector3d& half_extents);

}  // namespace aom::sim
