#pragma once
// Checkpoints for `aom run --resume`. After every step the pipeline writes
// its whole state, and the host's (the plugin instances', the observer's), to
// RUN/checkpoint/state.bin; each kept frame's points go once into their own
// file beside it, so a step costs one small write, not the whole run again.
// Files the run appends to are cut back to their length at the checkpoint, so
// a run killed between an append and the next checkpoint does not repeat rows.
#include <cstdint>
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
  /// and the host's state and the current length of every appended file.
  void writeState(const std::string& pipeline_state, const std::string& host_state,
                  const std::vector<std::string>& appended_files) const;

  struct Saved {
    std::string pipeline_state;
    std::string host_state;
  };
  /// Reads state.bin and cuts the appended files back to their saved length.
  /// Throws Error naming the file when there is no usable checkpoint.
  Saved readState() const;

  /// After a finished run: the checkpoint is no longer needed.
  void remove() const;

 private:
  std::string path(const std::string& name) const;
  std::string run_directory_;
};

}  // namespace aom::pipeline
