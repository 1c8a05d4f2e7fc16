#pragma once
// `aom segment RECORDING_OR_PCD --out DIR [--config C]`: one frame through the
// config's segmenter, drawn as segmentation.png with table.yaml and a text
// summary, for tuning the segmenter on real data without a robot.
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "commands.hpp"

namespace aom::app {

/// Registers the subcommand and its options on `app`; run() after parsing.
class SegmentCommand {
 public:
  explicit SegmentCommand(CLI::App& app);
  bool selected() const { return command_->parsed(); }
  int run() const;

 private:
  CLI::App* command_ = nullptr;
  std::string input_, out_, calibration_;
  std::size_t frame_ = 0;
  std::vector<int> at_;  ///< --at U,V: the pixel of the object to segment
  ConfigOptions config_;
};

}  // namespace aom::app
