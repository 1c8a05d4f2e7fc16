#pragma once
// The `pipeline:` section of a config: settings of the modelling loops that
// belong to no plugin. Declared like a plugin's parameters, so the host
// validates them with the same rules and messages and `aom plugins pipeline`
// prints the table.
#include <aom/params.hpp>

namespace aom::core {

/// Every key of the `pipeline:` section with its default, unit and range.
const ParamSchema& pipelineSchema();

}  // namespace aom::core
