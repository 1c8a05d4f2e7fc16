// The table frame from the plane, the check of a calibration against it, and table.yaml.
#include "aom/scene/table_frame.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <aom/errors.hpp>
#include <aom/whole_file.hpp>

namespace aom::scene {
namespace {

constexpr double kDeg = M_PI / 180.0;

std::string printed(const char* format, double a, double b = 0, double c = 0) {
  char text[256];
  std::snprintf(text, sizeof text, format, a, b, c);
  return text;
}

Eigen::Vector3d alongTable(const Eigen::Vector3d& direction_C, const Eigen::Vector3d& normal) {
  return direction_C - direction_C.dot(normal) * normal;
}

}  // namespace

Pose3 tableFrameFromPlane(const TablePlane& plane, const Eigen::Vector3d& origin_C) {
  const Eigen::Vector3d z = plane.normal_C;
  Eigen::Vector3d x = alongTable(Eigen::Vector3d::UnitZ(), z);  // the optical axis on the table: away from the camera
  if (x.norm() < 1e-3) x = alongTable(-Eigen::Vector3d::UnitY(), z);  // looking straight down: the image's up
  x.normalize();
  const Eigen::Vector3d y = z.cross(x);
  Pose3 T_C_W = Pose3::Identity();
  T_C_W.linear().col(0) = x;
  T_C_W.linear().col(1) = y;
  T_C_W.linear().col(2) = z;
  T_C_W.translation() = origin_C - plane.height(origin_C) * z;
  return T_C_W.inverse();
}

TableFromData tableFrameFromData(const RgbdFrame& frame, const TablePlane& plane, const std::vector<SceneObject>& objects) {
  const Intrinsics& K = frame.intrinsics;
  const Eigen::Vector2d centre(K.cx, K.cy);
  TableFromData result;
  double nearest = INFINITY;
  for (std::size_t i = 0; i < objects.size(); ++i) {
    const double d = (objects[i].centroid_px - centre).norm();
    if (d < nearest) nearest = d, result.object = int(i);
  }
  if (result.object >= 0) {
    const SceneObject& o = objects[std::size_t(result.object)];
    result.T_W_C = tableFrameFromPlane(plane, o.centroid_C);
    result.reason = printed("origin under the object nearest the image centre (%.0f px from it, %.0f pixels, ", nearest,
                            double(o.pixels.size())) +
                    printed("%.0f mm tall) of %.0f above the table", o.top_m * 1e3, double(objects.size()));
    return result;
  }
  // No object: where the image centre's ray meets the plane (it faces the camera, so the ray meets it ahead).
  const Eigen::Vector3d ray = K.backProject(K.cx, K.cy, 1.0);
  const double denominator = plane.normal_C.dot(ray);
  const Eigen::Vector3d hit = std::abs(denominator) > 1e-6 ? ray * (-plane.distance / denominator) : plane.centre_C;
  result.T_W_C = tableFrameFromPlane(plane, hit);
  result.reason = "no object above the table: origin where the image centre's ray meets it";
  return result;
}

CalibrationCheck checkCalibration(const RgbdFrame& frame, const TablePlane& plane, const Pose3& T_W_C, double max_deg,
                                  double max_mm) {
  CalibrationCheck check;
  const Eigen::Vector3d calibrated_up_C = T_W_C.linear().transpose() * Eigen::Vector3d::UnitZ();
  check.angle_deg = std::acos(std::clamp(calibrated_up_C.dot(plane.normal_C), -1.0, 1.0)) / kDeg;
  double sum = 0.0;
  const Intrinsics& K = frame.intrinsics;
  for (const auto i : plane.inliers)
    sum += (T_W_C * K.backProject(i % K.width, i / K.width, frame.depth[std::size_t(i)])).z();
  check.offset_mm = plane.inliers.empty() ? 0.0 : sum / double(plane.inliers.size()) * 1e3;
  check.agrees = check.angle_deg <= max_deg && std::abs(check.offset_mm) <= max_mm;
  check.message = printed("the calibration's table and the plane found in the data differ by %.2f deg and %.1f mm",
                          check.angle_deg, check.offset_mm) +
                  (check.agrees ? printed(" (within %.0f deg and %.0f mm)", max_deg, max_mm)
                                : printed(": more than %.0f deg or %.0f mm; the segmenter crops the table with this "
                                          "calibration, so it may take table for object or cut the object's foot off; "
                                          "calibrate again (aom calibrate) or import without --calibration to use the "
                                          "table found in the data",
                                          max_deg, max_mm));
  return check;
}

void writeTableYaml(const std::string& path, const TableReport& r) {
  std::ostringstream out;
  out << "# The table found in the data (aom): the largest plane facing the camera (PCL RANSAC, refined by least\n"
         "# squares on its inliers), camera frame (x right, y down, z forward, metres).\n";
  const TablePlane& p = r.plane;
  out << "plane:\n"
      << printed("  normal_C: [%.6f, %.6f, %.6f]\n", p.normal_C.x(), p.normal_C.y(), p.normal_C.z())
      << printed("  camera_height_m: %.5f\n", p.distance)
      << printed("  inlier_share: %.4f\n", p.inlier_share) << "  inliers: " << p.inliers.size() << "\n"
      << "  pixels_with_depth: " << p.valid_pixels << "\n"
      << printed("  rms_mm: %.2f\n", p.rms_mm) << printed("  facing_deg: %.2f\n", p.facing_deg)
      << "  planes_refused_as_edge_on: " << p.planes_refused << "\n";
  out << "objects_above: " << r.objects << printed("\nobject_min_height_m: %.4f\n", r.object_min_height);
  out << "pose_source: \"" << r.pose_source << "\"\n";
  if (r.from_data) out << "origin: \"" << r.from_data->reason << "\"\n";
  out << "T_W_C: [";
  for (int i = 0; i < 16; ++i) out << (i == 0 ? "" : i % 4 == 0 ? ",\n        " : ", ") << printed("%.9f", r.T_W_C(i / 4, i % 4));
  out << "]\n";
  if (r.check)
    out << "calibration_check:\n"
        << printed("  angle_deg: %.3f\n  offset_mm: %.2f\n", r.check->angle_deg, r.check->offset_mm)
        << "  agrees: " << (r.check->agrees ? "true" : "false") << "\n  message: \"" << r.check->message << "\"\n";
  const std::filesystem::path target(path);
  if (target.has_parent_path()) std::filesystem::create_directories(target.parent_path());
  writeFileWhole(path, {out.str()});
}

}  // namespace aom::scene
