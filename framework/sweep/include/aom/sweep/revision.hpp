#pragma once
// The project's git revision, read from .git files (no git process): HEAD,
// the branch's ref or packed-refs. Uncommitted changes are not detected.
#include <filesystem>
#include <string>

namespace aom::sweep {

/// HEAD of the tree at `source_dir` now; "unknown" without a readable .git.
std::string projectRevision(const std::filesystem::path& source_dir);

/// The revision this aom was built from (HEAD when CMake last ran; CMake runs
/// again when HEAD moves), or $AOM_GIT_REVISION when set (installs, tarballs).
/// Recorded with every cell: it names the code that ran.
std::string buildRevision();

/// HEAD of the source tree this aom was built from, now: differs from
/// buildRevision() when commits came after the build (rebuild to run them).
std::string sourceTreeRevision();

}  // namespace aom::sweep
