#pragma once
// The sweep file: a base config, the axes (variants, objects, seeds, repeat),
// a per-run time limit, the metrics to summarise and the comparison baseline.
// Problems are reported like a config's, as FILE:LINE: key: message, all at
// once and before anything runs.
#include <cstdint>
#include <string>
#include <vector>

#include "aom/core/config.hpp"
#include "aom/core/diagnostics.hpp"
#include "aom/core/plugin_registry.hpp"
#include "aom/sweep/statistics.hpp"

namespace aom::sweep {

/// One `--set KEY=VALUE` of a cell and where the sweep file wrote it.
struct Override {
  std::string text;  ///< KEY=VALUE, VALUE as YAML
  core::Location location;
};

struct Variant {
  std::string label;
  std::string config;  ///< config file of the variant's runs, relative to the working folder
  std::vector<Override> overrides;
  core::Location location;
};

struct ObjectChoice {
  std::string label;
  std::string value;  ///< for `object_key`; empty: the config's own object
  core::Location location;
  /// A recording folder as written (`recording: PATH`), set as `recording_key`
  /// instead of `object_key`: the cell replays it (a replay config's camera).
  std::string recording;
  /// What else describes this object's world (`set: {world.mass: 0.411}`),
  /// applied after the object itself.
  std::vector<Override> overrides;
};

/// The key a recording on the objects axis sets: the replay camera holds the
/// recording, and replay_arm and replay_world reach it through the camera.
inline const char* const kRecordingKey = "camera.recording";

struct SweepSpec {
  std::string source;  ///< the sweep file as named
  std::string name;
  std::string description;
  std::vector<Override> overrides;  ///< `set:` for every cell
  std::vector<Variant> variants;
  std::vector<ObjectChoice> objects;  ///< at least one
  std::string object_key = "world.object";
  std::vector<std::uint64_t> seeds;
  int repeat = 1;
  double time_limit_s = 0;  ///< 0: none
  std::vector<std::string> metrics;
  std::string baseline;  ///< variant label the others are compared with
  BootstrapSettings bootstrap;
};

/// The metrics summarised when the sweep file names none.
const std::vector<std::string>& defaultMetrics();

/// Reads and checks a sweep file (syntax, keys, types, labels, files).
SweepSpec loadSweepFile(const std::string& path, core::Problems& problems);

/// Resolves the config of every variant x object (seeds change nothing that
/// validation sees) as `aom run` would, constructing nothing. Problems in an
/// override are reported at the sweep file's line that wrote it.
void validateCellConfigs(const SweepSpec& spec, const std::vector<std::string>& plugin_paths, core::PluginRegistry& registry,
                         core::Problems& problems);

/// The overrides of one variant x object cell, in the order they apply:
/// the sweep's `set`, the variant's, then the object.
std::vector<Override> cellOverrides(const SweepSpec& spec, const Variant& variant, const ObjectChoice& object);

}  // namespace aom::sweep
