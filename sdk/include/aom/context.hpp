#pragma once
// What the host gives every plugin instance: its id, a logger, the run
// directory, a seed of its own, a place for timings, and access to the other
// instances of the config by id (a simulated camera finds its world this way).
#include <cstdint>
#include <string>
#include <string_view>

#include "errors.hpp"

namespace aom {

class Plugin;

enum class LogLevel : std::uint8_t { Debug, Info, Warn, Error };

class Logger {
 public:
  virtual ~Logger() = default;
  virtual void write(LogLevel level, std::string_view message) = 0;

  void debug(std::string_view message) { write(LogLevel::Debug, message); }
  void info(std::string_view message) { write(LogLevel::Info, message); }
  void warn(std::string_view message) { write(LogLevel::Warn, message); }
  void error(std::string_view message) { write(LogLevel::Error, message); }
};

class Context {
 public:
  virtual ~Context() = default;

  /// The config's id of this instance ("camera", "registration_fine", ...).
  virtual const std::string& instanceId() const = 0;
  /// The plugin name this instance was made from ("sim_kinect_v1", ...).
  virtual const std::string& pluginName() const = 0;
  /// Messages are prefixed with the instance id and go to the console and the run log.
  virtual Logger& logger() = 0;
  /// Folder of this run; plugins may write files below it.
  virtual const std::string& runDirectory() const = 0;
  /// Seed of this instance: derived from the run's seed and the instance id,
  /// so adding an instance does not change the others' random streams.
  virtual std::uint64_t seed() const = 0;
  /// Accumulates the time spent in one operation (for metrics.json).
  virtual void recordTiming(std::string_view operation, double seconds) = 0;
  /// A setting this instance derived at run time from what it has seen,
  /// because the config left it to be derived ("push_height", "15 mm",
  /// "the footprint is 38 mm across: pushed higher it would tip"). The host
  /// logs it when the value changes and keeps the latest value with its
  /// reason in the run folder's derived.yaml. Round the value to what matters,
  /// so that noise does not log a change at every call.
  virtual void reportDerived(std::string_view key, std::string_view value, std::string_view reason) = 0;
  /// The host's watchdog (pipeline.plugin_timeout_s): the kinds' public
  /// methods announce every call before the plugin's hook runs and again when
  /// it has returned or thrown. A call that overruns its kind's limit is never
  /// interrupted (a thread cannot be killed safely): the host writes what the
  /// run has and ends the process, and callEnded does not return then.
  virtual void callStarted(const char* operation) { (void)operation; }
  virtual void callEnded() {}

  /// Another instance of the config, which must be of kind `Kind`.
  template <class Kind>
  Kind& instance(const std::string& id) {
    Plugin* plugin = findInstance(id);
    if (plugin == nullptr)
      throw ConfigError(id, "no instance with this id in the config; add it or fix the reference");
    return checkedCast<Kind>(plugin, id);
  }

 protected:
  virtual Plugin* findInstance(const std::string& id) = 0;

 private:
  template <class Kind>
  static Kind& checkedCast(Plugin* plugin, const std::string& id);
};

}  // namespace aom
