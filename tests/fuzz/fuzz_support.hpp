#pragma once
// Shared by the fuzz targets: a scratch folder per process (the readers that
// only take a path get the input written to a file in it) and the splitting
// of one input into several files.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>
#include <vector>

namespace aom::fuzz {

/// /tmp/aom-fuzz-NAME-PID, emptied at first use.
inline const std::filesystem::path& scratch(const std::string& name) {
  static const std::filesystem::path folder = [&] {
    const auto path = std::filesystem::temp_directory_path() / ("aom-fuzz-" + name + "-" + std::to_string(::getpid()));
    std::filesystem::remove_all(path);
    std::filesystem::create_directories(path);
    return path;
  }();
  return folder;
}

inline std::string write(const std::filesystem::path& path, std::string_view bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), std::streamsize(bytes.size()));
  return path.string();
}

/// The input cut at every `separator` (a line of its own in the seeds).
inline std::vector<std::string_view> split(const std::uint8_t* data, std::size_t size, std::string_view separator) {
  std::string_view rest(reinterpret_cast<const char*>(data), size);
  std::vector<std::string_view> parts;
  for (std::size_t at; (at = rest.find(separator)) != std::string_view::npos;) {
    parts.push_back(rest.substr(0, at));
    rest.remove_prefix(at + separator.size());
  }
  parts.push_back(rest);
  return parts;
}

}  // namespace aom::fuzz
