#pragma once
// Constructs and configures every instance of a resolved config, in
// dependency order, and owns them; destroys them in reverse order.
#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include <aom/plugin.hpp>

#include "aom/core/config.hpp"
#include "aom/core/derived_settings.hpp"
#include "aom/core/run_log.hpp"
#include "aom/core/watchdog.hpp"

namespace aom::core {

/// Accumulated time per (instance, operation).
struct TimingTotals {
  struct Entry {
    std::uint64_t calls = 0;
    double seconds = 0.0;
  };
  std::map<std::pair<std::string, std::string>, Entry> entries;
};

/// A failure while constructing or configuring one instance.
class InstanceError : public Error {
 public:
  InstanceError(Location location, std::string id, const std::string& message)
      : Error(message), location_(std::move(location)), id_(std::move(id)) {}
  const Location& location() const { return location_; }
  const std::string& id() const { return id_; }

 private:
  Location location_;
  std::string id_;
};

/// Only simulated devices (worlds, cameras, arms) may hold a world: the
/// pipeline's plugins never reach ground truth.
bool mayReachWorld(const std::string& kind);

/// Seed of one instance: splitmix64 of the run seed mixed with a hash of the id.
std::uint64_t instanceSeed(std::uint64_t run_seed, const std::string& id);

class InstanceSet {
 public:
  /// Throws InstanceError naming the instance when a plugin fails to construct or configure.
  InstanceSet(const ResolvedConfig& config, const PluginRegistry& registry, RunLog& log, std::string run_directory);
  ~InstanceSet();
  InstanceSet(const InstanceSet&) = delete;
  InstanceSet& operator=(const InstanceSet&) = delete;

  Plugin* find(const std::string& id) const;
  template <class Kind>
  Kind* get(const std::string& id) const {
    Plugin* plugin = find(id);
    return plugin != nullptr && std::string(plugin->kind()) == Kind::kKind ? static_cast<Kind*>(plugin) : nullptr;
  }
  std::vector<std::string> ids() const;
  const TimingTotals& timings() const { return timings_; }
  /// What the instances derived at run time (Context::reportDerived); the
  /// pipeline reports its own derived settings here too.
  DerivedSettings& derived() { return derived_; }
  /// Watches every plugin call against pipeline.plugin_timeout_s once armed.
  Watchdog& watchdog() { return watchdog_; }

  /// Every instance's Plugin::saveState, with its id, and the timings so far:
  /// what a checkpoint needs from the instances (`aom run --resume`).
  std::string saveStates() const;
  /// Restores into instances configured from the same config; throws Error
  /// naming an instance that is missing or whose state does not fit.
  void restoreStates(const std::string& bytes);

 private:
  class InstanceContext;
  struct Slot {
    std::string id;
    std::unique_ptr<InstanceContext> context;
    std::shared_ptr<Plugin> plugin;  // declared after the context: destroyed before it
  };
  TimingTotals timings_;
  Watchdog watchdog_;           // before the slots: their contexts report every call to it
  DerivedSettings derived_;     // before the slots: instances report into it until destroyed
  std::vector<Slot> slots_;
};

}  // namespace aom::core
