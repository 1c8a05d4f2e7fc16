#pragma once
// The settings instances derive at run time from what the camera has seen
// (a config value left to be derived): each is logged when its value changes
// and the latest value with its reason is kept in the run folder's
// derived.yaml, rewritten at each change so that a run stopped half way keeps
// what it had derived.
#include <map>
#include <mutex>
#include <string>
#include <string_view>

#include "aom/core/run_log.hpp"

namespace aom::core {

class DerivedSettings {
 public:
  /// `file` empty: logged only.
  DerivedSettings(RunLog& log, std::string file) : log_(log), file_(std::move(file)) {}

  /// `source` is the instance id ("push_planner") or "pipeline".
  void report(std::string_view source, std::string_view key, std::string_view value, std::string_view reason);

  struct Entry {
    std::string value;
    std::string reason;
    int changes = 0;  ///< how often the value changed after it was first derived
  };
  /// Keyed "source.key".
  std::map<std::string, Entry> entries() const;

 private:
  void write() const;
  RunLog& log_;
  std::string file_;
  mutable std::mutex mutex_;
  std::map<std::string, Entry> entries_;
};

}  // namespace aom::core
