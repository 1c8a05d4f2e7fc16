#include "aom/sweep/revision.hpp"

#include <cstdlib>
#include <fstream>
#include <optional>

namespace aom::sweep {
namespace fs = std::filesystem;

namespace {

std::optional<std::string> firstLine(const fs::path& path) {
  std::ifstream in(path);
  std::string line;
  if (!in || !std::getline(in, line)) return std::nullopt;
  while (!line.empty() && (line.back() == '\r' || line.back() == ' ')) line.pop_back();
  return line;
}

/// .git is a folder, or (worktrees, submodules) a file "gitdir: PATH".
std::optional<fs::path> gitDirectory(const fs::path& source_dir) {
  const fs::path dot_git = source_dir / ".git";
  if (fs::is_directory(dot_git)) return dot_git;
  const auto line = firstLine(dot_git);
  if (!line || line->rfind("gitdir: ", 0) != 0) return std::nullopt;
  const fs::path target(line->substr(8));
  return target.is_absolute() ? target : source_dir / target;
}

std::optional<std::string> packedRef(const fs::path& git, const std::string& ref) {
  std::ifstream in(git / "packed-refs");
  for (std::string line; std::getline(in, line);)
    if (line.size() > 41 && line[40] == ' ' && line.substr(41) == ref) return line.substr(0, 40);
  return std::nullopt;
}

/// A worktree's refs live in the common folder named by its commondir file.
fs::path commonDirectory(const fs::path& git) {
  const auto common = firstLine(git / "commondir");
  if (!common) return git;
  const fs::path path(*common);
  return path.is_absolute() ? path : git / path;
}

}  // namespace

std::string projectRevision(const fs::path& source_dir) {
  const auto git = gitDirectory(source_dir);
  if (!git) return "unknown";
  const auto head = firstLine(*git / "HEAD");
  if (!head) return "unknown";
  if (head->rfind("ref: ", 0) != 0) return *head;  // detached: the hash itself
  const std::string ref = head->substr(5);
  for (const fs::path& folder : {*git, commonDirectory(*git)}) {
    if (const auto hash = firstLine(folder / ref)) return *hash;
    if (const auto hash = packedRef(folder, ref)) return *hash;
  }
  return "unknown";  // a branch without commits
}

std::string buildRevision() {
  if (const char* set = std::getenv("AOM_GIT_REVISION"); set && *set) return set;
  return AOM_SWEEP_BUILD_REVISION;
}

std::string sourceTreeRevision() { return projectRevision(AOM_SWEEP_SOURCE_DIR); }

}  // namespace aom::sweep
