#include "aom/sweep/sweep_file.hpp"

#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <optional>
#include <regex>
#include <set>
#include <sstream>

#include <yaml-cpp/yaml.h>

#include "aom/core/config_tree.hpp"

namespace aom::sweep {
namespace fs = std::filesystem;
using core::ConfigNode;
using core::Location;
using core::Problems;

const std::vector<std::string>& defaultMetrics() {
  static const std::vector<std::string> metrics{"complete",    "completeness_3mm", "fscore_3mm", "accuracy_mm",
                                                "chamfer_mm",  "loops",            "frames",     "wall_s",
                                                "compute_s"};
  return metrics;
}

namespace {

// The filesystem's answers without exceptions: a name the system refuses (one
// too long, found by fuzz_sweep_file) reads as missing, with the reason.
bool isFile(const fs::path& path) {
  std::error_code error;
  return fs::is_regular_file(path, error);
}
bool isFolder(const fs::path& path) {
  std::error_code error;
  return fs::is_directory(path, error);
}
std::string whyNotAFile(const fs::path& path) {
  std::error_code error;
  const bool exists = fs::exists(path, error);
  return error ? error.message() : exists ? "not a file" : "no such file";
}

const std::vector<std::string> kTopKeys{"name",   "description", "base",    "set",        "variants", "objects",
                                        "object_key", "seeds",   "repeat",  "time_limit", "metrics",  "baseline",
                                        "bootstrap"};
const std::vector<std::string> kVariantKeys{"label", "config", "set"};
const std::vector<std::string> kObjectKeys{"label", "object", "recording", "set"};
const std::string kRecordingPrefix = "recording:";
const std::vector<std::string> kSeedRangeKeys{"from", "to"};
const std::vector<std::string> kBootstrapKeys{"samples", "seed"};

/// Labels name folders and CSV cells: no spaces, slashes or separators.
bool validLabel(const std::string& label) { return std::regex_match(label, std::regex("[A-Za-z0-9][A-Za-z0-9_.+-]*")); }

std::optional<std::int64_t> parseInteger(const std::string& text) {
  std::int64_t value = 0;
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (error != std::errc() || end != text.data() + text.size()) return std::nullopt;
  return value;
}

std::optional<double> parseNumber(const std::string& text) {
  try {
    std::size_t used = 0;
    const double value = std::stod(text, &used);
    if (used == text.size() && std::isfinite(value)) return value;
  } catch (const std::exception&) {
  }
  return std::nullopt;
}

/// A YAML value as text for `--set KEY=VALUE` (aom run parses it as YAML again).
std::string yamlText(const ConfigNode& node) {
  YAML::Emitter out;
  out << YAML::Flow;
  std::function<void(const ConfigNode&)> emit = [&](const ConfigNode& n) {
    if (n.isScalar()) out << n.value();
    else if (n.isNull()) out << YAML::Null;
    else if (n.isSequence()) {
      out << YAML::BeginSeq;
      for (const auto& item : n.items()) emit(item);
      out << YAML::EndSeq;
    } else {
      out << YAML::BeginMap;
      for (std::size_t i = 0; i < n.entryCount(); ++i) {
        out << YAML::Key << n.keyAt(i) << YAML::Value;
        emit(n.valueAt(i));
      }
      out << YAML::EndMap;
    }
  };
  emit(node);
  return out.c_str();
}

/// Reads one sweep file into a SweepSpec, adding every problem it finds.
class SweepReader {
 public:
  SweepReader(std::string path, Problems& problems) : path_(std::move(path)), problems_(problems) {}

  SweepSpec read() {
    spec_.source = path_;
    spec_.name = fs::path(path_).stem().string();
    const ConfigNode root = parseFile();
    if (!root.isMap()) return spec_;
    checkKeys(root, kTopKeys, "");
    readName(root);
    if (const ConfigNode* text = scalarAt(root, "description", "")) spec_.description = text->value();
    if (const ConfigNode* set = root.find("set")) spec_.overrides = readOverrides(*set, "set");
    const std::string base = readBase(root);
    readVariants(root, base);
    readObjects(root);
    readSeeds(root);
    readRepeatAndLimit(root);
    readMetrics(root);
    readBaseline(root);
    readBootstrap(root);
    checkObjectKeyNotSetByVariants();
    return spec_;
  }

