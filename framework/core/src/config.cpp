#include "aom/core/config.hpp"

#include <algorithm>
#include <filesystem>
#include <functional>
#include <map>
#include <regex>
#include <set>

#include <yaml-cpp/yaml.h>

#include <aom/kinds.hpp>

#include "aom/core/param_check.hpp"
#include "aom/core/pipeline_settings.hpp"

namespace aom::core {
namespace fs = std::filesystem;

const std::vector<std::string>& reservedTopLevelKeys() {
  static const std::vector<std::string> keys{"extends", "plugin_paths", "seed", "record", "run", "pipeline"};
  return keys;
}

const InstanceConfig* ResolvedConfig::find(const std::string& id) const {
  for (const auto& instance : instances)
    if (instance.id == id) return &instance;
  return nullptr;
}

namespace {

bool isKindName(const std::string& name) {
  for (const char* kind : kAllKinds)
    if (name == kind) return true;
  return false;
}

/// Paths written in a file resolve against that file's folder; paths from
/// --set or the embedded config against the working directory.
fs::path resolvePath(const std::string& value, const Location& where) {
  fs::path path(value);
  if (path.is_absolute() || where.line == 0 || where.file.rfind("<", 0) == 0) return fs::absolute(path).lexically_normal();
  return fs::absolute(fs::path(where.file).parent_path() / path).lexically_normal();
}

class Validator {
 public:
  Validator(const ConfigRequest& request, PluginRegistry& registry, Problems& problems)
      : request_(request), registry_(registry), problems_(problems) {}

  ResolvedConfig run() {
    ConfigNode root = load();
    applyOverrides(root, request_.overrides, problems_);
    expandEnvironment(root, problems_);
    config_.source = request_.path.empty() ? request_.embedded_name : request_.path;
    config_.run_name = request_.path.empty() ? "default" : fs::path(request_.path).stem().string();

    readSettings(root);
    scanPlugins();
    for (std::size_t i = 0; i < root.entryCount(); ++i) {
      const std::string& key = root.keyAt(i);
      if (std::find(reservedTopLevelKeys().begin(), reservedTopLevelKeys().end(), key) != reservedTopLevelKeys().end())
        continue;
      readTopLevelEntry(key, root.keyLocationAt(i), root.valueAt(i));
    }
    checkReferences();
    orderInstances();
    return std::move(config_);
  }

 private:
  ConfigNode load() {
    if (!request_.path.empty()) return loadConfigFile(request_.path, problems_);
    return loadConfigText(request_.embedded_text, request_.embedded_name, problems_);
  }

  void readSettings(const ConfigNode& root) {
    if (const ConfigNode* seed = root.find("seed")) {
      std::string error;
      ParamSpec spec;
      spec.type = ParamType::Int;
      spec.min_value = 0;
      const auto value = toParamValue(spec, *seed, error);
      if (!value) problems_.add(seed->location(), "seed", error + "; the seed is an integer >= 0");
      else if (std::get<std::int64_t>(*value) < 0)
        problems_.add(seed->location(), "seed", "must be >= 0; got " + seed->value());
      else config_.seed = static_cast<std::uint64_t>(std::get<std::int64_t>(*value));
    }
    if (request_.seed) config_.seed = *request_.seed;
    readRecord(root);

    if (const ConfigNode* run = root.find("run")) readRunSection(*run, *root.keyLocation("run"));
    readPipelineSection(root);

    if (const ConfigNode* paths = root.find("plugin_paths")) {
      if (!paths->isSequence()) {
        problems_.add(paths->location(), "plugin_paths", "expected a list of folders, like [../build/lib/aom/plugins]; got " +
                                                             paths->describe());
      } else {
        for (std::size_t i = 0; i < paths->items().size(); ++i) {
          const ConfigNode& item = paths->items()[i];
          const std::string key = "plugin_paths[" + std::to_string(i) + "]";
          if (!item.isScalar()) {
            problems_.add(item.location(), key, "expected a folder name; got " + item.describe());
            continue;
          }
          const fs::path folder = resolvePath(item.value(), item.location());
          if (!fs::is_directory(folder))
            problems_.add(item.location(), key,
                          "folder '" + item.value() + "' does not exist (looked for " + folder.string() +
                              "); relative paths resolve against the config file's folder");
          config_.plugin_paths.push_back({folder, "plugin_paths of " + item.location().file});
        }
      }
    }
  }

