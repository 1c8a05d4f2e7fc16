#pragma once
// Builds plugin instances through the host from a few lines of YAML, exactly
// as a run builds them (config resolution, schema checks, onConfigure), with
// the plugins of this build only and a temporary run folder.
#include <unistd.h>

#include <atomic>
#include <filesystem>
#include <memory>
#include <string>

#include <aom/errors.hpp>

#include "aom/core/config.hpp"
#include "aom/core/instances.hpp"

namespace aom::test {

class PluginHost {
 public:
  /// `console_level`: what the run log prints (a benchmark wants only errors).
  explicit PluginHost(const std::string& yaml, LogLevel console_level = LogLevel::Warn) : log_(console_level) {
    namespace fs = std::filesystem;
    static std::atomic<int> counter{0};
    core::ConfigRequest request;
    request.embedded_text = yaml;
    request.embedded_name = "<test config>";
    request.use_default_plugin_paths = false;
    request.extra_plugin_paths = {AOM_PLUGIN_DIR};
    core::Problems problems;
    const auto config = core::resolveConfig(request, registry_, problems);
    if (!problems.empty()) throw Error(problems.formatted().front());
    run_directory_ =
        (fs::temp_directory_path() / ("aom_test_" + std::to_string(::getpid()) + "_" + std::to_string(counter++))).string();
    fs::create_directories(run_directory_);
    try {
      instances_ = std::make_unique<core::InstanceSet>(config, registry_, log_, run_directory_);
    } catch (...) {  // a plugin refused its config: no destructor will run
      std::error_code ignored;
      fs::remove_all(run_directory_, ignored);
      throw;
    }
  }
  ~PluginHost() {
    instances_.reset();
    std::error_code ignored;
    std::filesystem::remove_all(run_directory_, ignored);
  }
  PluginHost(const PluginHost&) = delete;
  PluginHost& operator=(const PluginHost&) = delete;

  /// The instance `id` (by default the slot named after the kind).
  template <class Kind>
  Kind& get(const std::string& id = Kind::kKind) const {
    Kind* instance = instances_->get<Kind>(id);
    if (instance == nullptr) throw Error("no " + std::string(Kind::kKind) + " instance '" + id + "' in the test config");
    return *instance;
  }
  const std::string& runDirectory() const { return run_directory_; }

  /// True when this build holds a plugin of that name.
  static bool available(const std::string& plugin) {
    core::PluginRegistry registry;
    registry.scan({{AOM_PLUGIN_DIR, "this build"}});
    return registry.find(plugin) != nullptr;
  }

 private:
  std::string run_directory_;
  core::PluginRegistry registry_;
  core::RunLog log_;
  std::unique_ptr<core::InstanceSet> instances_;
};

}  // namespace aom::test