 private:
  ConfigNode parseFile() {
    std::ifstream in(path_);
    if (!in) {
      problems_.add({path_, 0}, "", std::string("cannot read the sweep file: ") +
                                        (isFile(path_) ? "permission denied" : whyNotAFile(path_)));
      return {};
    }
    std::stringstream text;
    text << in.rdbuf();
    Problems parse_problems;
    ConfigNode root = core::loadConfigText(text.str(), path_, parse_problems);
    bool unreadable = false;  // a syntax error or not a map (problems without a key); a duplicate key has one
    for (const auto& p : parse_problems.items()) {
      unreadable |= p.key.empty();
      problems_.add(p.location, p.key,
                    p.message.rfind("a config must be", 0) == 0 ? "a sweep file must be a map of keys (name, base, variants, ...)"
                                                                : p.message);
    }
    return unreadable ? ConfigNode() : root;  // else what could be read: the other checks still run
  }

  void checkKeys(const ConfigNode& map, const std::vector<std::string>& allowed, const std::string& prefix) {
    for (std::size_t i = 0; i < map.entryCount(); ++i) {
      const std::string& key = map.keyAt(i);
      if (std::find(allowed.begin(), allowed.end(), key) != allowed.end()) continue;
      problems_.add(map.keyLocationAt(i), prefix + key,
                    "unknown key" + core::didYouMean(key, allowed) + " (allowed: " + core::joined(allowed) + ")");
    }
  }

  const ConfigNode* scalarAt(const ConfigNode& map, const std::string& key, const std::string& prefix) {
    const ConfigNode* node = map.find(key);
    if (node == nullptr) return nullptr;
    if (node->isScalar()) return node;
    problems_.add(node->location(), prefix + key, "expected a single value; got " + node->describe());
    return nullptr;
  }

  std::optional<std::int64_t> integerAt(const ConfigNode& map, const std::string& key, const std::string& prefix,
                                        std::int64_t minimum) {
    const ConfigNode* node = scalarAt(map, key, prefix);
    if (node == nullptr) return std::nullopt;
    const auto value = parseInteger(node->value());
    if (!value || *value < minimum) {
      problems_.add(node->location(), prefix + key,
                    "expected an integer >= " + std::to_string(minimum) + "; got " + node->describe());
      return std::nullopt;
    }
    return value;
  }

  void readName(const ConfigNode& root) {
    const ConfigNode* name = scalarAt(root, "name", "");
    if (name == nullptr) return;
    if (!validLabel(name->value()))
      problems_.add(name->location(), "name", "'" + name->value() + "' names the output folder: use letters, digits, _ . + -");
    else spec_.name = name->value();
  }

  /// A config path relative to the sweep file, as the working folder sees it.
  std::string configPath(const ConfigNode& node, const std::string& key) {
    ConfigNode expanded = node;
    core::expandEnvironment(expanded, problems_, key);
    const fs::path written(expanded.value());
    const fs::path path =
        written.is_absolute() ? written : (fs::path(path_).parent_path() / written).lexically_normal();
    if (!isFile(path))
      problems_.add(node.location(), key, "cannot read config '" + path.string() + "': " + whyNotAFile(path) +
                                              " (paths are relative to the sweep file)");
    return path.string();
  }

  std::string readBase(const ConfigNode& root) {
    const ConfigNode* base = scalarAt(root, "base", "");
    return base ? configPath(*base, "base") : std::string();
  }

