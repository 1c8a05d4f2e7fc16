#pragma once
// The static scenery: table top and sides, floor, and colourful paper sheets
// lying on the table as landmarks for the camera.
#include <optional>
#include <random>
#include <string>
#include <vector>

#include <aom/calibration_targets.hpp>

#include "sim_world.hpp"

namespace aom::sim {

/// A ChArUco calibration board lying face up on the table (CharucoBoard, as
/// `aom calibrate` expects it) as a textured quad, 1 texel per mm, with a white
/// margin of half a square. Throws ConfigError("board_dictionary") for a name
/// not in arucoDictionaries() and ConfigError("calibration_board") when the
/// library was built without OpenCV aruco.
Decor makeBoard(const CharucoBoard& board);

/// A plain white sheet lying flat on the table at a known place: a landmark of
/// known size for `aom calibrate --sheets` (configs/boards/landmark_sheets.yaml
/// describes them the same way).
struct LandmarkSheet {
  Eigen::Vector2d centre{0.0, 0.0};     ///< m, table frame
  double yaw_deg = 0.0;                 ///< direction of the sheet's size.x() side from +x about +z
  Eigen::Vector2d size{0.210, 0.297};   ///< m (A4)
  double height = 0.0001;               ///< its surface above the table top, m (paper thickness)
};

/// The sheet as an untextured white quad (paper, albedo 245, 245, 242).
Decor makeLandmarkSheet(const LandmarkSheet& sheet);

struct DecorConfig {
  Eigen::Vector2d table_size{1.2, 0.8};
  double table_height = 0.75;
  int sheets = 5;
  Eigen::Vector2d keep_clear_centre = Eigen::Vector2d::Zero();  ///< no sheet under the object
  double keep_clear_radius = 0.2;
  std::optional<CharucoBoard> board;  ///< a calibration board; no sheet over it either
  std::vector<LandmarkSheet> landmark_sheets;  ///< sheets at known places; no random sheet over them
};

std::vector<Decor> makeDecor(const DecorConfig& config, std::mt19937_64& rng);

/// An axis-aligned box as 12 triangles, centred at the origin with the given half extents.
RenderMesh boxMesh(const Eigen::Vector3d& half_extents);

}  // namespace aom::sim
