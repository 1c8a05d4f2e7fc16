#pragma once
// The run's log: console (stderr) from the start, plus the run folder's
// aom.log once it exists. spdlog stays inside run_log.cpp.
#include <memory>
#include <string>
#include <string_view>

#include <aom/context.hpp>

namespace aom::core {

class RunLog {
 public:
  explicit RunLog(LogLevel console_level = LogLevel::Info);
  ~RunLog();
  void attachFile(const std::string& path);
  void write(LogLevel level, std::string_view source, std::string_view message);
  void debug(std::string_view message) { write(LogLevel::Debug, "aom", message); }
  void info(std::string_view message) { write(LogLevel::Info, "aom", message); }
  void warn(std::string_view message) { write(LogLevel::Warn, "aom", message); }
  void error(std::string_view message) { write(LogLevel::Error, "aom", message); }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// An aom::Logger that tags messages with an instance id.
class InstanceLogger final : public Logger {
 public:
  InstanceLogger(RunLog& log, std::string source) : log_(log), source_(std::move(source)) {}
  void write(LogLevel level, std::string_view message) override { log_.write(level, source_, message); }

 private:
  RunLog& log_;
  std::string source_;
};

}  // namespace aom::core