  /// Nested maps become dotted keys, so that `camera: {width: 320}` changes
  /// one key and keeps the rest (a --set of a map would replace it whole).
  static void flattenOverrides(const ConfigNode& map, const std::string& prefix, std::vector<Override>& out) {
    for (std::size_t i = 0; i < map.entryCount(); ++i) {
      const std::string key = prefix + map.keyAt(i);
      if (map.valueAt(i).isMap() && map.valueAt(i).entryCount() > 0) flattenOverrides(map.valueAt(i), key + ".", out);
      else out.push_back({key + "=" + yamlText(map.valueAt(i)), map.keyLocationAt(i)});
    }
  }

  std::vector<Override> readOverrides(const ConfigNode& node, const std::string& key) {
    std::vector<Override> out;
    if (node.isMap()) {
      flattenOverrides(node, "", out);
    } else if (node.isSequence()) {
      for (const auto& item : node.items()) {
        if (item.isScalar() && item.value().find('=') != std::string::npos && item.value().front() != '=')
          out.push_back({item.value(), item.location()});
        else
          problems_.add(item.location(), key, "expected KEY=VALUE (as for aom run --set); got " + item.describe());
      }
    } else {
      problems_.add(node.location(), key,
                    "expected a map of KEY: VALUE or a list of KEY=VALUE (as for aom run --set); got " + node.describe());
    }
    return out;
  }

  void readVariants(const ConfigNode& root, const std::string& base) {
    const ConfigNode* variants = root.find("variants");
    if (variants == nullptr || !variants->isSequence() || variants->items().empty()) {
      problems_.add(variants ? variants->location() : Location{path_, 1}, "variants",
                    variants ? "expected a non-empty list of variants ({label, config, set}); got " + variants->describe()
                             : "missing: a sweep needs at least one variant ({label: NAME, set: {...}} or {label: NAME, config: FILE})");
      return;
    }
    std::map<std::string, int> seen;
    for (const auto& item : variants->items()) {
      if (!item.isMap()) {
        problems_.add(item.location(), "variants", "expected a map {label, config, set}; got " + item.describe());
        continue;
      }
      Variant variant{"", base, {}, item.location()};
      const std::string prefix = "variants[" + std::to_string(spec_.variants.size() + 1) + "].";
      checkKeys(item, kVariantKeys, prefix);
      const ConfigNode* label = scalarAt(item, "label", prefix);
      if (label == nullptr) {
        if (item.find("label") == nullptr) problems_.add(item.location(), prefix + "label", "missing: every variant needs a label");
      } else if (!validLabel(label->value())) {
        problems_.add(label->location(), prefix + "label",
                      "'" + label->value() + "' names folders and table rows: use letters, digits, _ . + -");
      } else if (seen.count(label->value())) {
        problems_.add(label->location(), prefix + "label",
                      "'" + label->value() + "' is already the label of the variant at line " +
                          std::to_string(seen[label->value()]));
      } else {
        variant.label = label->value();
        seen[variant.label] = label->location().line;
      }
      if (const ConfigNode* config = scalarAt(item, "config", prefix)) variant.config = configPath(*config, prefix + "config");
      else if (base.empty() && root.find("base") == nullptr)
        problems_.add(item.location(), prefix + "config", "no config: give the sweep a `base:` or this variant a `config:`");
      if (const ConfigNode* set = item.find("set")) variant.overrides = readOverrides(*set, prefix + "set");
      spec_.variants.push_back(std::move(variant));
    }
  }

  static std::string labelText(std::string label) {
    for (char& c : label)
      if (!std::isalnum(static_cast<unsigned char>(c)) && c != '_' && c != '.' && c != '+' && c != '-') c = '_';
    return label;
  }

  /// mesh:.../cracker_box/textured.obj -> cracker_box (the file's stem when it says more).
  static std::string objectLabel(const std::string& value) {
    if (value.rfind("mesh:", 0) != 0) return value;
    const fs::path path(value.substr(5));
    static const std::set<std::string> generic{"textured", "model", "mesh", "nontextured", "textured_simple"};
    return labelText(generic.count(path.stem().string()) ? path.parent_path().filename().string() : path.stem().string());
  }

