#pragma once
// The `pipeline:` section of a config: settings of the modelling loops that
// belong to no plugin. Declared like a plugin's parameters, so the host
// validates them with the same rules and messages and `aom plugins pipeline`
// prints the table.
#include <map>
#include <string>

#include <aom/params.hpp>

namespace aom::core {

/// Every key of the `pipeline:` section with its default, unit and range.
const ParamSchema& pipelineSchema();

/// The watchdog's limits, pipeline.plugin_timeout_s.KIND (seconds; 0: not watched), by kind.
std::map<std::string, double> pluginTimeouts(const Params& pipeline);

}  // namespace aom::core
