#pragma once
// Helpers shared by the integration tests: running the aom binary, temporary
// folders, reading files.
#include <exception>
#include <filesystem>
#include <string>
#include <vector>

namespace aom::test {

struct CommandResult {
  int exit_code = -1;
  std::string out;  ///< stdout
  std::string err;  ///< stderr
};

/// Runs `aom ARGS` from the source folder with AOM_PLUGIN_PATH cleared.
CommandResult runAom(const std::string& arguments);

/// A fresh, empty folder removed at destruction.
class TempFolder {
 public:
  explicit TempFolder(const std::string& tag);
  ~TempFolder();
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

std::string readFile(const std::filesystem::path& path);
std::vector<std::string> lines(const std::string& text);

/// What `body` throws, as text, or "(no error)": tests check error messages.
template <class F>
std::string errorOf(F&& body) {
  try {
    body();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "(no error)";
}

}  // namespace aom::test