  /// `record: true` asks for what `aom run --record` does (either one is enough).
  void readRecord(const ConfigNode& root) {
    const ConfigNode* record = root.find("record");
    if (record == nullptr) return;
    std::string error;
    ParamSpec spec;
    spec.type = ParamType::Bool;
    const auto value = toParamValue(spec, *record, error);
    if (!value)
      problems_.add(record->location(), "record",
                    error + "; write record: true to keep every frame and arm action in the run folder "
                            "(as aom run --record), or record: false");
    else config_.record = std::get<bool>(*value);
  }

  void readRunSection(const ConfigNode& run, const Location& at) {
    if (!run.isMap()) {
      problems_.add(at, "run", "expected a map like {name: my_run, root: runs}; got " + run.describe());
      return;
    }
    for (std::size_t i = 0; i < run.entryCount(); ++i) {
      const std::string& key = run.keyAt(i);
      const ConfigNode& value = run.valueAt(i);
      if (key == "name" && value.isScalar() && std::regex_match(value.value(), std::regex("[A-Za-z0-9._-]+"))) {
        config_.run_name = value.value();
      } else if (key == "name") {
        problems_.add(run.keyLocationAt(i), "run.name",
                      "must be a folder name of letters, digits, '.', '_' or '-'; got " + value.describe());
      } else if (key == "root" && value.isScalar()) {
        config_.run_root = resolvePath(value.value(), value.location()).string();
      } else {
        problems_.add(run.keyLocationAt(i), "run." + key,
                      key == "root" ? "expected a folder name" : "unknown key" + didYouMean(key, {"name", "root"}) +
                                                                     " (run accepts: name, root)");
      }
    }
  }

  void readPipelineSection(const ConfigNode& root) {
    const ConfigNode* node = root.find("pipeline");
    if (node != nullptr && !node->isMap()) {
      problems_.add(*root.keyLocation("pipeline"), "pipeline",
                    "expected a map of settings like {max_loops: 4}; got " + node->describe() +
                        " (aom plugins pipeline lists the keys)");
      return;
    }
    const ConfigNode flat = node ? flattenGroups(*node, pipelineSchema())
                                 : ConfigNode::map(Location{config_.source, 0});
    readSchemaParams(pipelineSchema(), "pipeline", "the pipeline", Location{config_.source, 0}, flat,
                     config_.pipeline, nullptr);
  }

  /// A map under a key that groups settings (plugin_timeout_s: {arm: 120})
  /// becomes their dotted keys (plugin_timeout_s.arm), which the schema declares.
  static ConfigNode flattenGroups(const ConfigNode& node, const ParamSchema& schema) {
    ConfigNode flat = ConfigNode::map(node.location());
    for (std::size_t i = 0; i < node.entryCount(); ++i) {
      const std::string& key = node.keyAt(i);
      const ConfigNode& value = node.valueAt(i);
      if (!value.isMap() || !isGroup(schema, key)) {
        flat.set(key, value, node.keyLocationAt(i));
        continue;
      }
      for (std::size_t j = 0; j < value.entryCount(); ++j)
        flat.set(key + "." + value.keyAt(j), value.valueAt(j), value.keyLocationAt(j));
    }
    return flat;
  }
  static bool isGroup(const ParamSchema& schema, const std::string& key) {
    for (const auto& spec : schema.specs())
      if (spec.key.rfind(key + ".", 0) == 0) return true;
    return false;
  }

