#pragma once
// What a run's first frame was segmented as, kept for people: table.yaml (the
// table found in the data, and the check of the camera's T_W_C against it)
// and segmentation.png in the run folder, with the findings in the log.
#include <string>

#include <aom/types.hpp>

#include "aom/pipeline/pipeline.hpp"

namespace aom::core {
class RunLog;
struct ResolvedConfig;
}  // namespace aom::core

namespace aom::app {

/// Where the segmenter looks first, table frame: its `start_position` when it has one, else the table origin.
Eigen::Vector2d workspaceCentre(const core::ResolvedConfig& config);

class FirstFrameView final : public pipeline::Observer {
 public:
  FirstFrameView(core::RunLog& log, std::string folder, const core::ResolvedConfig& config);
  void onFrameSegmented(const RgbdFrame& frame, const Segmentation& segmentation) override;

 private:
  core::RunLog& log_;
  std::string folder_;
  Eigen::Vector2d centre_;
  std::string pose_source_;
  bool done_ = false;
};

/// Forwards every call to two observers, in order.
class ObserverPair final : public pipeline::Observer {
 public:
  ObserverPair(pipeline::Observer& first, pipeline::Observer& second) : first_(first), second_(second) {}
  void onFrameCaptured(const RgbdFrame& f) override { first_.onFrameCaptured(f), second_.onFrameCaptured(f); }
  void onFrameSegmented(const RgbdFrame& f, const Segmentation& s) override {
    first_.onFrameSegmented(f, s), second_.onFrameSegmented(f, s);
  }
  void onAction(const pipeline::ActionRecord& a) override { first_.onAction(a), second_.onAction(a); }
  void onFrameKept(const pipeline::FrameRecord& f) override { first_.onFrameKept(f), second_.onFrameKept(f); }
  void onLoopDone(const pipeline::LoopRecord& l) override { first_.onLoopDone(l), second_.onLoopDone(l); }

 private:
  pipeline::Observer& first_;
  pipeline::Observer& second_;
};

}  // namespace aom::app