  /// runs/recorded/ -> recorded: the folder's own name, after ${VAR} expansion.
  static std::string recordingLabel(const std::string& expanded) {
    fs::path path = fs::path(expanded).lexically_normal();
    if (path.filename().empty()) path = path.parent_path();
    return labelText(path.filename().string());
  }

  /// `${VAR}` expanded as aom run will expand it; nullopt (and the problem) when a variable is unset.
  std::optional<std::string> expanded(const std::string& value, const Location& at, const std::string& key) {
    ConfigNode node = ConfigNode::scalar(value, at);
    Problems expansion;
    core::expandEnvironment(node, expansion, key);
    for (const auto& p : expansion.items()) problems_.add(p.location, p.key, p.message);
    if (!expansion.empty()) return std::nullopt;
    return node.value();
  }

  /// An entry of the objects axis: NAME, mesh:PATH, recording:PATH or {label, object | recording}.
  std::optional<ObjectChoice> readObjectEntry(const ConfigNode& item, const std::string& prefix) {
    ObjectChoice choice{"", "", item.location(), "", {}};
    std::optional<std::string> label;
    if (item.isScalar() && item.value().rfind(kRecordingPrefix, 0) == 0) {
      choice.recording = item.value().substr(kRecordingPrefix.size());
      choice.recording.erase(0, choice.recording.find_first_not_of(' '));
    } else if (item.isScalar()) {
      choice.value = item.value();
    } else if (item.isMap()) {
      checkKeys(item, kObjectKeys, prefix + ".");
      const ConfigNode* object = scalarAt(item, "object", prefix + ".");
      const ConfigNode* recording = scalarAt(item, "recording", prefix + ".");
      if ((object == nullptr) == (recording == nullptr)) {
        problems_.add(item.location(), prefix + (object ? ".recording" : ".object"),
                      object ? "give `object` or `recording`, not both: a cell either simulates an object or replays a recording"
                             : "missing: the value for " + spec_.object_key + " (or `recording: FOLDER` to replay a recording)");
        return std::nullopt;
      }
      if (object) choice.value = object->value();
      else choice.recording = recording->value();
      if (const ConfigNode* text = scalarAt(item, "label", prefix + ".")) label = text->value();
      if (const ConfigNode* set = item.find("set")) choice.overrides = readOverrides(*set, prefix + ".set");
    } else {
      problems_.add(item.location(), prefix,
                    "expected an object name, mesh:PATH, recording:PATH or {label, object | recording}; got " + item.describe());
      return std::nullopt;
    }
    if (choice.recording.empty()) {
      choice.label = label.value_or(objectLabel(choice.value));
      return choice;
    }
    const auto folder = expanded(choice.recording, choice.location, prefix);
    if (!folder) return std::nullopt;
    choice.label = label.value_or(recordingLabel(*folder));
    checkRecordingFolder(*folder, choice.location, prefix);
    return choice;
  }

  /// A recording is read by the cell's replay camera only when the cell runs: a
  /// folder that is not one would fail every cell of it, so it is checked here.
  void checkRecordingFolder(const std::string& folder, const Location& at, const std::string& key) {
    const fs::path path(folder);
    if (folder.empty())
      problems_.add(at, key, "recording: expected a folder (the run folder of aom run --record)");
    else if (!isFolder(path))
      problems_.add(at, key,
                    "recording folder '" + folder + "' not found (relative paths are from the working folder, as for aom run)");
    else if (!isFile(path / "associations.txt") && !(isFile(path / "rgb.txt") && isFile(path / "depth.txt")))
      problems_.add(at, key,
                    "folder '" + folder + "' holds no recording: it has neither associations.txt nor rgb.txt and depth.txt "
                    "(the TUM RGB-D layout); give the folder of a run made with aom run --record or record: true");
  }