  void scanPlugins() {
    std::vector<SearchPath> paths = config_.plugin_paths;
    for (const auto& extra : request_.extra_plugin_paths) paths.push_back({extra, "--plugin-path"});
    if (request_.use_default_plugin_paths)
      for (auto& path : PluginRegistry::defaultSearchPaths()) paths.push_back(std::move(path));
    registry_.scan(paths);
    config_.plugin_paths = paths;
  }

  void readTopLevelEntry(const std::string& id, const Location& key_location, const ConfigNode& value) {
    if (value.isMap()) {
      readInstance(id, key_location, value);
      return;
    }
    if (value.isScalar() && registry_.find(value.value()) != nullptr) {
      problems_.add(key_location, id,
                    "an instance is a map with a 'plugin' key; write '" + id + ": {plugin: " + value.value() + "}'");
      return;
    }
    std::vector<std::string> candidates = reservedTopLevelKeys();
    for (const char* kind : kAllKinds) candidates.emplace_back(kind);
    problems_.add(key_location, id,
                  "unknown top-level key" + didYouMean(id, candidates) +
                      " (top-level keys are extends, plugin_paths, seed, record, run, pipeline, and instances: maps with a 'plugin' key)");
  }

  void readInstance(const std::string& id, const Location& key_location, const ConfigNode& node) {
    if (!std::regex_match(id, std::regex("[a-z][a-z0-9_]*"))) {
      problems_.add(key_location, id, "instance ids are lower_snake_case ([a-z][a-z0-9_]*)");
      return;
    }
    const ConfigNode* plugin_node = node.find("plugin");
    if (plugin_node == nullptr) {
      problems_.add(key_location, id, "missing required key 'plugin'; add plugin: NAME (aom plugins lists the installed ones)");
      return;
    }
    const Location plugin_at = *node.keyLocation("plugin");
    if (!plugin_node->isScalar() || plugin_node->value().empty()) {
      problems_.add(plugin_at, id + ".plugin", "expected a plugin name; got " + plugin_node->describe());
      return;
    }
    const std::string& name = plugin_node->value();
    const auto found = registry_.findAll(name);
    if (found.empty()) {
      std::string message = "unknown plugin '" + name + "'" + didYouMean(name, registry_.names());
      message += registry_.problems().empty()
                     ? " (aom plugins lists the installed ones)"
                     : " (aom plugins lists the installed ones and " + std::to_string(registry_.problems().size()) +
                           " refused libraries)";
      problems_.add(plugin_at, id + ".plugin", message);
      return;
    }
    if (found.size() > 1) {
      problems_.add(plugin_at, id + ".plugin",
                    "plugin '" + name + "' is exported by " + found[0]->library.string() + " and " +
                        found[1]->library.string() + "; remove or rename one of them");
      return;
    }
    const PluginEntry& entry = *found.front();
    if (isKindName(id) && entry.kind != id) {
      problems_.add(plugin_at, id + ".plugin",
                    "'" + name + "' is " + withArticle(entry.kind) + " plugin, but the slot '" + id + "' takes " +
                        withArticle(id) + " plugin (aom plugins lists them by kind)");
      return;
    }
    InstanceConfig instance{id, key_location, &entry, {}, {}};
    readParams(instance, node);
    config_.instances.push_back(std::move(instance));
  }

  void readParams(InstanceConfig& instance, const ConfigNode& node) {
    readSchemaParams(instance.plugin->schema, instance.id, "plugin " + instance.plugin->name, instance.location, node,
                     instance.params, &instance);
  }

