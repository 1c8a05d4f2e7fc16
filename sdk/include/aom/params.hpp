#pragma once
// Parameter schemas (what a plugin accepts) and validated values (what it
// gets). A plugin declares its schema in a static `parameters()` function; the
// host reads it without constructing the plugin, validates the config against
// it and hands onConfigure() a Params object holding every key with the right
// type, in range.
#include <cstdint>
#include <deque>
#include <map>
#include <optional>
#include <sstream>
#include <string>
#include <utility>
#include <variant>
#include <vector>

#include "errors.hpp"

namespace aom {

enum class ParamType : std::uint8_t {
  Bool,
  Int,
  Real,
  String,      ///< free text, or one of `choices`
  Path,        ///< a file or folder; relative paths resolve against the config file
  Instance,    ///< the id of another instance of the config, of `instance_kind`
  RealList,
  IntList,
  StringList,
};

inline const char* toString(ParamType type) {
  switch (type) {
    case ParamType::Bool: return "bool";
    case ParamType::Int: return "int";
    case ParamType::Real: return "real";
    case ParamType::String: return "string";
    case ParamType::Path: return "path";
    case ParamType::Instance: return "instance";
    case ParamType::RealList: return "real[]";
    case ParamType::IntList: return "int[]";
    case ParamType::StringList: return "string[]";
  }
  return "?";
}

using ParamValue = std::variant<bool, std::int64_t, double, std::string, std::vector<double>,
                                std::vector<std::int64_t>, std::vector<std::string>>;

/// The variant alternative that holds values of a parameter type.
inline std::size_t valueIndex(ParamType type) {
  switch (type) {
    case ParamType::Bool: return 0;
    case ParamType::Int: return 1;
    case ParamType::Real: return 2;
    case ParamType::String:
    case ParamType::Path:
    case ParamType::Instance: return 3;
    case ParamType::RealList: return 4;
    case ParamType::IntList: return 5;
    case ParamType::StringList: return 6;
  }
  return 3;
}

inline std::string formatValue(const ParamValue& value) {
  std::ostringstream out;
  out.precision(12);
  const auto list = [&](const auto& items) {
    out << '[';
    for (std::size_t i = 0; i < items.size(); ++i) out << (i ? ", " : "") << items[i];
    out << ']';
  };
  std::visit(
      [&](const auto& v) {
        using T = std::decay_t<decltype(v)>;
        if constexpr (std::is_same_v<T, bool>) out << (v ? "true" : "false");
        else if constexpr (std::is_same_v<T, std::int64_t> || std::is_same_v<T, double>) out << v;
        else if constexpr (std::is_same_v<T, std::string>) out << v;
        else list(v);
      },
      value);
  return out.str();
}

/// One declared parameter. Build it through ParamSchema's functions and the
/// chained setters below.
struct ParamSpec {
  std::string key;
  ParamType type = ParamType::String;
  std::optional<ParamValue> default_value;  ///< empty: the key is required
  std::string unit;                         ///< "m", "rad", "px", ... or empty
  std::optional<double> min_value;          ///< inclusive; numbers and each list element
  std::optional<double> max_value;          ///< inclusive
  std::vector<std::string> choices;         ///< String only: the allowed values
  std::optional<std::size_t> length;        ///< lists only: exact number of elements
  std::string instance_kind;                ///< Instance only: required kind
  bool path_must_exist = false;             ///< Path only
  std::string description;

