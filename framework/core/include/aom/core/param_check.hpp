#pragma once
// Typing and checking one parameter value against its ParamSpec.
#include <optional>
#include <string>

#include <aom/params.hpp>

#include "aom/core/config_tree.hpp"

namespace aom::core {

/// Converts a config node to the spec's type. On failure returns nullopt and
/// sets `error` to a message such as "expected int, got 'abc'".
std::optional<ParamValue> toParamValue(const ParamSpec& spec, const ConfigNode& node, std::string& error);

/// Range, choices and list length; "" when the value obeys them.
std::string checkValueRules(const ParamSpec& spec, const ParamValue& value);

/// "[0.001, 1] m", ">= 1 px" or "" for numbers.
std::string describeRange(const ParamSpec& spec);
/// describeRange plus choices, list length, kinds: for the parameter table.
std::string describeRule(const ParamSpec& spec);

}  // namespace aom::core
