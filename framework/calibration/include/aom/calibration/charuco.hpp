#pragma once
// Camera-to-table calibration from a ChArUco board lying on the table
// (`aom calibrate`). The board defines the table frame W: it lies face up with
// its centre at `centre`, its x axis (the squares_x side, left to right as
// printed) at `yaw_deg` from W's +x, its surface `height` above the table top.
// OpenCV (aruco, calib3d) stays inside the .cpp.
#include <string>
#include <vector>

#include <aom/calibration_targets.hpp>
#include <aom/types.hpp>

namespace aom::calibration {

/// The board's geometry (aom/calibration_targets.hpp: its frame is
/// aom::boardPose(board), its dictionary one of aom::arucoDictionaries()) and
/// where it was read from, for messages.
struct Board : CharucoBoard {
  std::string source = "the built-in board (configs/boards/charuco_board.yaml)";
};

/// Reads a board file (configs/boards/charuco_board.yaml); throws Error "FILE:LINE: key: problem".
Board readBoard(const std::string& path);
/// A printable image of the board, `pixels_per_mm` resolution, white margin of half a square.
void writeBoardImage(const Board& board, const std::string& path, double pixels_per_mm);

struct Fit {
  Pose3 T_W_C = Pose3::Identity();         ///< colour fit refined by the board's plane in depth
  Pose3 T_W_C_colour = Pose3::Identity();  ///< from the board's corners alone
  int depth_points = 0;                    ///< depth pixels on the board (0: the colour fit stands)
  double plane_rms_mm = 0.0;               ///< their distance to the fitted plane
  double rms_px = 0.0;            ///< reprojection error of the board's corners
  int corners = 0;                ///< board corners used, over all frames
  std::vector<int> markers_seen;  ///< per frame
  std::vector<int> corners_seen;  ///< per frame
};

/// The camera pose from frames of a fixed camera (each frame's intrinsics,
/// no distortion). The corners of all frames are fitted together (PnP, then
/// Levenberg-Marquardt); then, when the frames have depth on the board, its
/// plane fixes the tilt and the height (see refineWithDepth in the .cpp).
/// Throws Error naming what was seen per frame when the board is not found
/// well enough (fewer than 6 corners in total).
Fit fitCameraPose(const std::vector<RgbdFrame>& frames, const Board& board);

}  // namespace aom::calibration