  /// The keys of `node` typed and checked against `schema` into `out`, then
  /// the defaults. `instance` receives instance references (null: none allowed).
  void readSchemaParams(const ParamSchema& schema, const std::string& owner_id, const std::string& owner,
                        const Location& owner_at, const ConfigNode& node, Params& out, InstanceConfig* instance) {
    std::vector<std::string> keys;
    for (const auto& spec : schema.specs()) keys.push_back(spec.key);
    for (std::size_t i = 0; i < node.entryCount(); ++i) {
      const std::string& key = node.keyAt(i);
      if (key == "plugin" && instance != nullptr) continue;
      const std::string dotted = owner_id + "." + key;
      const ParamSpec* spec = schema.find(key);
      if (spec == nullptr) {
        problems_.add(node.keyLocationAt(i), dotted,
                      "unknown key" + didYouMean(key, keys) +
                          (keys.empty() ? " (" + owner + " takes no parameters)"
                                        : " (" + owner + " accepts: " + joined(keys) + ")"));
        continue;
      }
      readParam(out, instance, *spec, node.valueAt(i), node.keyLocationAt(i), dotted);
    }
    for (const auto& spec : schema.specs()) {
      if (out.has(spec.key) || node.find(spec.key) != nullptr) continue;
      if (!spec.default_value) {
        problems_.add(owner_at, owner_id + "." + spec.key,
                      std::string("missing required key (") + toString(spec.type) + ", " + spec.description +
                          "); add '" + spec.key + ": VALUE' to " + owner_id);
        continue;
      }
      out.set(spec.key, *spec.default_value);
    }
  }

  void readParam(Params& out, InstanceConfig* instance, const ParamSpec& spec, const ConfigNode& value,
                 const Location& key_at, const std::string& dotted) {
    const Location at = value.location().line > 0 || value.location().file.rfind("--set", 0) == 0 ? value.location() : key_at;
    if (problems_.has(at, dotted)) return;  // e.g. a failed ${VAR} expansion: one message is enough
    std::string error;
    std::optional<ParamValue> typed = toParamValue(spec, value, error);
    if (!typed) {
      problems_.add(at, dotted, error);
      return;
    }
    if (std::string rule = checkValueRules(spec, *typed); !rule.empty()) {
      problems_.add(at, dotted, rule);
      return;
    }
    if (spec.type == ParamType::Path) {
      std::string& text = std::get<std::string>(*typed);
      if (!text.empty()) {
        const fs::path resolved = resolvePath(text, at);
        if (spec.path_must_exist && !fs::exists(resolved)) {
          problems_.add(at, dotted, "'" + text + "' does not exist (looked for " + resolved.string() +
                                        "); relative paths resolve against the config file's folder");
          return;
        }
        text = resolved.string();
      }
    }
    if (spec.type == ParamType::Instance && !std::get<std::string>(*typed).empty() && instance != nullptr) {
      pending_references_.push_back({instance->id, spec.instance_kind, std::get<std::string>(*typed), at, dotted});
      instance->references.push_back(std::get<std::string>(*typed));
    }
    out.set(spec.key, std::move(*typed));
  }

  void checkReferences() {
    for (const auto& ref : pending_references_) {
      const InstanceConfig* target = find(ref.target);
      if (target == nullptr) {
        std::vector<std::string> ids;
        for (const auto& instance : config_.instances) ids.push_back(instance.id);
        problems_.add(ref.at, ref.dotted, "no instance '" + ref.target + "' in the config (it must name " +
                                               withArticle(ref.kind) + " instance)" + didYouMean(ref.target, ids));
      } else if (target->plugin->kind != ref.kind) {
        problems_.add(ref.at, ref.dotted, "'" + ref.target + "' is " + withArticle(target->plugin->kind) + " instance, but " +
                                               withArticle(ref.kind) + " instance is needed here");
      } else if (ref.target == ref.from) {
        problems_.add(ref.at, ref.dotted, "an instance cannot refer to itself");
      }
    }
  }

  // Referenced instances are constructed first; a cycle is a problem.
  void orderInstances() {
    std::vector<InstanceConfig> ordered;
    std::map<std::string, int> state;  // 0 new, 1 visiting, 2 done
    std::function<void(InstanceConfig&)> visit = [&](InstanceConfig& instance) {
      int& s = state[instance.id];
      if (s == 2) return;
      if (s == 1) {
        problems_.add(instance.location, instance.id, "instance references form a cycle; break it");
        return;
      }
      s = 1;
      for (const auto& ref : instance.references)
        if (InstanceConfig* target = findMutable(ref); target != nullptr && target != &instance) visit(*target);
      state[instance.id] = 2;
      ordered.push_back(instance);
    };
    for (auto& instance : config_.instances) visit(instance);
    config_.instances = std::move(ordered);
  }

