#pragma once
// Files of the run folder written whole or not at all. A run killed, or a disk
// that fills, while a file is written leaves the previous file (or none),
// never a cut one that a reader or a resume would take for the real thing.
#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <string>
#include <string_view>
#include <vector>

#include <aom/errors.hpp>

namespace aom {

namespace detail {

inline std::string wholeFileFix(int error) {
  switch (error) {
    case ENOSPC:
    case EDQUOT: return "free space on the disk that holds it";
    case EROFS:
    case EACCES:
    case EPERM: return "make its folder writable, or choose another output folder";
    default: return "check the disk and the folder";
  }
}

/// Thrown with the file (its temporary name), the system's reason and the fix;
/// `then` is added to the fix (e.g. "then resume the run").
[[noreturn]] inline void throwWholeFileError(const std::string& what, const std::string& path, int error,
                                             const std::string& then) {
  throw Error("cannot write " + (what.empty() ? std::string() : what + " ") + "'" + path + "': " +
              std::strerror(error) + "; " + wholeFileFix(error) + (then.empty() ? "" : ", " + then));
}

}  // namespace detail

/// Writes the `pieces`, one after the other, to PATH.partial, flushes them to
/// the disk (fsync) and renames the file to `path`. On any failure the partial
/// file is removed, `path` keeps what it held, and aom::Error names the file
/// (`what` says which, e.g. "the checkpoint file"), the reason and the fix.
inline void writeFileWhole(const std::string& path, const std::vector<std::string_view>& pieces,
                           const std::string& what = "", const std::string& then = "") {
  const std::string temporary = path + ".partial";
  const int fd = ::open(temporary.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) detail::throwWholeFileError(what, temporary, errno, then);
  const auto fail = [&](int error) {
    ::close(fd);
    ::unlink(temporary.c_str());  // no half file left behind on a full disk
    detail::throwWholeFileError(what, temporary, error, then);
  };
  for (std::string_view piece : pieces) {
    const char* data = piece.data();
    std::size_t size = piece.size();
    while (size > 0) {
      const ssize_t written = ::write(fd, data, size);
      if (written < 0 && errno == EINTR) continue;
      if (written <= 0) fail(written < 0 ? errno : EIO);
      data += written, size -= std::size_t(written);
    }
  }
  // EINVAL: the file cannot be synced (a device, not a disk file): nothing to wait for.
  if (::fsync(fd) != 0 && errno != EINVAL && errno != EROFS) fail(errno);
  if (::close(fd) != 0) {
    const int error = errno;
    ::unlink(temporary.c_str());
    detail::throwWholeFileError(what, temporary, error, then);
  }
  if (std::rename(temporary.c_str(), path.c_str()) != 0) {
    const int error = errno;
    ::unlink(temporary.c_str());
    throw Error("cannot rename " + (what.empty() ? std::string() : what + " ") + "'" + temporary + "' to '" + path +
                "': " + std::strerror(error) + "; " + detail::wholeFileFix(error) + (then.empty() ? "" : ", " + then));
  }
}

}  // namespace aom
