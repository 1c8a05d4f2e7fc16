#pragma once
// Where the calibration targets lie on the table: a ChArUco board and flat
// rectangular sheets. One definition for `aom calibrate`, which fits the camera
// to them, and for the simulated world, which draws them, so that the two
// cannot disagree on where a target is.
#include <array>
#include <cmath>
#include <string>
#include <vector>

#include "types.hpp"

namespace aom {

/// A ChArUco calibration board lying face up on the table
/// (configs/boards/charuco_board.yaml holds the same defaults).
struct CharucoBoard {
  int squares_x = 5;
  int squares_y = 4;
  double square = 0.045;  ///< m
  double marker = 0.034;  ///< m
  std::string dictionary = "DICT_4X4_50";
  Eigen::Vector2d centre{-0.2, 0.0};  ///< board centre on the table, m
  double yaw_deg = -90.0;             ///< direction of the board's x axis (squares_x) from +x about +z
  double height = 0.0002;             ///< the printed surface above the table top, m
};

/// The ArUco dictionaries known by name: OpenCV's predefined ones, in the
/// order of cv::aruco::PREDEFINED_DICTIONARY_NAME (a name's index is its id).
inline const std::vector<std::string>& arucoDictionaries() {
  static const std::vector<std::string> names{
      "DICT_4X4_50", "DICT_4X4_100", "DICT_4X4_250", "DICT_4X4_1000", "DICT_5X5_50", "DICT_5X5_100",
      "DICT_5X5_250", "DICT_5X5_1000", "DICT_6X6_50", "DICT_6X6_100", "DICT_6X6_250", "DICT_6X6_1000",
      "DICT_7X7_50", "DICT_7X7_100", "DICT_7X7_250", "DICT_7X7_1000", "DICT_ARUCO_ORIGINAL"};
  return names;
}

/// The board's frame B in the table frame W: OpenCV's ChArUco frame (origin at
/// the outer corner of square (0, 0), x along squares_x, y along squares_y, z
/// into the board, i.e. down into the table).
inline Pose3 boardPose(const CharucoBoard& board) {
  const double yaw = board.yaw_deg * M_PI / 180.0;
  const Eigen::Vector3d x(std::cos(yaw), std::sin(yaw), 0.0), z(0.0, 0.0, -1.0);
  Pose3 T_W_B = Pose3::Identity();
  T_W_B.linear() << x, z.cross(x), z;
  const Eigen::Vector3d half(board.squares_x * board.square / 2, board.squares_y * board.square / 2, 0.0);
  T_W_B.translation() = Eigen::Vector3d(board.centre.x(), board.centre.y(), board.height) - T_W_B.linear() * half;
  return T_W_B;
}

/// The corners of a rectangle lying flat on the table (a sheet of paper),
/// `height` above the table top, counter-clockwise seen from above, starting at
/// its local (-size.x / 2, -size.y / 2); its size.x() side points at `yaw_deg`
/// from +x about +z.
inline std::array<Eigen::Vector3d, 4> rectangleCorners(const Eigen::Vector2d& centre, double yaw_deg,
                                                       const Eigen::Vector2d& size, double height) {
  const Eigen::Rotation2Dd R(yaw_deg * M_PI / 180.0);
  const double w = size.x() / 2, l = size.y() / 2;
  const Eigen::Vector2d local[4] = {{-w, -l}, {w, -l}, {w, l}, {-w, l}};
  std::array<Eigen::Vector3d, 4> corners;
  for (int i = 0; i < 4; ++i) {
    const Eigen::Vector2d p = centre + R * local[i];
    corners[i] = {p.x(), p.y(), height};
  }
  return corners;
}

}  // namespace aom
