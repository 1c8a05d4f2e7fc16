#include "first_frame_view.hpp"

#include <filesystem>

#include <aom/errors.hpp>

#include "aom/core/config.hpp"
#include "aom/core/run_log.hpp"
#include "aom/scene/segmentation_view.hpp"

namespace aom::app {

Eigen::Vector2d workspaceCentre(const core::ResolvedConfig& config) {
  const core::InstanceConfig* segmenter = config.find("segmenter");
  if (segmenter == nullptr || !segmenter->params.has("start_position")) return Eigen::Vector2d::Zero();
  const std::vector<double>& start = segmenter->params.reals("start_position");
  return start.size() == 2 ? Eigen::Vector2d(start[0], start[1]) : Eigen::Vector2d::Zero();
}

FirstFrameView::FirstFrameView(core::RunLog& log, std::string folder, const core::ResolvedConfig& config)
    : log_(log), folder_(std::move(folder)), centre_(workspaceCentre(config)) {
  const core::InstanceConfig* camera = config.find("camera");
  pose_source_ = camera != nullptr ? "the camera's pose (instance '" + camera->id + "', plugin " + camera->plugin->name + ")"
                                   : "the camera's pose";
  // A resumed run showed its first frame before it was interrupted.
  done_ = std::filesystem::exists(std::filesystem::path(folder_) / scene::kTableFile);
}

void FirstFrameView::onFrameSegmented(const RgbdFrame& frame, const Segmentation& segmentation) {
  if (done_) return;
  done_ = true;
  scene::ViewRequest request;
  request.workspace_centre_W = centre_;
  request.pose_source = pose_source_;
  try {
    const scene::ViewSummary summary = scene::writeSegmentationView(folder_, frame, segmentation, request);
    for (const auto& line : summary.lines) log_.info("first frame: " + line);
    for (const auto& warning : summary.warnings) log_.warn("first frame: " + warning);
    log_.info(std::string("first frame: the segmentation is drawn in ") + scene::kOverlayFile + ", the table in " +
              scene::kTableFile);
  } catch (const Error& error) {  // a view without a table plane: the run goes on, the segmenter decides
    log_.warn(std::string("first frame: no ") + scene::kOverlayFile + " / " + scene::kTableFile + ": " + error.what());
  }
}

}  // namespace aom::app
