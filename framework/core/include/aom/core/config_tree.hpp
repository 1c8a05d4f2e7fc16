#pragma once
// A YAML document as a tree that remembers where every value was written, so
// that problems can be reported as FILE:LINE even after `extends:` merging
// and `--set` overrides. yaml-cpp stays inside config_tree.cpp.
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "aom/core/diagnostics.hpp"

namespace aom::core {

class ConfigNode {
 public:
  enum class Type { Null, Scalar, Sequence, Map };

  static ConfigNode scalar(std::string value, Location location);
  static ConfigNode map(Location location);
  static ConfigNode sequence(Location location);

  Type type() const { return type_; }
  bool isNull() const { return type_ == Type::Null; }
  bool isScalar() const { return type_ == Type::Scalar; }
  bool isMap() const { return type_ == Type::Map; }
  bool isSequence() const { return type_ == Type::Sequence; }
  const Location& location() const { return location_; }
  void relocate(Location location) { location_ = std::move(location); }
  const std::string& value() const { return scalar_; }  ///< Scalar only
  void setValue(std::string value) { scalar_ = std::move(value); }
  /// "a map", "a list", "a scalar", "empty": for messages.
  std::string describe() const;

  // Sequence
  const std::vector<ConfigNode>& items() const { return items_; }
  std::vector<ConfigNode>& items() { return items_; }

  // Map, in document order
  std::size_t entryCount() const { return keys_.size(); }
  const std::string& keyAt(std::size_t i) const { return keys_[i]; }
  const Location& keyLocationAt(std::size_t i) const { return key_locations_[i]; }
  const ConfigNode& valueAt(std::size_t i) const { return items_[i]; }
  ConfigNode& valueAt(std::size_t i) { return items_[i]; }
  const ConfigNode* find(const std::string& key) const;
  ConfigNode* find(const std::string& key);
  std::optional<Location> keyLocation(const std::string& key) const;
  /// Inserts or replaces, keeping the position of an existing key.
  void set(const std::string& key, ConfigNode value, Location key_location);
  void erase(const std::string& key);
  std::vector<std::string> keys() const { return keys_; }

 private:
  Type type_ = Type::Null;
  Location location_;
  std::string scalar_;
  std::vector<ConfigNode> items_;  ///< sequence items, or map values
  std::vector<std::string> keys_;
  std::vector<Location> key_locations_;
};

/// Reads a config file, following `extends:` (relative to the including file)
/// and merging child over parent. Problems (syntax, missing or cyclic
/// extends) are added to `problems`; the returned tree holds what could be read.
ConfigNode loadConfigFile(const std::string& path, Problems& problems);
/// Parses YAML text (the embedded default config); `name` is used in messages.
ConfigNode loadConfigText(const std::string& text, const std::string& name, Problems& problems);

/// Child over parent. Maps merge key by key; an instance map (one with a
/// `plugin` key) whose plugin differs from the parent's replaces it whole,
/// since the parent's parameters belong to the other plugin.
void mergeInto(ConfigNode& parent, const ConfigNode& child);

/// Applies `--set a.b.c=value` overrides (value parsed as YAML).
void applyOverrides(ConfigNode& root, const std::vector<std::string>& overrides, Problems& problems);

/// Replaces ${VAR} and ${VAR:-default} in every scalar; `$${` is a literal `${`.
void expandEnvironment(ConfigNode& root, Problems& problems, const std::string& key_prefix = "");

/// Writes the tree back as YAML (for the resolved config of a run).
std::string toYaml(const ConfigNode& root);

}  // namespace aom::core
