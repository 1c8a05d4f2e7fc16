// Checkpoint files. See checkpoint.hpp; the records' encoding is state_codec.hpp.
#include "aom/pipeline/checkpoint.hpp"

#include <fcntl.h>
#include <unistd.h>
#include <zlib.h>

#include <cerrno>
#include <cstddef>
#include <cstring>
#include <filesystem>
#include <initializer_list>
#include <fstream>
#include <iterator>

#include <aom/errors.hpp>
#include <aom/whole_file.hpp>

#include "state_codec.hpp"

namespace aom::pipeline {
namespace {
namespace fs = std::filesystem;

/// Writes `pieces` one after the other into `path`, then the CRC-32 of all of
/// them, so that a file cut short or overwritten is refused, never resumed from.
/// Whole or not at all (writeFileWhole): a kill leaves the old file or the new one.
void writeFile(const std::string& path, std::initializer_list<const std::string*> pieces) {
  uLong crc = crc32_z(0L, Z_NULL, 0);
  for (const std::string* bytes : pieces) crc = crc32_z(crc, reinterpret_cast<const Bytef*>(bytes->data()), bytes->size());
  const char trailer[4] = {char(crc & 0xff), char((crc >> 8) & 0xff), char((crc >> 16) & 0xff), char((crc >> 24) & 0xff)};
  std::vector<std::string_view> all;
  for (const std::string* bytes : pieces) all.emplace_back(*bytes);
  all.emplace_back(trailer, sizeof trailer);
  writeFileWhole(path, all, "the checkpoint file", "then resume the run");
}

/// The file's bytes without its checksum; throws Error naming the file when
/// it is missing, cut short or damaged.
std::string readFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error("cannot read the checkpoint file '" + path + "'");
  std::string bytes{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  std::uint32_t stored = 0;
  if (bytes.size() >= 4)
    for (int i = 0; i < 4; ++i) stored |= std::uint32_t(static_cast<unsigned char>(bytes[bytes.size() - 4 + i])) << (8 * i);
  const bool intact = bytes.size() >= 4 &&
                      crc32_z(crc32_z(0L, Z_NULL, 0), reinterpret_cast<const Bytef*>(bytes.data()), bytes.size() - 4) == stored;
  if (!intact)
    throw Error("the checkpoint file '" + path + "' does not end in the checksum of its contents: it was cut short, " +
                "damaged or written by an older aom; the run cannot resume from it (start it again)");
  bytes.resize(bytes.size() - 4);
  return bytes;
}

constexpr char kMagic[] = "AOM_CHECKPOINT";

/// FNV-1a of the run folder's config.yaml: which run a checkpoint file belongs to.
std::uint64_t configHash(const std::string& run_directory) {
  std::ifstream in(fs::path(run_directory) / "config.yaml", std::ios::binary);
  std::uint64_t hash = 1469598103934665603ull;
  for (std::istreambuf_iterator<char> c(in), end; c != end; ++c) hash = (hash ^ static_cast<unsigned char>(*c)) * 1099511628211ull;
  return hash;
}

/// Starts a reader past the file's header, checked: magic, format, run.
void checkHeader(StateReader& in, const std::string& path, std::uint64_t run) {
  if (in.read<std::string>() != kMagic) throw Error("'" + path + "' is not an aom checkpoint file; start the run again");
  const auto format = in.read<std::uint32_t>();
  if (format != codec::kCheckpointFormat)
    throw Error("'" + path + "' is a checkpoint of format " + std::to_string(format) + ", this aom reads format " +
                std::to_string(codec::kCheckpointFormat) + "; start the run again");
  if (in.read<std::uint64_t>() != run)
    throw Error("'" + path + "' belongs to another run: it was written with a config.yaml other than this folder's "
                "(copied from another folder, or the config edited since); resuming would give a wrong state");
}

/// An appended file named by a checkpoint: a plain name inside the run folder.
bool insideRunFolder(const std::string& name) {
  const fs::path path(name);
  // A NUL ends the name for the system: "\0csv" would name the run folder itself (fuzz_checkpoint).
  if (name.empty() || path.is_absolute() || name.find('\0') != std::string::npos) return false;
  for (const auto& part : path)
    if (part == "..") return false;
  return true;
}

}  // namespace

std::uint64_t CheckpointStore::run() const {
  if (!run_) run_ = configHash(run_directory_);
  return *run_;
}

std::string CheckpointStore::header() const {
  StateWriter out;
  out.put(std::string(kMagic));
  out.put(codec::kCheckpointFormat);
  out.put(run());
  return out.take();
}

CheckpointStore::CheckpointStore(std::string run_directory) : run_directory_(std::move(run_directory)) {}

std::string CheckpointStore::folder() const { return (fs::path(run_directory_) / "checkpoint").string(); }
std::string CheckpointStore::path(const std::string& name) const { return (fs::path(folder()) / name).string(); }
bool CheckpointStore::exists() const { return fs::is_regular_file(path("state.bin")); }

void CheckpointStore::writeFramePoints(const FrameRecord& frame) const {
  fs::create_directories(folder());
  StateWriter out;
  codec::putPoints(out, frame);
  const std::string head = header();
  writeFile(path("frame_" + std::to_string(frame.loop + 1) + "_" + std::to_string(frame.index) + ".bin"),
            {&head, &out.bytes()});
}

void CheckpointStore::readFramePoints(FrameRecord& frame) const {
  const std::string file = path("frame_" + std::to_string(frame.loop + 1) + "_" + std::to_string(frame.index) + ".bin");
  const std::string bytes = readFile(file);
  StateReader in(bytes, "'" + file + "'");
  checkHeader(in, file, run());
  codec::getPoints(in, frame);
  in.expectEnd();
}

void CheckpointStore::writeModel(int merges, const PointCloud& model_M) const {
  fs::create_directories(folder());
  StateWriter out;
  codec::put(out, model_M);
  const std::string head = header();
  writeFile(path("model_" + std::to_string(merges) + ".bin"), {&head, &out.bytes()});
}

void CheckpointStore::removeModelsBefore(int merges) const {
  for (int older = 1; older < merges; ++older) fs::remove(path("model_" + std::to_string(older) + ".bin"));
}

void CheckpointStore::readModel(int merges, PointCloud& model_M) const {
  const std::string file = path("model_" + std::to_string(merges) + ".bin");
  const std::string bytes = readFile(file);
  StateReader in(bytes, "'" + file + "'");
  checkHeader(in, file, run());
  codec::get(in, model_M);
  in.expectEnd();
}

void CheckpointStore::writeState(std::string pipeline_state, std::string host_state,
                                 const std::vector<std::string>& appended_files, int model_in_use) {
  waitForWrites();
  fs::create_directories(folder());
  StateWriter out;
  out.put(std::string(kMagic));
  out.put(codec::kCheckpointFormat);
  out.put(run());
  out.put(std::uint64_t(appended_files.size()));
  for (const std::string& name : appended_files) {
    const fs::path file = fs::path(run_directory_) / name;
    out.put(name);
    std::error_code error;
    const bool regular = fs::is_regular_file(file, error);
    out.put(std::int64_t(regular ? std::int64_t(fs::file_size(file, error)) : -1));
  }
  // The file holds put(pipeline_state), put(host_state): their lengths here,
  // their bytes after, so that megabytes are not copied into one buffer.
  out.put(std::uint64_t(pipeline_state.size()));
  const std::size_t host_length_at = out.size();
  out.put(std::uint64_t(host_state.size()));
  std::string header = out.take();
  // The bytes stay the store's, so that they are freed on this thread, at the
  // next write: a buffer freed by the writer whenever it finished moved the
  // heap's later blocks, and CGAL's meshers, which break ties by address,
  // then gave a different mesh.ply from the same run.
  writing_ = {header.substr(0, host_length_at), std::move(pipeline_state), header.substr(host_length_at),
              std::move(host_state)};
  pending_ = std::async(std::launch::async, [this, model_in_use] {
    writeFile(path("state.bin"), {&writing_[0], &writing_[1], &writing_[2], &writing_[3]});
    if (model_in_use > 0) removeModelsBefore(model_in_use);
  });
}

void CheckpointStore::waitForWrites() {
  if (pending_.valid()) pending_.get();  // get() rethrows what the write threw
}

CheckpointStore::~CheckpointStore() {
  try {
    waitForWrites();
  } catch (const std::exception&) {  // the pipeline waits and reports before; nothing to tell here
  }
}

CheckpointStore::Saved CheckpointStore::readState() {
  waitForWrites();
  if (!exists())
    throw Error("'" + run_directory_ + "' has no checkpoint (" + path("state.bin") +
                "): it finished, or was started before checkpoints existed, or is not a run folder");
  const std::string bytes = readFile(path("state.bin"));
  StateReader in(bytes, "'" + path("state.bin") + "'");
  checkHeader(in, path("state.bin"), run());
  // Every file is checked before any is cut: a state that does not fit cuts nothing.
  std::vector<std::pair<fs::path, std::int64_t>> lengths;
  const auto files = in.read<std::uint64_t>();
  for (std::uint64_t i = 0; i < files; ++i) {
    const std::string name = in.read<std::string>();
    if (name.find('\0') != std::string::npos)  // said apart: the name itself would cut the message short
      throw Error("'" + path("state.bin") + "' names an appended file with a NUL byte in its name; start the run again");
    if (!insideRunFolder(name))
      throw Error("'" + path("state.bin") + "' names the file '" + name + "' outside the run folder; start the run again");
    const fs::path file = fs::path(run_directory_) / name;
    std::error_code error;
    if (fs::exists(file, error) && !fs::is_regular_file(file, error))  // a folder (`checkpoint/`) is never appended to
      throw Error("'" + path("state.bin") + "' names '" + name + "', which is not a file of the run folder; start the run again");
    lengths.emplace_back(file, in.read<std::int64_t>());
  }
  Saved saved;
  in.get(saved.pipeline_state);
  in.get(saved.host_state);
  in.expectEnd();
  for (const auto& [file, length] : lengths) {
    std::error_code error;
    if (length < 0)
      fs::remove(file, error);
    else if (fs::exists(file, error) && std::int64_t(fs::file_size(file, error)) > length)
      fs::resize_file(file, std::uintmax_t(length), error);
    if (error) throw Error("cannot cut '" + file.string() + "' back to its length at the checkpoint: " + error.message());
  }
  return saved;
}

void CheckpointStore::remove() {
  waitForWrites();
  fs::remove_all(folder());
}

}  // namespace aom::pipeline
