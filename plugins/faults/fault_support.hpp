#pragma once
// What faulty_camera and faulty_arm share: seeded draws that depend only on
// (seed, call, fault), so that a decision never depends on the ones before it
// and a resumed run draws what the original would have; and the run folder's
// faults.jsonl, where every injected fault is written for evaluation (never
// told to the pipeline).
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <aom/context.hpp>

namespace aom::faults {

inline std::uint64_t splitmix64(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

/// A uniform number in [0, 1) for draw `k` of fault `fault` at call `call`.
inline double draw(std::uint64_t seed, std::uint64_t call, std::uint64_t fault, std::uint64_t k = 0) {
  const std::uint64_t h = splitmix64(seed ^ splitmix64((call << 16) ^ (fault << 8) ^ k));
  return double(h >> 11) * 0x1.0p-53;
}

/// A small generator (splitmix64 stream) for faults that need many draws.
class Stream {
 public:
  explicit Stream(std::uint64_t seed) : state_(seed) {}
  std::uint64_t next() { return splitmix64(state_++); }
  double uniform() { return double(next() >> 11) * 0x1.0p-53; }

 private:
  std::uint64_t state_;
};

/// The run folder's faults.jsonl: one JSON object a line per injected fault.
/// Append-only across processes: a resumed run writes again the faults of the
/// steps after its last checkpoint (each line names its call).
class FaultLog {
 public:
  void open(const Context& context, std::string plugin) {
    plugin_ = std::move(plugin);
    instance_ = context.instanceId();
    if (!context.runDirectory().empty())
      path_ = (std::filesystem::path(context.runDirectory()) / "faults.jsonl").string();
  }
  /// Writes one line and flushes it (a kill may follow).
  void write(std::uint64_t call, const std::string& fault, const std::string& detail_json = "") const {
    if (path_.empty()) return;
    std::ofstream out(path_, std::ios::app);
    out << "{\"instance\":\"" << instance_ << "\",\"plugin\":\"" << plugin_ << "\",\"call\":" << call
        << ",\"fault\":\"" << fault << "\"";
    if (!detail_json.empty()) out << "," << detail_json;
    out << "}\n";
    out.flush();
  }
  /// Whether an earlier process of this run folder already wrote `fault` for
  /// this instance (the once-per-run faults: kill, hang).
  bool alreadyHappened(const std::string& fault) const {
    if (path_.empty()) return false;
    std::ifstream in(path_);
    const std::string who = "\"instance\":\"" + instance_ + "\"", what = "\"fault\":\"" + fault + "\"";
    for (std::string line; std::getline(in, line);)
      if (line.find(who) != std::string::npos && line.find(what) != std::string::npos) return true;
    return false;
  }

 private:
  std::string plugin_, instance_, path_;
};

/// A number as JSON, with enough digits to tell runs apart.
inline std::string number(double value) {
  std::ostringstream text;
  text.precision(6);
  text << value;
  return text.str();
}

}  // namespace aom::faults
