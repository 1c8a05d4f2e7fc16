#pragma once
// Binary encoding of the pipeline's records for checkpoints (checkpoint.hpp).
// Every write has its read in the same order; a format change bumps
// kCheckpointFormat so that an old checkpoint is refused by name.
#include <aom/state.hpp>
#include <aom/types.hpp>

#include "aom/pipeline/pipeline.hpp"

namespace aom::pipeline::codec {

constexpr std::uint32_t kCheckpointFormat = 5;  // 2: LoopRecord::inter_loop_levelled_mm; 3: quality loops written; 4: the stance start of the loop in progress; 5: run hash and CRC-32 in every file

void put(StateWriter& out, const Pose3& pose);
void get(StateReader& in, Pose3& pose);
void put(StateWriter& out, const PointCloud& cloud);
void get(StateReader& in, PointCloud& cloud);
void put(StateWriter& out, const RgbdFrame& frame);
void get(StateReader& in, RgbdFrame& frame);
void put(StateWriter& out, const Segmentation& segmentation);
void get(StateReader& in, Segmentation& segmentation);
void put(StateWriter& out, const PushHistory& history);
void get(StateReader& in, PushHistory& history);
void put(StateWriter& out, const LoopEdge& edge);
void get(StateReader& in, LoopEdge& edge);
void put(StateWriter& out, const PushAction& action);
void get(StateReader& in, PushAction& action);
void put(StateWriter& out, const planning::CandidateEvaluation& candidate);
void get(StateReader& in, planning::CandidateEvaluation& candidate);
void put(StateWriter& out, const LoopSolution& solution);
void get(StateReader& in, LoopSolution& solution);
/// A frame's header only (poses, fitness); its points go to their own file.
void put(StateWriter& out, const FrameRecord& frame);
void get(StateReader& in, FrameRecord& frame);
void putPoints(StateWriter& out, const FrameRecord& frame);
void getPoints(StateReader& in, FrameRecord& frame);
/// A loop with its frames' headers.
void put(StateWriter& out, const LoopRecord& loop);
void get(StateReader& in, LoopRecord& loop);

template <class T>
void putAll(StateWriter& out, const std::vector<T>& items) {
  out.put(std::uint64_t(items.size()));
  for (const T& item : items) put(out, item);
}
template <class T>
void getAll(StateReader& in, std::vector<T>& items) {
  const auto count = in.read<std::uint64_t>();
  if (count > in.remaining()) in.corrupt();  // every item takes at least one byte
  items.resize(std::size_t(count));
  for (T& item : items) get(in, item);
}

}  // namespace aom::pipeline::codec
