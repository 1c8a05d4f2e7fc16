#pragma once
// The watchdog on plugin calls (pipeline.plugin_timeout_s). Every call of a
// kind's public method is announced (Context::callStarted / callEnded); one
// thread waits for the earliest deadline among the calls in progress. A C++
// thread cannot be stopped safely from outside, so an overrun call is never
// interrupted: the watchdog freezes every plugin call (any call that returns
// or starts from then on blocks for good), hands the overrun to the handler,
// which writes what the run has, and ends the process with kExitCode.
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <map>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

namespace aom::core {

/// The call that overran, by name.
struct CallOverrun {
  std::string instance, plugin, kind, operation;
  double limit_s = 0.0;
  bool on_run_thread = false;  ///< made by the thread that armed the watchdog (the pipeline's)
  /// "arm 'arm' (plugin sim_arm) call push did not return within 120 s (pipeline.plugin_timeout_s.arm)"
  std::string describe() const;
};

class Watchdog {
 public:
  /// The process's exit status after an overrun (README, exit status).
  static constexpr int kExitCode = 3;
  /// Runs on the watchdog's thread while the overrun call and every other
  /// plugin call stay blocked; the process ends when it returns.
  using Handler = std::function<void(const CallOverrun&)>;

  Watchdog() = default;
  ~Watchdog();
  Watchdog(const Watchdog&) = delete;
  Watchdog& operator=(const Watchdog&) = delete;

  /// Seconds a call of each kind may take; a kind not listed, or 0, is not watched.
  void setLimits(std::map<std::string, double> seconds_by_kind);
  double limit(const std::string& kind) const;
  /// Starts watching; the calling thread is the run's thread. Until then calls
  /// cost nothing. Armed already: `handler` replaces the handler.
  void arm(Handler handler);

  struct Caller {
    const std::string* instance;
    const std::string* plugin;
    const std::string* kind;
  };
  void started(const Caller& caller, const char* operation);
  void ended();

 private:
  using Clock = std::chrono::steady_clock;
  struct Call {
    std::uint64_t number;
    Caller caller;
    const char* operation;
    Clock::time_point deadline;
    std::thread::id thread;
  };
  void watch();
  [[noreturn]] void freeze(std::unique_lock<std::mutex>& lock);
  [[noreturn]] void stop(const Call& call);

  std::map<std::string, double> limits_;
  Handler handler_;
  std::thread::id run_thread_;
  std::atomic<bool> armed_{false};  ///< set before the thread starts, never cleared while it runs
  std::mutex mutex_;
  std::condition_variable wake_;
  /// The calls in progress (a few: nested ones), in memory reserved when armed,
  /// so that watching allocates nothing per call and leaves the heap as it was.
  std::vector<Call> calls_;
  std::uint64_t next_call_ = 1;
  Clock::time_point waiting_until_ = Clock::time_point::max();
  bool fired_ = false;
  bool closing_ = false;
  std::thread thread_;
};

}  // namespace aom::core