  const InstanceConfig* find(const std::string& id) const { return config_.find(id); }
  InstanceConfig* findMutable(const std::string& id) {
    for (auto& instance : config_.instances)
      if (instance.id == id) return &instance;
    return nullptr;
  }

  struct Reference {
    std::string from, kind, target;
    Location at;
    std::string dotted;
  };

  const ConfigRequest& request_;
  PluginRegistry& registry_;
  Problems& problems_;
  ResolvedConfig config_;
  std::vector<Reference> pending_references_;
};

}  // namespace

ResolvedConfig resolveConfig(const ConfigRequest& request, PluginRegistry& registry, Problems& problems) {
  return Validator(request, registry, problems).run();
}

std::string ResolvedConfig::toYaml() const {
  YAML::Emitter out;
  out.SetDoublePrecision(15);
  out << YAML::Comment("resolved from " + source + ": every parameter with its effective value") << YAML::Newline;
  out << YAML::BeginMap;
  out << YAML::Key << "seed" << YAML::Value << seed;
  out << YAML::Key << "record" << YAML::Value << record;
  out << YAML::Key << "run" << YAML::Value << YAML::Flow << YAML::BeginMap << YAML::Key << "name" << YAML::Value
      << run_name << YAML::Key << "root" << YAML::Value << run_root << YAML::EndMap;
  out << YAML::Key << "plugin_paths" << YAML::Value << YAML::Flow << YAML::BeginSeq;
  // Only folders that exist: the default search paths are searched again
  // anyway, and a missing one would make this file invalid to re-read.
  for (const auto& path : plugin_paths)
    if (fs::is_directory(path.folder)) out << path.folder.string();
  out << YAML::EndSeq;
  const auto emitParams = [&](const ParamSchema& schema, const Params& params) {
    std::string group;  // dotted keys (plugin_timeout_s.arm) as a map under their group, declared together
    for (const auto& spec : schema.specs()) {
      if (!params.has(spec.key)) continue;
      const std::size_t dot = spec.key.find('.');
      const std::string spec_group = dot == std::string::npos ? "" : spec.key.substr(0, dot);
      if (spec_group != group) {
        if (!group.empty()) out << YAML::EndMap;
        if (!spec_group.empty()) out << YAML::Key << spec_group << YAML::Value << YAML::Flow << YAML::BeginMap;
        group = spec_group;
      }
      out << YAML::Key << (dot == std::string::npos ? spec.key : spec.key.substr(dot + 1)) << YAML::Value;
      std::visit(
          [&](const auto& v) {
            using T = std::decay_t<decltype(v)>;
            if constexpr (std::is_same_v<T, std::string>) out << YAML::DoubleQuoted << v;
            else if constexpr (std::is_same_v<T, bool> || std::is_same_v<T, std::int64_t> || std::is_same_v<T, double>)
              out << v;
            else out << YAML::Flow << v;
          },
          params.values().at(spec.key));
    }
    if (!group.empty()) out << YAML::EndMap;
  };
  out << YAML::Key << "pipeline" << YAML::Value << YAML::BeginMap;
  emitParams(pipelineSchema(), pipeline);
  out << YAML::EndMap;
  for (const auto& instance : instances) {
    out << YAML::Key << instance.id << YAML::Value << YAML::BeginMap;
    out << YAML::Key << "plugin" << YAML::Value << instance.plugin->name;
    emitParams(instance.plugin->schema, instance.params);
    out << YAML::EndMap;
  }
  out << YAML::EndMap;
  return std::string(out.c_str()) + "\n";
}

}  // namespace aom::core
