#include "aom/core/param_check.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <sstream>

#include "aom/core/diagnostics.hpp"

namespace aom::core {
namespace {

std::optional<std::int64_t> parseInt(const std::string& text) {
  if (text.empty()) return std::nullopt;
  char* end = nullptr;
  errno = 0;
  const long long value = std::strtoll(text.c_str(), &end, 10);
  if (errno != 0 || *end != '\0') return std::nullopt;
  return value;
}

std::optional<double> parseReal(const std::string& text) {
  if (text.empty()) return std::nullopt;
  char* end = nullptr;
  errno = 0;
  const double value = std::strtod(text.c_str(), &end);
  if (errno != 0 || *end != '\0' || !std::isfinite(value)) return std::nullopt;
  return value;
}

std::string number(double value) {
  std::ostringstream out;
  out.precision(12);
  out << value;
  return out.str();
}

template <class T, class Parse>
std::optional<std::vector<T>> parseList(const ConfigNode& node, Parse parse, const char* element, std::string& error) {
  if (!node.isSequence()) {
    error = std::string("expected a list of ") + element + ", like [1, 2, 3]; got " + node.describe();
    return std::nullopt;
  }
  std::vector<T> values;
  for (std::size_t i = 0; i < node.items().size(); ++i) {
    const ConfigNode& item = node.items()[i];
    const auto value = item.isScalar() ? parse(item.value()) : std::nullopt;
    if (!value) {
      error = std::string("element ") + std::to_string(i) + ": expected " + element + ", got " + item.describe();
      return std::nullopt;
    }
    values.push_back(*value);
  }
  return values;
}

}  // namespace

std::optional<ParamValue> toParamValue(const ParamSpec& spec, const ConfigNode& node, std::string& error) {
  const auto scalar_expected = [&](const char* what) -> std::optional<ParamValue> {
    error = std::string("expected ") + what + ", got " + node.describe();
    return std::nullopt;
  };
  switch (spec.type) {
    case ParamType::Bool:
      if (node.isScalar() && node.value() == "true") return ParamValue(true);
      if (node.isScalar() && node.value() == "false") return ParamValue(false);
      return scalar_expected("true or false");
    case ParamType::Int:
      if (node.isScalar())
        if (const auto v = parseInt(node.value())) return ParamValue(*v);
      return scalar_expected("an integer");
    case ParamType::Real:
      if (node.isScalar())
        if (const auto v = parseReal(node.value())) return ParamValue(*v);
      return scalar_expected("a number");
    case ParamType::String:
    case ParamType::Path:
    case ParamType::Instance:
      if (node.isScalar()) return ParamValue(node.value());
      if (node.isNull()) return ParamValue(std::string());
      return scalar_expected(spec.type == ParamType::Instance ? "an instance id" : "a string");
    case ParamType::RealList:
      if (auto v = parseList<double>(node, parseReal, "numbers", error)) return ParamValue(std::move(*v));
      return std::nullopt;
    case ParamType::IntList:
      if (auto v = parseList<std::int64_t>(node, parseInt, "integers", error)) return ParamValue(std::move(*v));
      return std::nullopt;
    case ParamType::StringList:
      if (auto v = parseList<std::string>(node, [](const std::string& s) { return std::optional<std::string>(s); },
                                          "strings", error))
        return ParamValue(std::move(*v));
      return std::nullopt;
  }
  return std::nullopt;
}

std::string describeRange(const ParamSpec& spec) {
  std::string rule;
  if (spec.min_value && spec.max_value) rule = "[" + number(*spec.min_value) + ", " + number(*spec.max_value) + "]";
  else if (spec.min_value) rule = ">= " + number(*spec.min_value);
  else if (spec.max_value) rule = "<= " + number(*spec.max_value);
  if (!rule.empty() && !spec.unit.empty()) rule += " " + spec.unit;
  return rule;
}

std::string describeRule(const ParamSpec& spec) {
  std::string rule = describeRange(spec);
  if (!spec.choices.empty()) rule = "one of: " + joined(spec.choices);
  if (spec.length) rule += (rule.empty() ? "" : ", ") + std::to_string(*spec.length) + " elements";
  if (spec.type == ParamType::Instance) rule = "id of a " + spec.instance_kind + " instance";
  if (spec.type == ParamType::Path && spec.path_must_exist) rule = "must exist";
  return rule;
}

std::string checkValueRules(const ParamSpec& spec, const ParamValue& value) {
  const auto check_number = [&](double v) -> std::string {
    if ((spec.min_value && v < *spec.min_value) || (spec.max_value && v > *spec.max_value))
      return number(v) + " is out of range " + describeRange(spec);
    return "";
  };
  if (const auto* v = std::get_if<std::int64_t>(&value)) return check_number(double(*v));
  if (const auto* v = std::get_if<double>(&value)) return check_number(*v);
  if (const auto* v = std::get_if<std::string>(&value)) {
    if (!spec.choices.empty() && std::find(spec.choices.begin(), spec.choices.end(), *v) == spec.choices.end())
      return "'" + *v + "' is not one of: " + joined(spec.choices) + didYouMean(*v, spec.choices);
    return "";
  }
  const auto check_list = [&](const auto& items) -> std::string {
    if (spec.length && items.size() != *spec.length)
      return "expected " + std::to_string(*spec.length) + " elements, got " + std::to_string(items.size());
    for (std::size_t i = 0; i < items.size(); ++i) {
      if constexpr (std::is_arithmetic_v<std::decay_t<decltype(items[i])>>) {
        if (std::string problem = check_number(double(items[i])); !problem.empty())
          return "element " + std::to_string(i) + ": " + problem;
      } else if (!spec.choices.empty() &&
                 std::find(spec.choices.begin(), spec.choices.end(), items[i]) == spec.choices.end()) {
        return "element " + std::to_string(i) + ": '" + items[i] + "' is not one of: " + joined(spec.choices);
      }
    }
    return "";
  };
  if (const auto* v = std::get_if<std::vector<double>>(&value)) return check_list(*v);
  if (const auto* v = std::get_if<std::vector<std::int64_t>>(&value)) return check_list(*v);
  if (const auto* v = std::get_if<std::vector<std::string>>(&value)) return check_list(*v);
  return "";
}

}  // namespace aom::core
