#include "aom/core/run_log.hpp"

#include <spdlog/sinks/basic_file_sink.h>
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

namespace aom::core {

struct RunLog::Impl {
  std::shared_ptr<spdlog::logger> logger;
};

namespace {
spdlog::level::level_enum toSpd(LogLevel level) {
  switch (level) {
    case LogLevel::Debug: return spdlog::level::debug;
    case LogLevel::Info: return spdlog::level::info;
    case LogLevel::Warn: return spdlog::level::warn;
    case LogLevel::Error: return spdlog::level::err;
  }
  return spdlog::level::info;
}
}  // namespace

RunLog::RunLog(LogLevel console_level) : impl_(std::make_unique<Impl>()) {
  auto console = std::make_shared<spdlog::sinks::stderr_color_sink_mt>();
  console->set_level(toSpd(console_level));
  console->set_pattern("[%H:%M:%S.%e] %^%l%$ %v");
  impl_->logger = std::make_shared<spdlog::logger>("aom", console);
  impl_->logger->set_level(spdlog::level::debug);
  impl_->logger->flush_on(spdlog::level::info);
}

RunLog::~RunLog() { impl_->logger->flush(); }

void RunLog::attachFile(const std::string& path) {
  auto file = std::make_shared<spdlog::sinks::basic_file_sink_mt>(path, /*truncate=*/false);
  file->set_level(spdlog::level::debug);
  file->set_pattern("%Y-%m-%dT%H:%M:%S.%e %l %v");
  impl_->logger->sinks().push_back(file);
}

void RunLog::write(LogLevel level, std::string_view source, std::string_view message) {
  impl_->logger->log(toSpd(level), "[{}] {}", source, message);
}

}  // namespace aom::core