  /// A recording replaces the world, camera and arm (a replay config); a
  /// generated object or mesh needs the simulated ones: one cell config cannot serve both.
  void checkRecordingsNotMixed(const ConfigNode& objects) {
    std::size_t recordings = 0;
    for (const auto& o : spec_.objects) recordings += !o.recording.empty();
    if (recordings > 0 && recordings < spec_.objects.size())
      problems_.add(objects.location(), "objects",
                    "mixes recordings with generated objects or meshes: a recording is replayed by a replay config "
                    "(configs/replay.yaml), an object is simulated by another; put them in two sweeps");
  }

  void readObjects(const ConfigNode& root) {
    if (const ConfigNode* key = scalarAt(root, "object_key", "")) spec_.object_key = key->value();
    const ConfigNode* objects = root.find("objects");
    if (objects == nullptr) {
      ObjectChoice own;  // each config's own object
      own.label = "config";
      own.location = {path_, 1};
      spec_.objects.push_back(std::move(own));
      return;
    }
    if (!objects->isSequence() || objects->items().empty()) {
      problems_.add(objects->location(), "objects",
                    "expected a non-empty list of objects (names, mesh:PATH, or {label, object}); got " + objects->describe());
      return;
    }
    std::map<std::string, int> seen;
    for (std::size_t position = 0; position < objects->items().size(); ++position) {
      const ConfigNode& item = objects->items()[position];
      const std::string prefix = "objects[" + std::to_string(position + 1) + "]";
      std::optional<ObjectChoice> entry = readObjectEntry(item, prefix);
      if (!entry) continue;
      ObjectChoice& choice = *entry;
      if (!validLabel(choice.label)) {
        problems_.add(item.location(), prefix,
                      "label '" + choice.label + "' names folders and table rows: use letters, digits, _ . + - (give {label: ..., object: ...})");
        continue;
      }
      if (seen.count(choice.label)) {
        problems_.add(item.location(), prefix,
                      "label '" + choice.label + "' is already used by the object at line " + std::to_string(seen[choice.label]) +
                          "; give one of them {label: ..., object: ...}");
        continue;
      }
      seen[choice.label] = item.location().line;
      checkMeshFile(choice, prefix);
      spec_.objects.push_back(std::move(choice));
    }
    checkRecordingsNotMixed(*objects);
  }

  /// aom run reads mesh:PATH relative to the working folder only when the
  /// world is configured: a missing file would fail every cell of the object.
  void checkMeshFile(const ObjectChoice& choice, const std::string& key) {
    if (choice.value.rfind("mesh:", 0) != 0) return;
    const auto path = expanded(choice.value.substr(5), choice.location, key);
    if (path && !isFile(*path))
      problems_.add(choice.location, key,
                    "mesh file '" + *path + "' not found (relative paths are from the working folder, as for aom run)");
  }

  void addSeed(const ConfigNode& node, const std::string& key, std::int64_t seed, std::set<std::int64_t>& seen) {
    if (!seen.insert(seed).second) {
      problems_.add(node.location(), key, "seed " + std::to_string(seed) + " is listed twice (use `repeat:` to run a cell again)");
      return;
    }
    spec_.seeds.push_back(std::uint64_t(seed));
  }

