// The checkpoint reader (aom run --resume): CheckpointStore and the codec of
// the pipeline's records (state_codec.hpp). Every checkpoint file starts with
// magic, format and the hash of the folder's config.yaml and ends in a CRC-32,
// so random bytes would stop at the checksum: the target wraps the input in
// a valid header and the CRC of the mutated body, so that the decoding behind
// them is what gets fuzzed. The first byte chooses:
//   0 state.bin body (appended-file lengths, pipeline and host state), then the
//     pipeline state decoded field by field as Pipeline::restoreCheckpoint does
//   1 a frame file body (checkpoint/frame_1_0.bin, CheckpointStore::readFramePoints)
//   2 a model file body (checkpoint/model_1.bin, CheckpointStore::readModel)
//   3 the pipeline state alone (no file), decoded as in 0
//   4 state.bin exactly as given (no header or CRC added: the checks themselves)
#include <zlib.h>

#include <aom/errors.hpp>
#include <aom/state.hpp>

#include <filesystem>
#include <optional>

#include "aom/pipeline/checkpoint.hpp"
#include "fuzz_support.hpp"
#include "state_codec.hpp"

namespace {
namespace fs = std::filesystem;
using namespace aom;
using namespace aom::pipeline;

const char* const kConfig = "seed: 1\n";

std::string header() {
  std::uint64_t hash = 1469598103934665603ull;  // FNV-1a, as checkpoint.cpp's configHash
  for (const char* c = kConfig; *c != 0; ++c) hash = (hash ^ static_cast<unsigned char>(*c)) * 1099511628211ull;
  StateWriter out;
  out.put(std::string("AOM_CHECKPOINT"));
  out.put(codec::kCheckpointFormat);
  out.put(hash);
  return out.take();
}

std::string sealed(std::string_view body) {
  std::string bytes = header();
  bytes.append(body);
  const uLong crc = crc32_z(crc32_z(0L, Z_NULL, 0), reinterpret_cast<const Bytef*>(bytes.data()), bytes.size());
  for (int i = 0; i < 4; ++i) bytes.push_back(char((crc >> (8 * i)) & 0xff));
  return bytes;
}

/// The pipeline state's fields in the checkpoint's order: Pipeline::Impl::runState
/// (run_state.cpp), with the loop in progress as its codec::fields (pipeline_impl.hpp).
void decodePipelineState(const std::string& bytes) {
  StateReader in(bytes, "the pipeline");
  codec::Loading archive(in);
  int loop = 0, quality_loops = 0, merges = 0;
  bool stopped = false, complete = false;
  std::string stop_reason;
  double ocplane = 0.0;
  Pose3 prior, T_W_M;
  std::vector<LoopRecord> loops;
  std::vector<LoopEdge> edges;
  archive(loop, prior, stopped, complete, stop_reason, ocplane, T_W_M);
  archive(loops, edges, quality_loops, merges);
  if (in.read<bool>()) {
    LoopRecord record;
    RgbdFrame kept, latest;
    Segmentation kept_segmentation, latest_segmentation;
    PushHistory history;
    bool latest_is_kept = false;
    int failed = 0, stance_start = 0;
    archive(record, kept, kept_segmentation, latest_is_kept);
    if (!latest_is_kept) archive(latest, latest_segmentation);
    archive(history, failed, stance_start);
  }
  in.expectEnd();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  const std::string_view body(reinterpret_cast<const char*>(data) + 1, size - 1);
  const fs::path run = fuzz::scratch("checkpoint") / "run";
  static const bool prepared = [&] {
    fs::create_directories(run / "checkpoint");
    fuzz::write(run / "config.yaml", kConfig);
    return true;
  }();
  (void)prepared;
  fuzz::write(run / "config.yaml", kConfig);  // a state may name it as an appended file and cut it
  try {
    CheckpointStore store(run.string());
    const fs::path folder = run / "checkpoint";
    switch (data[0] % 5) {
      case 0:
        fuzz::write(folder / "state.bin", sealed(body));
        decodePipelineState(store.readState().pipeline_state);
        break;
      case 1: {
        fuzz::write(folder / "frame_1_0.bin", sealed(body));
        FrameRecord frame;
        frame.loop = 0, frame.index = 0;
        store.readFramePoints(frame);
        break;
      }
      case 2: {
        fuzz::write(folder / "model_1.bin", sealed(body));
        PointCloud model;
        store.readModel(1, model);
        break;
      }
      case 3: decodePipelineState(std::string(body)); break;
      case 4:
        fuzz::write(folder / "state.bin", body);
        (void)store.readState();
        break;
    }
  } catch (const Error&) {
  }
  return 0;
}
