#pragma once
// Loading and validating a run configuration: extends, --set, ${VAR}
// expansion, plugin discovery, and the check of every instance against its
// plugin's schema, all before anything is constructed.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <aom/params.hpp>

#include "aom/core/config_tree.hpp"
#include "aom/core/diagnostics.hpp"
#include "aom/core/plugin_registry.hpp"

namespace aom::core {

/// One configured instance, typed and complete (defaults filled in).
struct InstanceConfig {
  std::string id;
  Location location;
  const PluginEntry* plugin = nullptr;
  Params params;
  std::vector<std::string> references;  ///< ids of instances it refers to
};

struct ResolvedConfig {
  std::string source;  ///< the config file as named, or "<embedded default.yaml>"
  std::uint64_t seed = 1;
  bool record = false;                  ///< `record: true`: keep frames and actions, as aom run --record
  std::string run_name;                 ///< run folder prefix (default: the config's stem)
  std::string run_root = "runs";        ///< folder that holds run folders
  std::vector<SearchPath> plugin_paths; ///< as searched, config paths first
  std::vector<InstanceConfig> instances;  ///< in construction order (referenced first)
  Params pipeline;                        ///< the `pipeline:` section, defaults filled in (pipelineSchema())

  const InstanceConfig* find(const std::string& id) const;
  /// The resolved config as YAML: every parameter of every instance with its effective value.
  std::string toYaml() const;
};

struct ConfigRequest {
  std::string path;                     ///< config file; empty = `embedded_text`
  std::string embedded_text;            ///< used when path is empty
  std::string embedded_name = "<embedded default.yaml>";
  std::vector<std::string> overrides;   ///< --set KEY=VALUE
  std::optional<std::uint64_t> seed;    ///< --seed
  std::vector<std::string> extra_plugin_paths;  ///< searched after the config's
  bool use_default_plugin_paths = true;
};

/// The top-level keys that are not instances.
const std::vector<std::string>& reservedTopLevelKeys();

/// Everything short of constructing plugins. Problems are collected, never
/// thrown; the result is usable only when `problems` stays empty.
ResolvedConfig resolveConfig(const ConfigRequest& request, PluginRegistry& registry, Problems& problems);

}  // namespace aom::core
