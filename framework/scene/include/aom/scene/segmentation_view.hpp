#pragma once
// What one frame's segmentation looked like, for people: table.yaml (the
// plane, T_W_C's source, the calibration check) and segmentation.png (the
// overlay). Called by `aom run` on the first segmented frame and by
// `aom segment`.
#include <string>
#include <vector>

#include <aom/segmenter.hpp>

#include "aom/scene/table_frame.hpp"

namespace aom::scene {

constexpr const char* kTableFile = "table.yaml";
constexpr const char* kOverlayFile = "segmentation.png";

struct ViewRequest {
  Eigen::Vector2d workspace_centre_W = Eigen::Vector2d::Zero();  ///< where the segmenter looks first (table frame)
  bool calibrated = true;   ///< frame.T_W_C is a given calibration (checked); false: it came from this frame's plane
  std::string pose_source;  ///< where frame.T_W_C came from, for table.yaml
};

struct ViewSummary {
  std::vector<std::string> lines;     ///< what was found, for the log and segmentation.txt
  std::vector<std::string> warnings;  ///< the calibration disagrees with the data, nothing segmented, ...
  TableReport table;
};

/// Writes table.yaml and segmentation.png into `folder`. Throws Error when no table plane is found.
ViewSummary writeSegmentationView(const std::string& folder, const RgbdFrame& frame, const Segmentation& segmentation,
                                  const ViewRequest& request);

}  // namespace aom::scene
