#pragma once
// Numbers in messages and reasons, written the same way everywhere.
#include <cstdio>
#include <string>

namespace aom {

/// `value` in fixed-point notation with `decimals` decimals ("0.182"), as
/// std::fixed with std::setprecision(decimals) writes it.
inline std::string fixed(double value, int decimals) {
  char text[64];
  const int length = std::snprintf(text, sizeof text, "%.*f", decimals, value);
  if (length >= 0 && length < int(sizeof text)) return text;
  std::string wide(std::size_t(length) + 1, '\0');  // |value| beyond 1e60
  std::snprintf(wide.data(), wide.size(), "%.*f", decimals, value);
  wide.pop_back();
  return wide;
}

}  // namespace aom
