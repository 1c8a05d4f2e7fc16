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

int runCommand(const ConfigOptions& options, const std::optional<std::string>& out, const std::string& command_line);
int validateCommand(const ConfigOptions& options);
int pluginsCommand(const std::string& name, const std::vector<std::string>& plugin_paths);

const char* embeddedDefaultConfig();

}  // namespace aom::app
