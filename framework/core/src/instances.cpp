#include "aom/core/instances.hpp"

#include <algorithm>

#include <aom/random.hpp>
#include <aom/world.hpp>

#include "aom/core/pipeline_settings.hpp"

namespace aom::core {

bool mayReachWorld(const std::string& kind) { return kind == "world" || kind == "camera" || kind == "arm"; }

std::uint64_t instanceSeed(std::uint64_t run_seed, const std::string& id) {
  std::uint64_t hash = 1469598103934665603ull;  // FNV-1a
  for (const unsigned char c : id) hash = (hash ^ c) * 1099511628211ull;
  return splitMix64Mix(run_seed ^ hash);
}

class InstanceSet::InstanceContext final : public Context {
 public:
  InstanceContext(const InstanceSet& owner, std::string id, std::string plugin, std::string kind, RunLog& log,
                  std::string run_directory, std::uint64_t seed, TimingTotals& timings, DerivedSettings& derived,
                  Watchdog& watchdog)
      : owner_(owner),
        id_(std::move(id)),
        plugin_(std::move(plugin)),
        kind_(std::move(kind)),
        logger_(log, id_),
        run_directory_(std::move(run_directory)),
        seed_(seed),
        timings_(timings),
        derived_(derived),
        watchdog_(watchdog) {}

  const std::string& instanceId() const override { return id_; }
  const std::string& pluginName() const override { return plugin_; }
  Logger& logger() override { return logger_; }
  const std::string& runDirectory() const override { return run_directory_; }
  std::uint64_t seed() const override { return seed_; }
  void recordTiming(std::string_view operation, double seconds) override {
    auto& entry = timings_.entries[{id_, std::string(operation)}];
    entry.calls += 1;
    entry.seconds += seconds;
  }
  void reportDerived(std::string_view key, std::string_view value, std::string_view reason) override {
    derived_.report(id_, key, value, reason);
  }
  void callStarted(const char* operation) override { watchdog_.started({&id_, &plugin_, &kind_}, operation); }
  void callEnded() override { watchdog_.ended(); }

 protected:
  Plugin* findInstance(const std::string& id) override {
    Plugin* plugin = owner_.find(id);
    if (plugin != nullptr && std::string(plugin->kind()) == World::kKind && !mayReachWorld(kind_))
      throw ConfigError(id, "a " + kind_ + " plugin may not reach a world: ground truth is for evaluation only");
    return plugin;
  }

 private:
  const InstanceSet& owner_;
  std::string id_;
  std::string plugin_;
  std::string kind_;
  InstanceLogger logger_;
  std::string run_directory_;
  std::uint64_t seed_;
  TimingTotals& timings_;
  DerivedSettings& derived_;
  Watchdog& watchdog_;
};

InstanceSet::InstanceSet(const ResolvedConfig& config, const PluginRegistry& registry, RunLog& log,
                         std::string run_directory)
    : derived_(log, run_directory.empty() ? std::string() : run_directory + "/derived.yaml") {
  watchdog_.setLimits(pluginTimeouts(config.pipeline));
  // A device that never answers while it is configured (a camera that does
  // not connect) stops here too; the run, once it starts, hands its own handler.
  watchdog_.arm([&log](const CallOverrun& overrun) {
    log.error("stopped while the instances were configured: " + overrun.describe() +
              "; nothing was run: check the device, or raise the limit");
  });
  // Instances arrive in dependency order: anything an instance refers to is
  // already configured when its own configure() runs.
  for (const auto& instance : config.instances) {
    const PluginEntry& entry = *instance.plugin;
    Slot slot;
    slot.id = instance.id;
    slot.context = std::make_unique<InstanceContext>(*this, instance.id, entry.name, entry.kind, log, run_directory,
                                                     instanceSeed(config.seed, instance.id), timings_, derived_, watchdog_);
    const std::string what = "instance '" + instance.id + "' (plugin " + entry.name + " from " + entry.library.string() + ")";
    try {
      slot.plugin = registry.create(entry);
    } catch (const std::exception& e) {
      throw InstanceError(instance.location, instance.id, what + ": construction failed: " + e.what());
    }
    try {
      slot.plugin->configure(instance.params, *slot.context);
    } catch (const std::exception& e) {
      throw InstanceError(instance.location, instance.id, what + ": configure failed: " + e.what());
    }
    slots_.push_back(std::move(slot));
  }
}

InstanceSet::~InstanceSet() {
  // Dependents first: reverse construction order.
  while (!slots_.empty()) slots_.pop_back();
}

Plugin* InstanceSet::find(const std::string& id) const {
  for (const auto& slot : slots_)
    if (slot.id == id) return slot.plugin.get();
  return nullptr;
}

std::vector<std::string> InstanceSet::ids() const {
  std::vector<std::string> out;
  for (const auto& slot : slots_) out.push_back(slot.id);
  return out;
}

std::string InstanceSet::saveStates() const {
  std::vector<std::string> states;
  std::size_t bytes = 64 + 64 * timings_.entries.size();
  for (const auto& slot : slots_) {
    states.push_back(slot.plugin->saveState());
    bytes += 16 + slot.id.size() + states.back().size();
  }
  StateWriter out;
  out.reserve(bytes);  // a simulated world is megabytes: one copy, not a copy per doubling
  out.put(std::uint64_t(slots_.size()));
  for (std::size_t i = 0; i < slots_.size(); ++i) {
    out.put(slots_[i].id);
    out.put(states[i]);
  }
  out.put(std::uint64_t(timings_.entries.size()));
  for (const auto& [key, entry] : timings_.entries) {
    out.put(key.first), out.put(key.second);
    out.put(entry.calls), out.put(entry.seconds);
  }
  return out.take();
}

void InstanceSet::restoreStates(const std::string& bytes) {
  StateReader in(bytes, "the instances");
  const auto count = in.read<std::uint64_t>();
  for (std::uint64_t i = 0; i < count; ++i) {
    const auto id = in.read<std::string>();
    const auto state = in.read<std::string>();
    Plugin* plugin = find(id);
    if (plugin == nullptr)
      throw Error("the checkpoint has a state for instance '" + id + "', which the config does not define; resume with "
                  "the run folder's own config.yaml");
    plugin->restoreState(state);
  }
  if (count != slots_.size())
    throw Error("the checkpoint holds " + std::to_string(count) + " instance states, the config defines " +
                std::to_string(slots_.size()) + "; resume with the run folder's own config.yaml");
  timings_.entries.clear();
  const auto timings = in.read<std::uint64_t>();
  for (std::uint64_t i = 0; i < timings; ++i) {
    std::pair<std::string, std::string> key;
    in.get(key.first), in.get(key.second);
    TimingTotals::Entry& entry = timings_.entries[key];
    in.get(entry.calls), in.get(entry.seconds);
  }
  in.expectEnd();
}

}  // namespace aom::core
