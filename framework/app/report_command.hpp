#pragma once
// `aom report RUN_DIR` writes the run folder's report.html again from what the
// folder holds (for runs made before a report change); `aom compare RUN_A
// RUN_B [...]` prints the runs' headline figures side by side and writes one
// comparison page (--out, default compare.html in the working folder).
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

namespace aom::app {

/// Registers both subcommands on `app`; run() after parsing.
class ReportCommands {
 public:
  explicit ReportCommands(CLI::App& app);
  bool selected() const { return report_->parsed() || compare_->parsed(); }
  int run() const;

 private:
  int report() const;
  int compare() const;

  CLI::App* report_ = nullptr;
  CLI::App* compare_ = nullptr;
  std::string run_folder_;
  std::vector<std::string> compared_;
  std::string compare_out_ = "compare.html";
};

}  // namespace aom::app