  void readSeeds(const ConfigNode& root) {
    const ConfigNode* seeds = root.find("seeds");
    std::set<std::int64_t> seen;
    if (seeds == nullptr) {
      problems_.add({path_, 1}, "seeds", "missing: a list of seeds ([1, 2, 3]) or a range ({from: 1, to: 3})");
    } else if (seeds->isSequence() && !seeds->items().empty()) {
      for (std::size_t i = 0; i < seeds->items().size(); ++i) {
        const ConfigNode& item = seeds->items()[i];
        const std::string key = "seeds[" + std::to_string(i + 1) + "]";
        const auto value = item.isScalar() ? parseInteger(item.value()) : std::nullopt;
        if (!value || *value < 0) problems_.add(item.location(), key, "expected an integer >= 0; got " + item.describe());
        else addSeed(item, key, *value, seen);
      }
    } else if (seeds->isMap()) {
      checkKeys(*seeds, kSeedRangeKeys, "seeds.");
      const auto from = integerAt(*seeds, "from", "seeds.", 0);
      const auto to = integerAt(*seeds, "to", "seeds.", 0);
      if (!seeds->find("from") || !seeds->find("to"))
        problems_.add(seeds->location(), "seeds", "a range needs both `from` and `to` (inclusive)");
      else if (from && to && *to < *from)
        problems_.add(seeds->location(), "seeds", "empty range: `to` (" + std::to_string(*to) + ") is below `from` (" +
                                                      std::to_string(*from) + ")");
      else if (from && to && *to - *from >= 100000)
        problems_.add(seeds->location(), "seeds", "range of " + std::to_string(*to - *from + 1) + " seeds; at most 100000");
      else if (from && to)
        for (std::int64_t s = *from; s <= *to; ++s) addSeed(*seeds, "seeds", s, seen);
    } else {
      problems_.add(seeds->location(), "seeds", "expected a non-empty list of seeds or {from, to}; got " + seeds->describe());
    }
  }

  /// 90, 90s, 15m, 2h -> seconds.
  void readTimeLimit(const ConfigNode& node) {
    std::string text = node.value();
    double unit = 1;
    if (!text.empty() && std::string("smh").find(text.back()) != std::string::npos) {
      unit = text.back() == 's' ? 1 : text.back() == 'm' ? 60 : 3600;
      text.pop_back();
    }
    const auto value = parseNumber(text);
    if (!value || *value <= 0)
      problems_.add(node.location(), "time_limit", "expected a positive duration: seconds, or with s, m or h (90, 15m, 2h); got " +
                                                       node.describe());
    else spec_.time_limit_s = *value * unit;
  }

  void readRepeatAndLimit(const ConfigNode& root) {
    if (const auto repeat = integerAt(root, "repeat", "", 1)) spec_.repeat = int(*repeat);
    if (const ConfigNode* limit = scalarAt(root, "time_limit", "")) readTimeLimit(*limit);
  }

  void readMetrics(const ConfigNode& root) {
    const ConfigNode* metrics = root.find("metrics");
    if (metrics == nullptr) {
      spec_.metrics = defaultMetrics();
      return;
    }
    if (!metrics->isSequence() || metrics->items().empty()) {
      problems_.add(metrics->location(), "metrics", "expected a non-empty list of metrics.json keys; got " + metrics->describe());
      return;
    }
    for (const auto& item : metrics->items()) {
      if (!item.isScalar() || item.value().empty()) {
        problems_.add(item.location(), "metrics", "expected a metrics.json key (e.g. fscore_3mm); got " + item.describe());
        continue;
      }
      if (std::find(spec_.metrics.begin(), spec_.metrics.end(), item.value()) != spec_.metrics.end())
        problems_.add(item.location(), "metrics", "'" + item.value() + "' is listed twice");
      else spec_.metrics.push_back(item.value());
    }
  }

  void readBaseline(const ConfigNode& root) {
    const ConfigNode* baseline = scalarAt(root, "baseline", "");
    if (baseline == nullptr) {
      if (!spec_.variants.empty()) spec_.baseline = spec_.variants.front().label;
      return;
    }
    std::vector<std::string> labels;
    for (const auto& v : spec_.variants) labels.push_back(v.label);
    if (std::find(labels.begin(), labels.end(), baseline->value()) == labels.end())
      problems_.add(baseline->location(), "baseline",
                    "'" + baseline->value() + "' is not a variant's label" + core::didYouMean(baseline->value(), labels) +
                        " (variants: " + core::joined(labels) + ")");
    else spec_.baseline = baseline->value();
  }

