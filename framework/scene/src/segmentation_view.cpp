// table.yaml and segmentation.png for one segmented frame.
#include "aom/scene/segmentation_view.hpp"

#include <algorithm>
#include <cstdio>
#include <filesystem>

#include "aom/scene/overlay.hpp"

namespace aom::scene {
namespace {

std::string printed(const char* format, double a, double b = 0, double c = 0, double d = 0) {
  char text[320];
  std::snprintf(text, sizeof text, format, a, b, c, d);
  return text;
}

double distanceToCentre(const Pose3& T_W_C, const Eigen::Vector3d& p_C, const Eigen::Vector2d& centre_W) {
  return ((T_W_C * p_C).head<2>() - centre_W).norm();
}

/// Share of the object's pixels inside the mask.
double overlap(const SceneObject& object, const ImageMask& mask) {
  if (mask.data.empty()) return 0.0;
  std::size_t inside = 0;
  for (const auto i : object.pixels) inside += mask.data[std::size_t(i)] != 0;
  return double(inside) / double(object.pixels.size());
}

std::vector<std::int32_t> maskPixels(const ImageMask& mask) {
  std::vector<std::int32_t> pixels;
  for (std::size_t i = 0; i < mask.data.size(); ++i)
    if (mask.data[i]) pixels.push_back(std::int32_t(i));
  return pixels;
}

}  // namespace

ViewSummary writeSegmentationView(const std::string& folder, const RgbdFrame& frame, const Segmentation& segmentation,
                                  const ViewRequest& request) {
  ViewSummary summary;
  TableReport& table = summary.table;
  table.plane = estimateTablePlane(frame);
  const std::vector<SceneObject> objects = objectsAbovePlane(frame, table.plane, {}, &table.object_min_height);
  table.objects = objects.size();
  table.T_W_C = frame.T_W_C;
  table.pose_source = request.pose_source;
  table.from_data = tableFrameFromData(frame, table.plane, objects);
  if (request.calibrated) table.check = checkCalibration(frame, table.plane, frame.T_W_C);
  writeTableYaml((std::filesystem::path(folder) / kTableFile).string(), table);

  summary.lines.push_back(printed("table plane: %.1f%% of the %.0f pixels with depth within 1 cm, RMS %.1f mm, ",
                                  table.plane.inlier_share * 100, double(table.plane.valid_pixels), table.plane.rms_mm) +
                          printed("camera %.3f m above it, seen at %.1f deg", table.plane.distance, table.plane.facing_deg));
  summary.lines.push_back(printed("%.0f object(s) stand above the table (higher than %.1f mm, at least 300 pixels)",
                                  double(objects.size()), table.object_min_height * 1e3));
  summary.lines.push_back("T_W_C: " + request.pose_source);
  if (table.check) (table.check->agrees ? summary.lines : summary.warnings).push_back(table.check->message);

  OverlayContent content;
  content.table_pixels = table.plane.inliers;
  content.chosen_pixels = maskPixels(segmentation.mask);
  const Eigen::Vector2d& centre = request.workspace_centre_W;
  const std::string centre_text = printed("(%.2f, %.2f)", centre.x(), centre.y());
  double chosen_distance = 0.0;
  if (segmentation.found) {
    chosen_distance = (segmentation.centroid_W.head<2>() - centre).norm();
    content.chosen_label = printed("chosen: %.2f m", chosen_distance);
  } else {
    summary.warnings.push_back("nothing segmented: " + segmentation.reason);
  }
  std::vector<double> other_distances;
  for (const auto& object : objects) {
    if (segmentation.found && overlap(object, segmentation.mask) >= 0.5) continue;  // the chosen one
    const double d = distanceToCentre(frame.T_W_C, object.centroid_C, centre);
    other_distances.push_back(d);
    content.others.push_back({object.pixels, printed("%.2f m", d)});
  }
  std::sort(other_distances.begin(), other_distances.end());
  std::string others_text;
  for (const double d : other_distances) others_text += (others_text.empty() ? "" : ", ") + printed("%.2f", d);
  const std::string chosen_line =
      segmentation.found
          ? printed("object: %.0f points, centroid (%.3f, %.3f, %.3f) m, ", double(segmentation.object_W.size()),
                    segmentation.centroid_W.x(), segmentation.centroid_W.y(), segmentation.centroid_W.z()) +
                "chosen as the cluster nearest the workspace centre " + centre_text + printed(": %.2f m", chosen_distance)
          : "object: none (" + segmentation.reason + ")";
  summary.lines.push_back(chosen_line);
  summary.lines.push_back(other_distances.empty() ? std::string("no other object above the table")
                                                  : "other objects above the table, m from the workspace centre: " + others_text);

  content.caption.push_back("green: the segmented object; blue: table plane inliers (" +
                            printed("%.1f%%", table.plane.inlier_share * 100) + "); orange: other objects");
  content.caption.push_back(segmentation.found ? "chosen: the cluster nearest the workspace centre " + centre_text +
                                                     printed(" (%.2f m)", chosen_distance) +
                                                     (others_text.empty() ? "" : "; others at " + others_text + " m")
                                               : "nothing segmented: " + segmentation.reason);
  content.caption.push_back("T_W_C: " + request.pose_source);
  if (table.check)
    content.caption.push_back(printed("calibration vs data: %.2f deg, %.1f mm", table.check->angle_deg,
                                      table.check->offset_mm) +
                              (table.check->agrees ? " (agrees)" : " - DISAGREES (more than 2 deg or 5 mm)"));
  writeOverlayPng((std::filesystem::path(folder) / kOverlayFile).string(), frame, content);
  return summary;
}

}  // namespace aom::scene
