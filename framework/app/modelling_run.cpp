#include "modelling_run.hpp"

#include <chrono>
#include <filesystem>
#include <fstream>
#include <iomanip>

#include <aom/world.hpp>

#include "aom/core/ground_truth_access.hpp"
#include "aom/core/instances.hpp"
#include "aom/core/run_log.hpp"
#include "aom/evaluation/metrics.hpp"
#include "aom/pipeline/pipeline.hpp"
#include "aom/report/report.hpp"

namespace aom::app {
namespace {

/// Host-side evaluation: the true object pose whenever the pipeline keeps a
/// frame. Nothing flows back into the pipeline.
class TruthRecorder final : public pipeline::Observer {
 public:
  explicit TruthRecorder(const GroundTruth* truth) : truth_(truth) {}
  void onFrameKept(const pipeline::FrameRecord& frame) override {
    if (truth_ != nullptr) poses_[{frame.loop, frame.index}] = truth_->objectPose();
  }
  const GroundTruth* truth() const { return truth_; }
  /// True T_W_O when the frame was taken.
  const Pose3* poseAt(int loop, int index) const {
    const auto it = poses_.find({loop, index});
    return it == poses_.end() ? nullptr : &it->second;
  }

 private:
  const GroundTruth* truth_;
  std::map<std::pair<int, int>, Pose3> poses_;
};

/// Physics and rendering: the simulated devices' own time, not the method's.
double deviceSeconds(const core::TimingTotals& timings, const core::ResolvedConfig& config) {
  double total = 0;
  for (const auto& [key, entry] : timings.entries) {
    const core::InstanceConfig* instance = config.find(key.first);
    if (instance == nullptr) continue;
    const std::string& kind = instance->plugin->kind;
    if (kind == "world" || kind == "camera" || kind == "arm") total += entry.seconds;
  }
  return total;
}

struct FrameError {
  int loop, index;
  evaluation::PoseErrors error;
};

std::vector<FrameError> frameErrors(const pipeline::Result& result, const TruthRecorder& truth) {
  std::vector<FrameError> errors;
  const Pose3* first = truth.poseAt(0, 0);
  if (first == nullptr) return errors;
  for (const auto& loop : result.loops)
    for (const auto& frame : loop.frames)
      if (const Pose3* at = truth.poseAt(frame.loop, frame.index)) {
        // T_M_j maps frame j's table-frame points into the model frame (frame 0's).
        const Pose3 truth_M_j = *first * at->inverse();
        errors.push_back({frame.loop, frame.index, evaluation::poseError(loop.T_M_L * frame.T_L, truth_M_j)});
      }
  return errors;
}

void writeMetrics(const std::string& path, const pipeline::Result& result, const TruthRecorder& truth,
                  const core::TimingTotals& timings, double wall_s, double compute_s) {
  std::ofstream out(path);
  out << std::setprecision(6) << "{\n";
  std::size_t frames = 0;
  for (const auto& loop : result.loops) frames += loop.frames.size();
  out << "  \"loops\": " << result.loops.size() << ",\n  \"frames\": " << frames << ",\n  \"complete\": "
      << (result.complete ? "true" : "false") << ",\n  \"stop_reason\": \"" << result.stop_reason << "\",\n"
      << "  \"ocplane_fraction\": " << result.ocplane_fraction << ",\n  \"model_points\": " << result.model_M.size()
      << ",\n  \"wall_s\": " << wall_s << ",\n  \"compute_s\": " << compute_s << ",\n";
  out << "  \"loop_closure\": [";
  for (std::size_t i = 0; i < result.loops.size(); ++i) {
    const auto& l = result.loops[i];
    out << (i ? ", " : "") << "{\"loop\": " << l.loop + 1 << ", \"before_deg\": " << l.closure_before_deg
        << ", \"before_mm\": " << l.closure_before_mm << ", \"after_deg\": " << l.closure_after_deg
        << ", \"after_mm\": " << l.closure_after_mm << "}";
  }
  out << "],\n";
  if (truth.truth() != nullptr && truth.poseAt(0, 0) != nullptr && !result.model_M.empty()) {
    TriangleMesh mesh = truth.truth()->objectMesh();
    for (auto& v : mesh.vertices) v = (*truth.poseAt(0, 0) * v.cast<double>()).cast<float>();
    const evaluation::SurfaceMetrics m = evaluation::compareToTruth(result.model_M, mesh);
    out << "  \"accuracy_mm\": " << m.accuracy_mean_mm << ",\n  \"accuracy_p95_mm\": " << m.accuracy_p95_mm
        << ",\n  \"chamfer_mm\": " << m.chamfer_mm << ",\n";
    for (const auto& [tau, value] : m.completeness)
      out << "  \"completeness_" << int(tau) << "mm\": " << value << ",\n  \"precision_" << int(tau)
          << "mm\": " << m.precision.at(tau) << ",\n  \"fscore_" << int(tau) << "mm\": " << m.fscore.at(tau) << ",\n";
    const auto errors = frameErrors(result, truth);
    out << "  \"frame_errors\": [";
    for (std::size_t i = 0; i < errors.size(); ++i)
      out << (i ? ", " : "") << "{\"loop\": " << errors[i].loop + 1 << ", \"frame\": " << errors[i].index
          << ", \"rotation_deg\": " << errors[i].error.rotation_deg
          << ", \"translation_mm\": " << errors[i].error.translation_mm << "}";
    out << "],\n";
  }
  out << "  \"stage_seconds\": {";
  bool first = true;
  for (const auto& [key, entry] : timings.entries) {
    out << (first ? "" : ", ") << "\"" << key.first << "." << key.second << "\": " << entry.seconds;
    first = false;
  }
  out << "}\n}\n";
}

}  // namespace

int runModelling(const core::ResolvedConfig& config, core::InstanceSet& instances, core::RunLog& log,
                 const std::string& run_directory) {
  const auto start = std::chrono::steady_clock::now();
  pipeline::Plugins plugins;
  try {
    plugins = pipeline::pluginsFrom(instances);
  } catch (const Error& error) {
    log.error(error.what());
    return 1;
  }
  const World* world = instances.get<World>("world");
  TruthRecorder truth(world != nullptr ? GroundTruthAccess::of(*world) : nullptr);
  pipeline::Pipeline modelling(plugins, pipeline::settingsFrom(config.pipeline), log, run_directory, &truth);
  const pipeline::Result result = modelling.run();
  const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const double compute_s = wall_s - deviceSeconds(instances.timings(), config);
  const std::string metrics = (std::filesystem::path(run_directory) / "metrics.json").string();
  writeMetrics(metrics, result, truth, instances.timings(), wall_s, compute_s);
  if (!result.loops.empty() && !result.model_M.empty()) {
    // The last loop's OBB is in the table frame at the end; the model in M.
    Obb obb_M = result.loops.back().obb;
    obb_M.T_W_B = result.T_W_M.inverse() * obb_M.T_W_B;
    report::writeModelViews(run_directory, result.model_M, obb_M);
  }
  report::writeReportHtml(run_directory);
  log.info(std::string(result.complete ? "complete" : "incomplete") + " model of " +
           std::to_string(result.model_M.size()) + " points after " + std::to_string(result.loops.size()) +
           " loops; wall " + std::to_string(int(wall_s)) + " s, compute " + std::to_string(int(compute_s)) +
           " s; metrics in " + metrics);
  return 0;
}

}  // namespace aom::app
