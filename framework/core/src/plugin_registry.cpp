#include "aom/core/plugin_registry.hpp"

#include <algorithm>
#include <cstdlib>
#include <regex>
#include <set>
#include <sstream>

#include <boost/dll/runtime_symbol_info.hpp>
#include <boost/dll/shared_library.hpp>

#include <aom/kinds.hpp>

#include "aom/core/instances.hpp"
#include "aom/core/param_check.hpp"

#ifndef AOM_INSTALL_PLUGIN_DIR
#define AOM_INSTALL_PLUGIN_DIR "/usr/local/lib/aom/plugins"
#endif

namespace aom::core {
namespace fs = std::filesystem;

class LoadedLibrary {
 public:
  explicit LoadedLibrary(const fs::path& file)
      // rtld_now: an undefined symbol refuses the library at load time rather
      // than crashing the first call. rtld_local: plugins never see each other's symbols.
      : library_(file.string(), boost::dll::load_mode::rtld_now | boost::dll::load_mode::rtld_local) {}
  boost::dll::shared_library& library() { return library_; }

 private:
  boost::dll::shared_library library_;
};

PluginRegistry::PluginRegistry() = default;
PluginRegistry::~PluginRegistry() = default;
PluginRegistry::PluginRegistry(PluginRegistry&&) noexcept = default;
PluginRegistry& PluginRegistry::operator=(PluginRegistry&&) noexcept = default;

std::vector<SearchPath> PluginRegistry::environmentSearchPaths() {
  std::vector<SearchPath> paths;
  if (const char* env = std::getenv("AOM_PLUGIN_PATH")) {
    std::stringstream list(env);
    std::string folder;
    while (std::getline(list, folder, ':'))
      if (!folder.empty()) paths.push_back({folder, "$AOM_PLUGIN_PATH"});
  }
  return paths;
}

std::vector<SearchPath> PluginRegistry::defaultSearchPaths() {
  std::vector<SearchPath> paths = environmentSearchPaths();
  boost::dll::fs::error_code error;
  const auto program = boost::dll::program_location(error);
  if (!error)
    paths.push_back({fs::path(program.string()).parent_path().parent_path() / "lib" / "aom" / "plugins",
                     "next to the aom binary"});
  paths.push_back({AOM_INSTALL_PLUGIN_DIR, "install prefix"});
  return paths;
}

void PluginRegistry::scan(const std::vector<SearchPath>& paths) {
  for (const auto& path : paths) {
    searched_.push_back(path);
    std::error_code error;
    if (!fs::is_directory(path.folder, error)) continue;
    std::vector<fs::path> files;
    for (const auto& entry : fs::directory_iterator(path.folder, error))
      if (entry.path().extension() == ".so") files.push_back(entry.path());
    std::sort(files.begin(), files.end());  // directory order is not deterministic
    for (const auto& file : files) loadLibrary(file);
  }
}

void PluginRegistry::refuse(const fs::path& file, std::string message) {
  problems_.push_back({file, std::move(message)});
}

namespace {

bool knownKind(const char* kind) {
  for (const char* known : kAllKinds)
    if (std::string(known) == kind) return true;
  return false;
}

std::string descriptorProblem(const PluginDescriptor* d) {
  if (d == nullptr) return "a null descriptor entry";
  if (d->magic != kDescriptorMagic) return "a corrupt descriptor (wrong magic number)";
  if (d->abi_version != AOM_SDK_ABI_VERSION)
    return "built against aom SDK ABI " + std::to_string(d->abi_version) + ", but this host has ABI " +
           std::to_string(AOM_SDK_ABI_VERSION) + "; rebuild the plugin against this SDK";
  if (d->descriptor_size != sizeof(PluginDescriptor))
    return "descriptor size " + std::to_string(d->descriptor_size) + " differs from the host's " +
           std::to_string(sizeof(PluginDescriptor)) + " at the same ABI version; rebuild the plugin against this SDK";
  if (!d->kind || !d->name || !d->version || !d->summary || !d->parameters || !d->create)
    return "a descriptor with a null field";
  if (!knownKind(d->kind)) return "unknown kind '" + std::string(d->kind) + "'";
  if (!std::regex_match(d->name, std::regex("[a-z][a-z0-9_]*")))
    return "plugin name '" + std::string(d->name) + "' must be lower_snake_case ([a-z][a-z0-9_]*)";
  return "";
}

/// Pipeline plugins must not be able to name a world (and so its ground truth).
std::string worldReferenceProblem(const PluginEntry& entry) {
  if (mayReachWorld(entry.kind)) return "";
  for (const auto& spec : entry.schema.specs())
    if (spec.type == ParamType::Instance && spec.instance_kind == "world")
      return "a " + entry.kind + " plugin may not refer to a world ('" + spec.key +
             "'): ground truth is for evaluation only";
  return "";
}

}  // namespace

void PluginRegistry::loadLibrary(const fs::path& file) {
  std::error_code error;
  const std::string canonical = fs::weakly_canonical(file, error).string();
  if (std::find(loaded_files_.begin(), loaded_files_.end(), canonical) != loaded_files_.end()) return;
  loaded_files_.push_back(canonical);

  std::shared_ptr<LoadedLibrary> handle;
  try {
    handle = std::make_shared<LoadedLibrary>(file);
  } catch (const std::exception& e) {
    refuse(file, std::string("cannot be loaded: ") + e.what());
    return;
  }
  if (!handle->library().has("aom_plugin_table")) {
    refuse(file, "is not an aom plugin: it exports no aom_plugin_table (a plugin source needs an AOM_PLUGIN line)");
    return;
  }
  const auto table_function = handle->library().get<const PluginDescriptor* const*(std::size_t*)>("aom_plugin_table");
  std::size_t count = 0;
  const PluginDescriptor* const* table = table_function(&count);
  if (count == 0) {
    refuse(file, "is not an aom plugin: its descriptor table is empty (a plugin source needs an AOM_PLUGIN line)");
    return;
  }
  for (std::size_t i = 0; i < count; ++i) {
    const PluginDescriptor* d = table[i];
    if (const std::string problem = descriptorProblem(d); !problem.empty()) {
      refuse(file, "refused: " + problem);
      continue;
    }
    PluginEntry entry{d->name, d->kind, d->version, d->summary, file, {}, d, handle};
    try {
      entry.schema = d->parameters();
    } catch (const std::exception& e) {
      refuse(file, "plugin '" + entry.name + "' refused: its parameters() threw: " + e.what());
      continue;
    }
    if (const std::string problem = worldReferenceProblem(entry); !problem.empty()) {
      refuse(file, "plugin '" + entry.name + "' refused: " + problem);
      continue;
    }
    if (const auto problems = schemaProblems(entry.schema); !problems.empty()) {
      refuse(file, "plugin '" + entry.name + "' refused: its parameter schema is invalid: " + problems.front());
      continue;
    }
    for (const auto& other : plugins_)
      if (other.name == entry.name)
        refuse(file, "plugin '" + entry.name + "' is also exported by " + other.library.string() +
                         "; configs naming it are refused until one library is removed or renamed");
    plugins_.push_back(std::move(entry));
  }
}

const PluginEntry* PluginRegistry::find(const std::string& name) const {
  for (const auto& entry : plugins_)
    if (entry.name == name) return &entry;
  return nullptr;
}

std::vector<const PluginEntry*> PluginRegistry::findAll(const std::string& name) const {
  std::vector<const PluginEntry*> found;
  for (const auto& entry : plugins_)
    if (entry.name == name) found.push_back(&entry);
  return found;
}

std::vector<std::string> PluginRegistry::names() const {
  std::vector<std::string> out;
  for (const auto& entry : plugins_) out.push_back(entry.name);
  return out;
}

std::vector<const PluginEntry*> PluginRegistry::ofKind(const std::string& kind) const {
  std::vector<const PluginEntry*> out;
  for (const auto& entry : plugins_)
    if (entry.kind == kind) out.push_back(&entry);
  return out;
}

std::shared_ptr<Plugin> PluginRegistry::create(const PluginEntry& entry) const {
  Plugin* raw = entry.descriptor->create();
  if (raw == nullptr) throw PluginLoadError("plugin '" + entry.name + "' (" + entry.library.string() + ") created nothing");
  // The deleter owns the library handle: the code of the object's destructor
  // stays mapped until the object is gone.
  return std::shared_ptr<Plugin>(raw, [handle = entry.handle](Plugin* plugin) { delete plugin; });
}

std::vector<std::string> schemaProblems(const ParamSchema& schema) {
  std::vector<std::string> problems;
  std::set<std::string> seen;
  for (const auto& spec : schema.specs()) {
    const std::string key = spec.key.empty() ? "(empty key)" : spec.key;
    if (!std::regex_match(spec.key, std::regex("[a-z][a-z0-9_]*")))
      problems.push_back("key '" + key + "' must be lower_snake_case");
    if (spec.key == "plugin") problems.push_back("key 'plugin' is reserved for the plugin name");
    if (!seen.insert(spec.key).second) problems.push_back("key '" + key + "' is declared twice");
    if (spec.min_value && spec.max_value && *spec.min_value > *spec.max_value) {
      problems.push_back("key '" + key + "' has an empty range");
      continue;
    }
    if (spec.type == ParamType::Instance && spec.instance_kind.empty())
      problems.push_back("instance key '" + key + "' names no kind");
    if (spec.default_value) {
      if (spec.default_value->index() != valueIndex(spec.type)) {
        problems.push_back("default of '" + key + "' is not of its declared type " + toString(spec.type));
        continue;
      }
      // An empty default of a path or instance means "none", which is allowed.
      const bool empty_reference = (spec.type == ParamType::Path || spec.type == ParamType::Instance) &&
                                   std::get<std::string>(*spec.default_value).empty();
      if (!empty_reference)
        if (const std::string rule = checkValueRules(spec, *spec.default_value); !rule.empty())
          problems.push_back("default of '" + key + "' breaks its own rule: " + rule);
    }
  }
  return problems;
}

}  // namespace aom::core
