#include "aom/core/derived_settings.hpp"

#include <cstdio>
#include <fstream>

#include <yaml-cpp/yaml.h>

#include <aom/whole_file.hpp>

namespace aom::core {

void DerivedSettings::report(std::string_view source, std::string_view key, std::string_view value,
                             std::string_view reason) {
  const std::lock_guard<std::mutex> lock(mutex_);
  const std::string name = std::string(source) + "." + std::string(key);
  auto [it, first] = entries_.try_emplace(name);
  Entry& entry = it->second;
  if (!first && entry.value == value) return;
  if (!first) ++entry.changes;
  entry.value = value;
  entry.reason = reason;
  log_.write(LogLevel::Info, source, "derived " + std::string(key) + " " + std::string(value) + ": " + std::string(reason));
  write();
}

std::map<std::string, DerivedSettings::Entry> DerivedSettings::entries() const {
  const std::lock_guard<std::mutex> lock(mutex_);
  return entries_;
}

void DerivedSettings::write() const {
  if (file_.empty()) return;
  YAML::Emitter out;
  out << YAML::Comment("Settings derived at run time from what the camera saw (the config left them to be "
                       "derived); the latest value of each, with its reason.");
  out << YAML::BeginMap;
  for (const auto& [name, entry] : entries_) {
    out << YAML::Key << name << YAML::Value << YAML::BeginMap;
    out << YAML::Key << "value" << YAML::Value << entry.value;
    out << YAML::Key << "reason" << YAML::Value << entry.reason;
    out << YAML::Key << "changes" << YAML::Value << entry.changes;
    out << YAML::EndMap;
  }
  out << YAML::EndMap;
  try {
    writeFileWhole(file_, {out.c_str(), "\n"});
  } catch (const Error& error) {
    log_.warn(std::string(error.what()) + "; the derived settings stay in the log only");
  }
}

}  // namespace aom::core
