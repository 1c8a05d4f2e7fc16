#pragma once
// The table frame W from the plane (when no calibration exists) and the check
// of a given calibration against it.
#include <optional>
#include <string>
#include <vector>

#include "aom/scene/scene_objects.hpp"
#include "aom/scene/table_plane.hpp"

namespace aom::scene {

/// T_W_C with z = the plane's normal (up), x = the optical axis laid onto the
/// table (away from the camera), origin = `origin_C` dropped onto the plane.
Pose3 tableFrameFromPlane(const TablePlane& plane, const Eigen::Vector3d& origin_C);

struct TableFromData {
  Pose3 T_W_C = Pose3::Identity();
  int object = -1;     ///< index into the objects whose foot is the origin; -1: the optical axis meets the plane there
  std::string reason;  ///< why the origin is where it is, for the log
};
/// Origin under the object nearest the image centre (pixel distance of its
/// centroid); with no object, where the image centre's ray meets the plane.
TableFromData tableFrameFromData(const RgbdFrame& frame, const TablePlane& plane, const std::vector<SceneObject>& objects);

struct CalibrationCheck {
  double angle_deg = 0.0;  ///< between the found normal and the calibration's table normal
  double offset_mm = 0.0;  ///< mean height of the plane's inliers in the calibrated table frame
  bool agrees = true;      ///< within max_deg and max_mm
  std::string message;     ///< one line: the figures and, when they disagree, what to do
};
CalibrationCheck checkCalibration(const RgbdFrame& frame, const TablePlane& plane, const Pose3& T_W_C,
                                  double max_deg = 2.0, double max_mm = 5.0);

/// table.yaml: the plane, where T_W_C came from, and the check when a calibration was given.
struct TableReport {
  TablePlane plane;
  Pose3 T_W_C = Pose3::Identity();  ///< the pose used
  std::string pose_source;          ///< "table plane of frame 0 (no calibration)", "camera.yaml (aom calibrate ...)"
  std::optional<TableFromData> from_data;
  std::optional<CalibrationCheck> check;
  double object_min_height = 0.0;
  std::size_t objects = 0;
};
void writeTableYaml(const std::string& path, const TableReport& report);

}  // namespace aom::scene
