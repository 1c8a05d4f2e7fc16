#pragma once
// Numbers as the push planners write them in their reasons. Library-internal.
#include <iomanip>
#include <sstream>
#include <string>

namespace aom::plugins {

/// `value` with `digits` decimals.
inline std::string fixed(double value, int digits) {
  std::ostringstream out;
  out << std::fixed << std::setprecision(digits) << value;
  return out.str();
}

}  // namespace aom::plugins