  ParamSpec& range(double lo, double hi) { min_value = lo; max_value = hi; return *this; }
  ParamSpec& atLeast(double lo) { min_value = lo; return *this; }
  ParamSpec& atMost(double hi) { max_value = hi; return *this; }
  ParamSpec& elements(std::size_t n) { length = n; return *this; }
  ParamSpec& mustExist() { path_must_exist = true; return *this; }
  /// No default: the config must set this key.
  ParamSpec& required() { default_value.reset(); return *this; }
};

/// The parameters a plugin accepts, in declaration order.
class ParamSchema {
 public:
  ParamSpec& flag(std::string key, bool value, std::string description) {
    return add(std::move(key), ParamType::Bool, value, "", std::move(description));
  }
  ParamSpec& integer(std::string key, std::int64_t value, std::string unit, std::string description) {
    return add(std::move(key), ParamType::Int, value, std::move(unit), std::move(description));
  }
  ParamSpec& real(std::string key, double value, std::string unit, std::string description) {
    return add(std::move(key), ParamType::Real, value, std::move(unit), std::move(description));
  }
  ParamSpec& text(std::string key, std::string value, std::string description) {
    return add(std::move(key), ParamType::String, std::move(value), "", std::move(description));
  }
  /// A string restricted to `choices`; `value` must be one of them.
  ParamSpec& choice(std::string key, std::string value, std::vector<std::string> choices,
                    std::string description) {
    ParamSpec& spec = add(std::move(key), ParamType::String, std::move(value), "", std::move(description));
    spec.choices = std::move(choices);
    return spec;
  }
  ParamSpec& path(std::string key, std::string value, std::string description) {
    return add(std::move(key), ParamType::Path, std::move(value), "", std::move(description));
  }
  /// The id of another instance, of the given kind (a sim camera's world).
  ParamSpec& instance(std::string key, std::string kind, std::string value, std::string description) {
    ParamSpec& spec = add(std::move(key), ParamType::Instance, std::move(value), "", std::move(description));
    spec.instance_kind = std::move(kind);
    return spec;
  }
  ParamSpec& reals(std::string key, std::vector<double> value, std::string unit, std::string description) {
    return add(std::move(key), ParamType::RealList, std::move(value), std::move(unit), std::move(description));
  }
  ParamSpec& integers(std::string key, std::vector<std::int64_t> value, std::string unit,
                      std::string description) {
    return add(std::move(key), ParamType::IntList, std::move(value), std::move(unit), std::move(description));
  }
  ParamSpec& texts(std::string key, std::vector<std::string> value, std::string description) {
    return add(std::move(key), ParamType::StringList, std::move(value), "", std::move(description));
  }

  const std::deque<ParamSpec>& specs() const { return specs_; }
  const ParamSpec* find(const std::string& key) const {
    for (const auto& spec : specs_)
      if (spec.key == key) return &spec;
    return nullptr;
  }

 private:
  ParamSpec& add(std::string key, ParamType type, ParamValue value, std::string unit, std::string description) {
    ParamSpec spec;
    spec.key = std::move(key);
    spec.type = type;
    spec.default_value = std::move(value);
    spec.unit = std::move(unit);
    spec.description = std::move(description);
    specs_.push_back(std::move(spec));
    return specs_.back();
  }
  std::deque<ParamSpec> specs_;  // a deque: references returned by add() stay valid
};

/// Validated parameter values: every key of the schema, typed as declared.
class Params {
 public:
  bool flag(const std::string& key) const { return get<bool>(key); }
  std::int64_t integer(const std::string& key) const { return get<std::int64_t>(key); }
  double real(const std::string& key) const { return get<double>(key); }
  const std::string& text(const std::string& key) const { return get<std::string>(key); }
  const std::vector<double>& reals(const std::string& key) const { return get<std::vector<double>>(key); }
  const std::vector<std::int64_t>& integers(const std::string& key) const {
    return get<std::vector<std::int64_t>>(key);
  }
  const std::vector<std::string>& texts(const std::string& key) const {
    return get<std::vector<std::string>>(key);
  }

  template <class T>
  const T& get(const std::string& key) const {
    const auto it = values_.find(key);
    if (it == values_.end())
      throw ConfigError(key, "not declared in the plugin's parameters(); declare it there before reading it");
    if (const T* value = std::get_if<T>(&it->second)) return *value;
    throw ConfigError(key, "read with another type than the schema declares; use the getter of its declared type");
  }
  bool has(const std::string& key) const { return values_.count(key) != 0; }
  void set(const std::string& key, ParamValue value) { values_[key] = std::move(value); }
  const std::map<std::string, ParamValue>& values() const { return values_; }

 private:
  std::map<std::string, ParamValue> values_;
};

}  // namespace aom
