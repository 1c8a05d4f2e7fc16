#pragma once
// `aom import SRC --out RECORDING`: organised PCD clouds, TIFF pairs or a TUM
// RGB-D folder into the recording layout the replay plugins read.
#include <string>

#include <CLI/CLI.hpp>

#include "aom/scene/import.hpp"

namespace aom::app {

/// Registers the subcommand and its options on `app`; run() after parsing.
class ImportCommand {
 public:
  explicit ImportCommand(CLI::App& app);
  bool selected() const { return command_->parsed(); }
  int run() const;

 private:
  CLI::App* command_ = nullptr;
  std::string source_, out_;
  double fx_ = 0, fy_ = 0, cx_ = 0, cy_ = 0;
  scene::ImportOptions options_;
};

}  // namespace aom::app
