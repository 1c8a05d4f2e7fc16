#include "aom/core/run_directory.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <ctime>
#include <fstream>

#include <yaml-cpp/yaml.h>

#include <aom/version.hpp>

namespace aom::core {
namespace fs = std::filesystem;

namespace {

std::string timestamp() {
  const std::time_t now = std::time(nullptr);
  std::tm local{};
  localtime_r(&now, &local);
  char text[32];
  std::strftime(text, sizeof text, "%Y%m%d-%H%M%S", &local);
  return text;
}

void writeFile(const fs::path& path, const std::string& content) {
  std::ofstream out(path);
  out << content;
  out.flush();  // a full disk shows only when the bytes leave the buffer
  if (!out)
    throw Error("cannot write " + path.string() + ": " + std::strerror(errno) +
                "; check the free space and permissions of the run folder");
}

/// Creating and removing a file is the only sure test: access(W_OK) says yes
/// to root on a folder it still cannot write into (/sys, a read-only mount).
void requireWritable(const fs::path& folder) {
  const fs::path probe = folder / ".aom-write-test";
  const int fd = ::open(probe.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
  if (fd < 0)
    throw Error("run folder '" + folder.string() + "' is not writable (" + std::strerror(errno) +
                "); choose another --out or run.root");
  ::close(fd);
  ::unlink(probe.c_str());
}

}  // namespace

fs::path createRunDirectory(const ResolvedConfig& config, const std::optional<std::string>& out) {
  std::error_code error;
  fs::path path;
  if (out) {
    path = *out;
    if (fs::exists(path) && !fs::is_empty(path, error))
      throw Error("run folder '" + path.string() + "' exists and is not empty; choose another --out or remove it");
  } else {
    const fs::path base = fs::path(config.run_root) / (config.run_name + "-" + timestamp());
    path = base;
    for (int n = 2; fs::exists(path); ++n) path = base.string() + "-" + std::to_string(n);
  }
  fs::create_directories(path, error);
  if (error)
    throw Error("cannot create run folder '" + path.string() + "': " + error.message() +
                "; choose another --out or run.root");
  requireWritable(path);
  return path;
}

void writeRunRecord(const fs::path& directory, const ResolvedConfig& config, const std::string& command_line) {
  writeFile(directory / "config.yaml", config.toYaml());
  YAML::Emitter versions;
  versions << YAML::BeginMap << YAML::Key << "aom" << YAML::Value << AOM_VERSION_STRING;
  versions << YAML::Key << "sdk_abi" << YAML::Value << AOM_SDK_ABI_VERSION;
  versions << YAML::Key << "instances" << YAML::Value << YAML::BeginMap;
  for (const auto& instance : config.instances) {
    versions << YAML::Key << instance.id << YAML::Value << YAML::BeginMap;
    versions << YAML::Key << "plugin" << YAML::Value << instance.plugin->name;
    versions << YAML::Key << "kind" << YAML::Value << instance.plugin->kind;
    versions << YAML::Key << "version" << YAML::Value << instance.plugin->version;
    versions << YAML::Key << "library" << YAML::Value << instance.plugin->library.string();
    versions << YAML::EndMap;
  }
  versions << YAML::EndMap << YAML::EndMap;
  writeFile(directory / "versions.yaml", std::string(versions.c_str()) + "\n");
  writeFile(directory / "command.txt", command_line + "\n");
}

}  // namespace aom::core
