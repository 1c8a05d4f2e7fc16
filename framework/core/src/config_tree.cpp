#include "aom/core/config_tree.hpp"

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include <yaml-cpp/yaml.h>

namespace aom::core {
namespace fs = std::filesystem;

ConfigNode ConfigNode::scalar(std::string value, Location location) {
  ConfigNode node;
  node.type_ = Type::Scalar;
  node.scalar_ = std::move(value);
  node.location_ = std::move(location);
  return node;
}
ConfigNode ConfigNode::map(Location location) {
  ConfigNode node;
  node.type_ = Type::Map;
  node.location_ = std::move(location);
  return node;
}
ConfigNode ConfigNode::sequence(Location location) {
  ConfigNode node;
  node.type_ = Type::Sequence;
  node.location_ = std::move(location);
  return node;
}

std::string ConfigNode::describe() const {
  switch (type_) {
    case Type::Null: return "empty";
    case Type::Scalar: return "'" + scalar_ + "'";
    case Type::Sequence: return "a list";
    case Type::Map: return "a map";
  }
  return "?";
}

const ConfigNode* ConfigNode::find(const std::string& key) const {
  for (std::size_t i = 0; i < keys_.size(); ++i)
    if (keys_[i] == key) return &items_[i];
  return nullptr;
}
ConfigNode* ConfigNode::find(const std::string& key) {
  return const_cast<ConfigNode*>(static_cast<const ConfigNode*>(this)->find(key));
}
std::optional<Location> ConfigNode::keyLocation(const std::string& key) const {
  for (std::size_t i = 0; i < keys_.size(); ++i)
    if (keys_[i] == key) return key_locations_[i];
  return std::nullopt;
}
void ConfigNode::set(const std::string& key, ConfigNode value, Location key_location) {
  for (std::size_t i = 0; i < keys_.size(); ++i)
    if (keys_[i] == key) {
      items_[i] = std::move(value);
      key_locations_[i] = std::move(key_location);
      return;
    }
  keys_.push_back(key);
  key_locations_.push_back(std::move(key_location));
  items_.push_back(std::move(value));
}
void ConfigNode::erase(const std::string& key) {
  for (std::size_t i = 0; i < keys_.size(); ++i)
    if (keys_[i] == key) {
      keys_.erase(keys_.begin() + long(i));
      key_locations_.erase(key_locations_.begin() + long(i));
      items_.erase(items_.begin() + long(i));
      return;
    }
}

namespace {

Location at(const std::string& file, const YAML::Mark& mark) {
  return {file, mark.line >= 0 ? mark.line + 1 : 0};
}

ConfigNode convert(const YAML::Node& yaml, const std::string& file, const Location& fallback, Problems& problems) {
  const Location here = yaml.Mark().line >= 0 ? at(file, yaml.Mark()) : fallback;
  switch (yaml.Type()) {
    case YAML::NodeType::Scalar: return ConfigNode::scalar(yaml.Scalar(), here);
    case YAML::NodeType::Sequence: {
      ConfigNode node = ConfigNode::sequence(here);
      for (const auto& item : yaml) node.items().push_back(convert(item, file, here, problems));
      return node;
    }
    case YAML::NodeType::Map: {
      ConfigNode node = ConfigNode::map(here);
      for (const auto& entry : yaml) {
        const Location key_location = at(file, entry.first.Mark());
        if (!entry.first.IsScalar()) {
          problems.add(key_location, "", "map keys must be plain words");
          continue;
        }
        const std::string key = entry.first.Scalar();
        if (node.find(key) != nullptr) {
          problems.add(key_location, key,
                       "duplicate key (first set at line " + std::to_string(node.keyLocation(key)->line) +
                           "); keep one");
          continue;
        }
        node.set(key, convert(entry.second, file, key_location, problems), key_location);
      }
      return node;
    }
    default: {
      ConfigNode node;  // null or undefined
      node.relocate(here);
      return node;
    }
  }
}

ConfigNode parse(const std::string& text, const std::string& name, Problems& problems) {
  try {
    const YAML::Node yaml = YAML::Load(text);
    return convert(yaml, name, {name, 1}, problems);
  } catch (const YAML::Exception& e) {
    problems.add(at(name, e.mark), "", "YAML syntax error: " + e.msg);
    return ConfigNode();
  }
}

bool isInstanceMap(const ConfigNode& node) { return node.isMap() && node.find("plugin") != nullptr; }

ConfigNode loadWithExtends(const std::string& path, std::vector<std::string>& chain, Problems& problems,
                           const Location& included_from) {
  std::error_code status;  // a name too long for the file system is a missing file, not an exception (fuzz_config)
  std::string canonical = fs::weakly_canonical(path, status).string();
  if (status) canonical = fs::path(path).lexically_normal().string();
  for (const auto& seen : chain)
    if (seen == canonical) {
      problems.add(included_from, "extends", "'" + path + "' is already being read: extends chains form a cycle");
      return ConfigNode();
    }
  std::ifstream in(path);
  if (!in) {
    std::error_code missing;
    const bool exists = fs::exists(path, missing);
    problems.add(included_from, included_from.file.empty() ? "" : "extends",
                 "cannot read '" + path + "': " + (exists ? "permission denied" : missing ? missing.message() : "no such file"));
    return ConfigNode();
  }
  std::stringstream text;
  text << in.rdbuf();
  ConfigNode root = parse(text.str(), path, problems);
  if (root.isNull()) return ConfigNode::map({path, 1});
  if (!root.isMap()) {
    problems.add(root.location(), "", "a config must be a map of keys (instances and settings); got " + root.describe());
    return ConfigNode::map({path, 1});
  }
  const ConfigNode* extends = root.find("extends");
  if (extends == nullptr) return root;

  const Location extends_at = *root.keyLocation("extends");
  std::vector<std::string> parents;
  if (extends->isScalar()) parents.push_back(extends->value());
  else if (extends->isSequence())
    for (const auto& item : extends->items())
      if (item.isScalar()) parents.push_back(item.value());
  if (parents.empty()) {
    problems.add(extends_at, "extends", "expected a file name or a list of file names; got " + extends->describe());
    root.erase("extends");
    return root;
  }
  chain.push_back(canonical);
  ConfigNode merged = ConfigNode::map({path, 1});
  for (const auto& parent : parents) {
    const fs::path parent_path = fs::path(parent).is_absolute() ? fs::path(parent)
                                                                 : (fs::path(path).parent_path() / parent).lexically_normal();
    mergeInto(merged, loadWithExtends(parent_path.string(), chain, problems, extends_at));
  }
  chain.pop_back();
  root.erase("extends");
  mergeInto(merged, root);
  return merged;
}

}  // namespace

ConfigNode loadConfigFile(const std::string& path, Problems& problems) {
  std::vector<std::string> chain;
  return loadWithExtends(path, chain, problems, {path, 0});
}

ConfigNode loadConfigText(const std::string& text, const std::string& name, Problems& problems) {
  ConfigNode root = parse(text, name, problems);
  if (root.isNull()) return ConfigNode::map({name, 1});
  if (!root.isMap()) {
    problems.add(root.location(), "", "a config must be a map of keys; got " + root.describe());
    return ConfigNode::map({name, 1});
  }
  return root;
}

void mergeInto(ConfigNode& parent, const ConfigNode& child) {
  if (!parent.isMap() || !child.isMap()) {
    parent = child;
    return;
  }
  for (std::size_t i = 0; i < child.entryCount(); ++i) {
    const std::string& key = child.keyAt(i);
    const ConfigNode& value = child.valueAt(i);
    ConfigNode* existing = parent.find(key);
    const bool plugin_changes = existing != nullptr && isInstanceMap(*existing) && isInstanceMap(value) &&
                                existing->find("plugin")->value() != value.find("plugin")->value();
    if (existing != nullptr && existing->isMap() && value.isMap() && !plugin_changes) {
      mergeInto(*existing, value);
    } else {
      parent.set(key, value, child.keyLocationAt(i));
    }
  }
}

// Command-line values have no line: every node gets the override's location.
void relocate(ConfigNode& node, const Location& where) {
  node.relocate(where);
  for (std::size_t i = 0; i < node.items().size(); ++i) relocate(node.items()[i], where);
}

void applyOverrides(ConfigNode& root, const std::vector<std::string>& overrides, Problems& problems) {
  for (std::size_t n = 0; n < overrides.size(); ++n) {
    const std::string& text = overrides[n];
    const Location where{"--set " + text, 0};
    const auto equals = text.find('=');
    if (equals == std::string::npos || equals == 0) {
      problems.add(where, "", "expected KEY=VALUE with a dotted key, e.g. --set registration.max_iterations=20");
      continue;
    }
    const std::string dotted = text.substr(0, equals);
    Problems parse_problems;
    ConfigNode value = parse(text.substr(equals + 1), where.file, parse_problems);
    if (!parse_problems.empty()) {
      problems.add(where, dotted, "the value is not valid YAML");
      continue;
    }
    relocate(value, where);
    if (value.isNull()) value = ConfigNode::scalar("", where);

    ConfigNode* node = &root;
    std::stringstream parts(dotted);
    std::string part;
    std::vector<std::string> path;
    while (std::getline(parts, part, '.')) path.push_back(part);
    for (std::size_t i = 0; i + 1 < path.size(); ++i) {
      ConfigNode* child = node->find(path[i]);
      if (child == nullptr || !child->isMap()) {
        node->set(path[i], ConfigNode::map(where), where);
        child = node->find(path[i]);
      }
      node = child;
    }
    node->set(path.back(), value, where);
  }
}

namespace {

std::string expand(const std::string& text, const Location& where, const std::string& key, Problems& problems) {
  std::string out;
  for (std::size_t i = 0; i < text.size();) {
    if (text.compare(i, 3, "$${") == 0) {
      out += "${";
      i += 3;
      continue;
    }
    if (text.compare(i, 2, "${") != 0) {
      out += text[i++];
      continue;
    }
    const auto close = text.find('}', i);
    if (close == std::string::npos) {
      problems.add(where, key, "unclosed '${' in '" + text + "'; write ${NAME} or $${ for a literal");
      return text;
    }
    std::string inner = text.substr(i + 2, close - i - 2);
    std::optional<std::string> fallback;
    if (const auto dash = inner.find(":-"); dash != std::string::npos) {
      fallback = inner.substr(dash + 2);
      inner = inner.substr(0, dash);
    }
    const char* value = std::getenv(inner.c_str());
    if (value != nullptr && *value != '\0') out += value;
    else if (fallback) out += *fallback;
    else problems.add(where, key, "environment variable " + inner + " is not set; set it or write ${" + inner + ":-default}");
    i = close + 1;
  }
  return out;
}

}  // namespace

void expandEnvironment(ConfigNode& node, Problems& problems, const std::string& key_prefix) {
  if (node.isScalar()) {
    if (node.value().find('$') != std::string::npos)
      node.setValue(expand(node.value(), node.location(), key_prefix, problems));
  } else if (node.isSequence()) {
    for (auto& item : node.items()) expandEnvironment(item, problems, key_prefix);
  } else if (node.isMap()) {
    for (std::size_t i = 0; i < node.entryCount(); ++i)
      expandEnvironment(node.valueAt(i), problems, key_prefix.empty() ? node.keyAt(i) : key_prefix + "." + node.keyAt(i));
  }
}

namespace {

void emit(YAML::Emitter& out, const ConfigNode& node) {
  switch (node.type()) {
    case ConfigNode::Type::Null: out << YAML::Null; break;
    case ConfigNode::Type::Scalar: out << node.value(); break;
    case ConfigNode::Type::Sequence:
      out << YAML::Flow << YAML::BeginSeq;
      for (const auto& item : node.items()) emit(out, item);
      out << YAML::EndSeq;
      break;
    case ConfigNode::Type::Map:
      out << YAML::BeginMap;
      for (std::size_t i = 0; i < node.entryCount(); ++i) {
        out << YAML::Key << node.keyAt(i) << YAML::Value;
        emit(out, node.valueAt(i));
      }
      out << YAML::EndMap;
      break;
  }
}

}  // namespace

std::string toYaml(const ConfigNode& root) {
  YAML::Emitter out;
  emit(out, root);
  return std::string(out.c_str()) + "\n";
}

}  // namespace aom::core
