#pragma once
// Checkpoints for `aom run --resume`. After every step the pipeline writes
// its whole state, and the host's (the plugin instances', the observer's), to
// RUN/checkpoint/state.bin; each kept frame's points go once into their own
// file beside it, so a step costs one small write, not the whole run again.
// Files the run appends to are cut back to their length at the checkpoint, so
// a run killed between an append and the next checkpoint does not repeat rows.
// Every file starts with a header (magic, format, a hash of the folder's
// config.yaml) and ends in the CRC-32 of its bytes: a file cut short, damaged,
// of another version or from another run is refused by name, never resumed from.
#include <cstdint>
#include <array>
#include <future>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace aom {
struct PointCloud;
}

namespace aom::pipeline {

struct FrameRecord;

/// What the host keeps besides the pipeline: plugin states, observers.
class HostState {
 public:
  virtual ~HostState() = default;
  virtual std::string save() const = 0;
  virtual void restore(const std::string& bytes) = 0;
  /// Run-folder files the host appends to (names relative to the folder).
  virtual std::vector<std::string> appendedFiles() const { return {}; }
};

class CheckpointStore {
 public:
  explicit CheckpointStore(std::string run_directory);
  ~CheckpointStore();
  CheckpointStore(const CheckpointStore&) = delete;
  CheckpointStore& operator=(const CheckpointStore&) = delete;

  bool exists() const;
  std::string folder() const;

  /// The points of a kept frame, written once when it is kept.
  void writeFramePoints(const FrameRecord& frame) const;
  void readFramePoints(FrameRecord& frame) const;

  /// The fused model after `merges` loop merges: it changes once a loop, so
  /// it is written then, not with every step's state.
  void writeModel(int merges, const PointCloud& model_M) const;
  void readModel(int merges, PointCloud& model_M) const;
  /// Once a state that refers to version `merges` is written.
  void removeModelsBefore(int merges) const;

  /// Replaces state.bin atomically (write, then rename) with the pipeline's
  /// and the host's state and the length every appended file has now; then
  /// removes the model files older than `model_in_use` (0: none), which the
  /// state no longer refers to. The bytes are encoded before this returns;
  /// the file is written in the background, while the run goes on (a step's
  /// megabytes would otherwise be written on the run's critical path). Writes
  /// stay in order: each waits for the one before, and so do readState and
  /// remove. A failed write is thrown by the next call, or by waitForWrites.
  /// The two states are moved in and written as they are, not concatenated.
  void writeState(std::string pipeline_state, std::string host_state, const std::vector<std::string>& appended_files,
                  int model_in_use = 0);
  /// Blocks until the last state is on disk; throws Error if writing it failed.
  void waitForWrites();

  struct Saved {
    std::string pipeline_state;
    std::string host_state;
  };
  /// Reads state.bin and cuts the appended files back to their saved length.
  /// Throws Error naming the file when there is no usable checkpoint.
  Saved readState();

  /// After a finished run: the checkpoint is no longer needed.
  void remove();

 private:
  std::string path(const std::string& name) const;
  /// Which run the files belong to (a hash of the folder's config.yaml), and
  /// the header every file starts with: magic, format, run.
  std::uint64_t run() const;
  std::string header() const;
  std::string run_directory_;
  mutable std::optional<std::uint64_t> run_;
  /// The pieces of the state being written, in file order (read by the writer only).
  std::array<std::string, 4> writing_;
  std::future<void> pending_;  ///< the state being written in the background
};

}  // namespace aom::pipeline
