#pragma once
// Finds plugin libraries, reads their descriptors without constructing
// anything, refuses what cannot be used (naming the file and the reason) and
// creates instances that keep their library loaded for as long as they live.
#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <aom/plugin.hpp>

namespace aom::core {

class LoadedLibrary;  // owns the dlopen handle

struct PluginEntry {
  std::string name;
  std::string kind;
  std::string version;
  std::string summary;
  std::filesystem::path library;
  ParamSchema schema;
  const PluginDescriptor* descriptor = nullptr;
  std::shared_ptr<LoadedLibrary> handle;
};

/// A library or plugin that was refused, or a name exported twice.
struct RegistryProblem {
  std::filesystem::path library;
  std::string message;
};

struct SearchPath {
  std::filesystem::path folder;
  std::string origin;  ///< "plugin_paths of x.yaml", "$AOM_PLUGIN_PATH", "next to the aom binary", ...
};

class PluginRegistry {
 public:
  PluginRegistry();
  ~PluginRegistry();
  PluginRegistry(PluginRegistry&&) noexcept;
  PluginRegistry& operator=(PluginRegistry&&) noexcept;

  /// $AOM_PLUGIN_PATH (colon-separated), the plugin folder next to the
  /// running binary (bin/../lib/aom/plugins: the build tree or an install),
  /// and the compiled-in install prefix, in that order.
  static std::vector<SearchPath> defaultSearchPaths();
  /// The folders of $AOM_PLUGIN_PATH alone.
  static std::vector<SearchPath> environmentSearchPaths();

  /// Loads every `*.so` of each folder, in order; a folder that does not exist is skipped.
  void scan(const std::vector<SearchPath>& paths);
  /// Loads one library; problems are recorded, never thrown.
  void loadLibrary(const std::filesystem::path& file);

  const std::vector<PluginEntry>& plugins() const { return plugins_; }
  const std::vector<RegistryProblem>& problems() const { return problems_; }
  const std::vector<SearchPath>& searchedPaths() const { return searched_; }
  /// The first plugin of that name in search order, or nullptr.
  const PluginEntry* find(const std::string& name) const;
  /// Every library exporting that name (more than one means ambiguity).
  std::vector<const PluginEntry*> findAll(const std::string& name) const;
  std::vector<std::string> names() const;
  std::vector<const PluginEntry*> ofKind(const std::string& kind) const;

  /// Constructs the plugin; the returned object holds its library loaded.
  std::shared_ptr<Plugin> create(const PluginEntry& entry) const;

 private:
  void refuse(const std::filesystem::path& file, std::string message);
  std::vector<PluginEntry> plugins_;
  std::vector<RegistryProblem> problems_;
  std::vector<SearchPath> searched_;
  std::vector<std::string> loaded_files_;  ///< canonical paths, to load each file once
};

/// Problems in a schema a plugin declares (duplicate keys, defaults out of
/// their own range, ...). Empty when the schema is sound.
std::vector<std::string> schemaProblems(const ParamSchema& schema);

}  // namespace aom::core
