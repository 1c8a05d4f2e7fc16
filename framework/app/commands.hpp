#pragma once
// The subcommands of the aom program. Exit codes: 0 success, 1 a run failed,
// 2 the config or the command line is invalid.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace aom::app {

constexpr int kExitOk = 0;
constexpr int kExitFailure = 1;
constexpr int kExitInvalid = 2;

struct ConfigOptions {
  std::string config;                    ///< empty: the embedded default
  std::vector<std::string> overrides;    ///< --set
  std::optional<std::uint64_t> seed;     ///< --seed
  std::vector<std::string> plugin_paths; ///< --plugin-path
};

struct RunRequest {
  ConfigOptions options;
  std::optional<std::string> out;     ///< --out
  std::string command_line;
  bool dry_run = false;               ///< stop after constructing and configuring every instance
  std::optional<std::string> resume;  ///< --resume RUN_DIR: continue that run from its checkpoint
  int halt_after_steps = 0;           ///< test hook: exit as if killed after this checkpoint
  bool record = false;                ///< --record: keep every frame and action (TUM RGB-D layout)
};
int runCommand(const RunRequest& request);
int validateCommand(const ConfigOptions& options);
/// Settles the world and writes what the camera sees, then again after each of `pushes` pushes.
int simPreviewCommand(const ConfigOptions& options, const std::string& out, int pushes);
int pluginsCommand(const std::string& name, const std::vector<std::string>& plugin_paths);

const char* embeddedDefaultConfig();

}  // namespace aom::app

namespace aom::core {
class PluginRegistry;
struct ResolvedConfig;
}  // namespace aom::core

namespace aom::app {
/// Resolves the config; prints every problem and returns false when there are any.
bool resolveOrReport(const ConfigOptions& options, core::PluginRegistry& registry, core::ResolvedConfig& config);

}  // namespace aom::app
