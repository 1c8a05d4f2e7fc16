#include "aom/core/watchdog.hpp"

#include <cstdio>
#include <cstdlib>
#include <exception>
#include <iostream>
#include <sstream>
#include <vector>

namespace aom::core {
namespace {
/// The numbers of this thread's calls in progress, innermost last (0: not watched).
thread_local std::vector<std::uint64_t> calls_of_this_thread;
}  // namespace

std::string CallOverrun::describe() const {
  std::ostringstream text;
  text << kind << " '" << instance << "' (plugin " << plugin << ") call " << operation << " did not return within "
       << limit_s << " s (pipeline.plugin_timeout_s." << kind << ")";
  return text.str();
}

Watchdog::~Watchdog() {
  if (!thread_.joinable()) return;
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    closing_ = true;
  }
  wake_.notify_all();
  thread_.join();
}

void Watchdog::setLimits(std::map<std::string, double> seconds_by_kind) { limits_ = std::move(seconds_by_kind); }

double Watchdog::limit(const std::string& kind) const {
  const auto found = limits_.find(kind);
  return found == limits_.end() ? 0.0 : found->second;
}

void Watchdog::arm(Handler handler) {
  if (thread_.joinable()) {  // armed already (while the instances were configured): the run's own handler now
    const std::lock_guard<std::mutex> lock(mutex_);
    handler_ = std::move(handler);
    return;
  }
  handler_ = std::move(handler);
  run_thread_ = std::this_thread::get_id();
  calls_.reserve(64);
  armed_ = true;
  thread_ = std::thread([this] { watch(); });
}

void Watchdog::started(const Caller& caller, const char* operation) {
  const double limit_s = armed_ ? limit(*caller.kind) : 0.0;
  if (!armed_) {
    calls_of_this_thread.push_back(0);
    return;
  }
  std::unique_lock<std::mutex> lock(mutex_);
  if (fired_) freeze(lock);
  if (limit_s <= 0.0) {
    calls_of_this_thread.push_back(0);
    return;
  }
  const auto deadline = Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(limit_s));
  const std::uint64_t number = next_call_++;
  calls_.push_back(Call{number, caller, operation, deadline, std::this_thread::get_id()});
  calls_of_this_thread.push_back(number);
  // Only an earlier deadline wakes the watchdog; an ended call is dropped when it wakes.
  if (deadline < waiting_until_) wake_.notify_one();
}

void Watchdog::ended() {
  if (calls_of_this_thread.empty()) return;
  const std::uint64_t number = calls_of_this_thread.back();
  calls_of_this_thread.pop_back();
  if (!armed_) return;
  std::unique_lock<std::mutex> lock(mutex_);
  if (fired_) freeze(lock);
  if (number == 0) return;
  for (auto call = calls_.begin(); call != calls_.end(); ++call)
    if (call->number == number) {
      calls_.erase(call);
      return;
    }
}

void Watchdog::freeze(std::unique_lock<std::mutex>& lock) {
  for (;;) wake_.wait(lock);  // until the handler ends the process
}

void Watchdog::watch() {
  std::unique_lock<std::mutex> lock(mutex_);
  while (!closing_) {
    const Call* earliest = nullptr;
    for (const Call& call : calls_)
      if (earliest == nullptr || call.deadline < earliest->deadline) earliest = &call;
    waiting_until_ = earliest != nullptr ? earliest->deadline : Clock::time_point::max();
    if (earliest != nullptr && Clock::now() >= earliest->deadline) {
      fired_ = true;
      const Call overrun = *earliest;
      lock.unlock();
      stop(overrun);
    }
    if (earliest != nullptr) wake_.wait_until(lock, waiting_until_);
    else wake_.wait(lock);
  }
}

void Watchdog::stop(const Call& call) {
  CallOverrun overrun{*call.caller.instance, *call.caller.plugin, *call.caller.kind, call.operation,
                      limit(*call.caller.kind), call.thread == run_thread_};
  Handler handler;
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    handler = handler_;
  }
  try {
    if (handler) handler(overrun);
  } catch (const std::exception& e) {
    std::cerr << "aom: while stopping after a plugin call overran: " << e.what() << "\n";
  }
  // std::_Exit, not exit(): the overrun call's thread still runs inside the
  // plugin, so no destructor (of the instances, the libraries, statics) may run.
  std::fflush(nullptr);
  std::_Exit(kExitCode);
}

}  // namespace aom::core