  void readBootstrap(const ConfigNode& root) {
    const ConfigNode* bootstrap = root.find("bootstrap");
    if (bootstrap == nullptr) return;
    if (!bootstrap->isMap()) {
      problems_.add(bootstrap->location(), "bootstrap", "expected {samples: N, seed: S}; got " + bootstrap->describe());
      return;
    }
    checkKeys(*bootstrap, kBootstrapKeys, "bootstrap.");
    if (const auto samples = integerAt(*bootstrap, "samples", "bootstrap.", 100)) {
      if (*samples > 10'000'000) problems_.add(bootstrap->find("samples")->location(), "bootstrap.samples", "at most 10000000");
      else spec_.bootstrap.samples = int(*samples);
    }
    if (const auto seed = integerAt(*bootstrap, "seed", "bootstrap.", 0)) spec_.bootstrap.seed = std::uint64_t(*seed);
  }

  /// The objects axis sets object_key (or, for recordings, kRecordingKey); a
  /// variant setting it too would be silently overridden.
  void checkObjectKeyNotSetByVariants() {
    if (spec_.objects.size() == 1 && spec_.objects.front().value.empty() && spec_.objects.front().recording.empty()) return;
    const bool recordings = !spec_.objects.empty() && !spec_.objects.front().recording.empty();
    const std::string axis_key = recordings ? kRecordingKey : spec_.object_key;
    for (std::size_t i = 0; i < spec_.variants.size(); ++i)
      for (const auto& o : spec_.variants[i].overrides)
        if (o.text.rfind(axis_key + "=", 0) == 0)
          problems_.add(o.location, "variants[" + std::to_string(i + 1) + "].set",
                        axis_key + " is the objects axis; a variant may not set it (remove `objects:` or this override)");
  }

  std::string path_;
  Problems& problems_;
  SweepSpec spec_;
};

/// Maps problems reported at "--set KEY=VALUE" back to the sweep file line
/// that wrote the override; the same problem in several cells is reported once.
void addMapped(const Problems& found, const std::vector<Override>& overrides, Problems& problems,
               std::set<std::string>& reported) {
  for (const auto& problem : found.items()) {
    core::Problem mapped = problem;
    for (const auto& o : overrides)
      if (problem.location.file == "--set " + o.text) {
        mapped.location = o.location;
        mapped.message = problem.message + " (as --set " + o.text + ")";
        if (o.text.rfind(std::string(kRecordingKey) + "=", 0) == 0)  // the usual cause: a simulation config
          mapped.message += "; a recording is replayed by replay_camera: use a replay config (e.g. base: configs/replay.yaml)";
      }
    if (reported.insert(mapped.format()).second) problems.add(mapped.location, mapped.key, mapped.message);
  }
}

}  // namespace

SweepSpec loadSweepFile(const std::string& path, Problems& problems) { return SweepReader(path, problems).read(); }

std::vector<Override> cellOverrides(const SweepSpec& spec, const Variant& variant, const ObjectChoice& object) {
  std::vector<Override> out = spec.overrides;
  out.insert(out.end(), variant.overrides.begin(), variant.overrides.end());
  if (!object.recording.empty()) out.push_back({std::string(kRecordingKey) + "=" + object.recording, object.location});
  else if (!object.value.empty()) out.push_back({spec.object_key + "=" + object.value, object.location});
  out.insert(out.end(), object.overrides.begin(), object.overrides.end());
  return out;
}

void validateCellConfigs(const SweepSpec& spec, const std::vector<std::string>& plugin_paths, core::PluginRegistry& registry,
                         Problems& problems) {
  std::set<std::string> reported;  // the same problem of a base config once, not once per cell
  for (const auto& variant : spec.variants)
    for (const auto& object : spec.objects) {
      if (variant.config.empty() || !isFile(variant.config)) continue;  // already reported
      core::ConfigRequest request;
      request.path = variant.config;
      request.extra_plugin_paths = plugin_paths;
      for (const auto& o : cellOverrides(spec, variant, object)) request.overrides.push_back(o.text);
      if (!spec.seeds.empty()) request.seed = spec.seeds.front();
      Problems found;
      core::resolveConfig(request, registry, found);
      addMapped(found, cellOverrides(spec, variant, object), problems, reported);
    }
}

}  // namespace aom::sweep
