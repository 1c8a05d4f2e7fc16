#pragma once
// Camera-to-table calibration from landmark sheets: plain rectangular sheets
// of paper of known size (A4, A5, letter or given in metres) lying flat on the
// table at known places (`aom calibrate CONFIG --sheets FILE`). From RGB-D
// frames of a fixed camera: the table plane from depth (tilt and height), the
// sheets' corners in colour (bright, unsaturated quadrilaterals, edges to a
// fraction of a pixel), back-projected onto the plane, matched to the layout
// and fitted by a rigid transform. OpenCV stays inside the .cpp.
//
// Layout file (configs/boards/landmark_sheets.yaml):
//   height: 0.0001                 # the sheets' surface above the table top, m
//   sheets:
//     - {centre: [x, y], yaw_deg: A, size: A4}      # or A5, letter, [w, l] in m
// A sheet's `size[0]` side points at yaw_deg from the table's +x (about +z).
// At least two sheets, placed so that no half turn of the table maps the
// layout onto itself: a rectangle alone fits the camera in two poses.
#include <array>
#include <string>
#include <vector>

#include <aom/calibration_targets.hpp>
#include <aom/types.hpp>

namespace aom::calibration {

struct Sheet {
  Eigen::Vector2d centre{0.0, 0.0};    ///< m, table frame
  double yaw_deg = 0.0;                ///< direction of the size.x() side from +x
  Eigen::Vector2d size{0.210, 0.297};  ///< m
  std::string name;                    ///< "sheet N (FILE:LINE)", for messages
};

struct SheetLayout {
  std::vector<Sheet> sheets;
  double height = 0.0001;  ///< m above the table top (paper thickness)
  std::string source = "sheet layout";
};

/// Reads a layout file; throws Error "FILE:LINE: key: problem; fix".
SheetLayout readSheetLayout(const std::string& path);

/// The sheet's corners in the table frame (aom::rectangleCorners), counter-clockwise
/// seen from above, starting at its local (-w/2, -l/2).
std::array<Eigen::Vector3d, 4> sheetCorners(const Sheet& sheet, double height);

struct SheetFit {
  Pose3 T_W_C = Pose3::Identity();
  int quadrilaterals = 0;       ///< bright quadrilaterals found in the image
  int sheets_matched = 0;       ///< of them, matched to the layout's sheets
  int plane_points = 0;         ///< depth pixels of the plane the corners are put on
  double plane_rms_mm = 0.0;    ///< their distance to it
  double corner_rms_mm = 0.0;   ///< matched corners against the layout, on the table
  double rms_px = 0.0;          ///< the layout's corners projected against the detected ones
};

/// The camera pose from frames of a fixed camera (averaged: colour and depth
/// per pixel). Throws Error saying what was searched and found when there is
/// no table plane in depth, no sheet in colour, too few sheets match the
/// layout, or the layout fits in more than one pose.
SheetFit fitCameraPoseToSheets(const std::vector<RgbdFrame>& frames, const SheetLayout& layout);

}  // namespace aom::calibration
