#include "modelling_run.hpp"

#include <cerrno>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <memory>
#include <sstream>

#include <nlohmann/json.hpp>

#include <aom/whole_file.hpp>
#include <aom/world.hpp>

#include "aom/core/ground_truth_access.hpp"
#include "aom/core/instances.hpp"
#include "aom/core/run_log.hpp"
#include "aom/core/watchdog.hpp"
#include "aom/evaluation/metrics.hpp"
#include "aom/pipeline/pipeline.hpp"
#include "aom/recording/recording.hpp"
#include "aom/report/report.hpp"
#include "first_frame_view.hpp"
#include "run_evaluation.hpp"

namespace aom::app {
namespace {
namespace fs = std::filesystem;

/// Host-side bookkeeping while the pipeline runs: the true object pose when
/// a frame is kept (simulated worlds only) and the estimated poses, appended
/// to truth_poses.csv and poses.csv after every loop; with --record, every
/// capture and arm action in the TUM RGB-D layout (aom/recording). Nothing
/// flows back.
class RunRecorder final : public pipeline::Observer {
 public:
  RunRecorder(const GroundTruth* truth, std::string folder) : truth_(truth), folder_(std::move(folder)) {}
  /// Keeps every frame and action in the run folder from now on.
  void startRecording(const std::string& camera_source) {
    recording_ = std::make_unique<recording::Writer>(folder_, camera_source);
    if (truth_ != nullptr) recording_->writeObject(truth_->objectName(), truth_->objectMesh());
  }
  const recording::Writer* recording() const { return recording_.get(); }
  void onFrameCaptured(const RgbdFrame& frame) override {
    if (!recording_) return;
    if (truth_ != nullptr) {
      const Pose3 T_W_O = truth_->objectPose();
      recording_->addFrame(frame, &T_W_O);
    } else {
      recording_->addFrame(frame, nullptr);
    }
  }
  void onAction(const pipeline::ActionRecord& action) override {
    if (!recording_) return;
    recording::RecordedAction recorded;
    recorded.type = action.type == pipeline::ActionRecord::Type::Push ? recording::RecordedAction::Type::Push
                                                                       : recording::RecordedAction::Type::SupportChange;
    recorded.loop = action.loop;
    recorded.attempt = action.attempt;
    recorded.push = action.push;
    recorded.support_change = action.support_change;
    recorded.result = action.result;
    recorded.call_s = action.call_s;
    recording_->addAction(recorded);
  }
  void onFrameKept(const pipeline::FrameRecord& frame) override {
    if (truth_ != nullptr) pending_truth_.push_back({frame.loop, frame.index, truth_->objectPose()});
  }
  void onLoopDone(const pipeline::LoopRecord& loop) override {
    if (recording_) {
      std::vector<recording::RecordedEstimate> estimates;
      for (const auto& c : loop.candidates) estimates.push_back({loop.loop, c.factors.task, c.factors.motion});
      recording_->addEstimates(estimates);
    }
    std::vector<FramePose> estimated;
    for (const auto& frame : loop.frames) estimated.push_back({frame.loop, frame.index, loop.T_M_L * frame.T_L});
    appendPoses((fs::path(folder_) / "poses.csv").string(), estimated);
    if (truth_ != nullptr) appendPoses((fs::path(folder_) / "truth_poses.csv").string(), pending_truth_);
    pending_truth_.clear();
  }
  /// After the run: the truth of the frames a loop kept but never finished
  /// (a first loop stopped with fewer than 3 frames keeps them in model.ply),
  /// so the evaluation can place the model; poses.csv is created (its header)
  /// when no loop finished, and then lists no frame.
  void finish() {
    if (truth_ != nullptr && !pending_truth_.empty())
      appendPoses((fs::path(folder_) / "truth_poses.csv").string(), pending_truth_);
    pending_truth_.clear();
    appendPoses((fs::path(folder_) / "poses.csv").string(), {});
  }
  std::vector<std::string> files() const {
    std::vector<std::string> names{"poses.csv", "truth_poses.csv"};
    if (recording_)
      for (auto& name : recording::Writer::appendedFiles()) names.push_back(std::move(name));
    return names;
  }
  void save(StateWriter& out) const {
    out.put(std::uint64_t(pending_truth_.size()));
    for (const auto& p : pending_truth_) out.put(p.loop), out.put(p.frame), out.put(Eigen::Matrix4d(p.pose.matrix()));
    out.put(recording_ ? recording_->saveState() : std::string());
  }
  void restore(StateReader& in) {
    pending_truth_.resize(std::size_t(in.read<std::uint64_t>()));
    for (auto& p : pending_truth_) {
      in.get(p.loop), in.get(p.frame);
      p.pose.matrix() = in.read<Eigen::Matrix4d>();
    }
    const std::string recorder = in.read<std::string>();
    if (recording_ && !recorder.empty()) recording_->restoreState(recorder);
  }

 private:
  const GroundTruth* truth_;
  std::string folder_;
  std::vector<FramePose> pending_truth_;
  std::unique_ptr<recording::Writer> recording_;
};

/// The host's part of a checkpoint: every instance's state with the timings,
/// the recorder's pending truth, and the wall time spent before.
class HostCheckpoint final : public pipeline::HostState {
 public:
  using Clock = std::chrono::steady_clock;
  HostCheckpoint(core::InstanceSet& instances, RunRecorder& recorder, Clock::time_point start)
      : instances_(instances), recorder_(recorder), start_(start) {}
  std::string save() const override {
    const std::string states = instances_.saveStates();
    StateWriter out;
    out.reserve(states.size() + (std::size_t(1) << 16));  // the recorder's part is small
    out.put(states);
    recorder_.save(out);
    out.put(wallSeconds());
    return out.take();
  }
  void restore(const std::string& bytes) override {
    StateReader in(bytes, "the host state of the checkpoint");
    instances_.restoreStates(in.read<std::string>());
    recorder_.restore(in);
    in.get(wall_before_);
    in.expectEnd();
  }
  std::vector<std::string> appendedFiles() const override { return recorder_.files(); }
  /// Wall time of the run, over every process that worked on it.
  double wallSeconds() const { return wall_before_ + std::chrono::duration<double>(Clock::now() - start_).count(); }

 private:
  core::InstanceSet& instances_;
  RunRecorder& recorder_;
  Clock::time_point start_;
  double wall_before_ = 0.0;
};

/// Physics and rendering: the simulated devices' own time, not the method's.
double deviceSeconds(const core::TimingTotals& timings, const core::ResolvedConfig& config) {
  double total = 0;
  for (const auto& [key, entry] : timings.entries) {
    const core::InstanceConfig* instance = config.find(key.first);
    if (instance == nullptr) continue;
    const std::string& kind = instance->plugin->kind;
    // An arm's motion estimates are the planner's questions, computed, not the device moving.
    const bool estimate = key.second.rfind("estimate_", 0) == 0;
    if ((kind == "world" || kind == "camera" || kind == "arm") && !estimate) total += entry.seconds;
  }
  return total;
}

nlohmann::json runMetrics(const pipeline::Result& result, const core::TimingTotals& timings, double wall_s,
                          double compute_s) {
  nlohmann::json m;
  std::size_t frames = 0;
  for (const auto& loop : result.loops) frames += loop.frames.size();
  m["loops"] = result.loops.size();
  m["frames"] = frames;
  m["complete"] = result.complete;
  m["stop_reason"] = result.stop_reason;
  m["ocplane_fraction"] = result.ocplane_fraction;
  m["model_points"] = result.model_M.size();
  m["wall_s"] = wall_s;
  m["compute_s"] = compute_s;
  for (const auto& l : result.loops)
    m["loop_closure"].push_back({{"loop", l.loop + 1},
                                 {"before_deg", l.closure_before_deg},
                                 {"before_mm", l.closure_before_mm},
                                 {"after_deg", l.closure_after_deg},
                                 {"after_mm", l.closure_after_mm}});
  for (const auto& [key, entry] : timings.entries) m["stage_seconds"][key.first + "." + key.second] = entry.seconds;
  for (const auto& [phase, seconds] : result.framework_seconds) m["framework_seconds"][phase] = seconds;
  return m;
}

/// metrics.json; throws Error naming the file when it cannot be written whole (a full disk).
void writeMetrics(const std::string& path, const nlohmann::json& metrics) {
  std::ostringstream out;
  out << std::setw(2) << metrics << "\n";
  writeFileWhole(path, {out.str()});
}

/// obb_model.json: the last loop's OBB in the model frame (model.ply's), which
/// the report's viewer draws; obb.json keeps it in the table frame.
void writeModelObb(const std::string& path, const Obb& obb_M) {
  std::ostringstream out;
  const Eigen::Matrix4d T = obb_M.T_W_B.matrix();
  out << "{\n  \"frame\": \"model frame (model.ply)\",\n  \"extents_m\": [" << obb_M.extents.x() << ", "
      << obb_M.extents.y() << ", " << obb_M.extents.z() << "],\n  \"T_M_B\": [";
  for (int r = 0; r < 4; ++r)
    out << (r ? ", " : "") << "[" << T(r, 0) << ", " << T(r, 1) << ", " << T(r, 2) << ", " << T(r, 3) << "]";
  out << "]\n}\n";
  writeFileWhole(path, {out.str()});
}

/// What the watchdog's handler needs to write the run's end (core::Watchdog).
struct OverrunStop {
  const core::ResolvedConfig& config;
  core::InstanceSet& instances;
  core::RunLog& log;
  const std::string& run_directory;
  pipeline::Pipeline& modelling;
  const HostCheckpoint& host;
};

/// On the watchdog's thread, the run's thread blocked for good in the call
/// that overran: the stop reason, the partial model, metrics.json and the
/// report; then the watchdog ends the process (Watchdog::kExitCode). No
/// plugin is called (not even to evaluate against the truth): any call blocks now.
void writeOverrunStop(const OverrunStop& stop, const core::CallOverrun& overrun) {
  const std::string reason = overrun.describe() + "; resume with `aom run --resume " + stop.run_directory +
                             "`, which repeats the step from the last checkpoint";
  stop.log.error(reason);
  if (!overrun.on_run_thread) {
    stop.log.error("the call was not made by the run's thread, whose state is not written; the last checkpoint stays");
    return;
  }
  const pipeline::Result result = stop.modelling.stopAfterOverrun(reason);
  const double wall_s = stop.host.wallSeconds();
  const double compute_s = wall_s - deviceSeconds(stop.instances.timings(), stop.config);
  nlohmann::json metrics = runMetrics(result, stop.instances.timings(), wall_s, compute_s);
  metrics["plugin_timeout"] = {{"instance", overrun.instance}, {"plugin", overrun.plugin}, {"kind", overrun.kind},
                               {"call", overrun.operation},    {"limit_s", overrun.limit_s}};
  try {
    writeMetrics((fs::path(stop.run_directory) / "metrics.json").string(), metrics);
    report::writeReportHtml(stop.run_directory);
  } catch (const std::exception& error) {
    stop.log.error(error.what());
  }
  stop.log.error("stopped: " + result.stop_reason + "; exit status " + std::to_string(core::Watchdog::kExitCode));
}

}  // namespace

int runModelling(const core::ResolvedConfig& config, core::InstanceSet& instances, core::RunLog& log,
                 const std::string& run_directory, const ModellingOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  pipeline::Plugins plugins;
  try {
    plugins = pipeline::pluginsFrom(instances);
  } catch (const Error& error) {
    log.error(error.what());
    return 1;
  }
  const World* world = instances.get<World>("world");
  const GroundTruth* truth = world != nullptr ? GroundTruthAccess::of(*world) : nullptr;
  RunRecorder recorder(truth, run_directory);
  // A resumed run keeps recording when it was recording (its folder has the lists).
  const bool record = options.record || (options.resume && fs::exists(fs::path(run_directory) / "rgb.txt"));
  if (record) {
    const core::InstanceConfig* camera = config.find("camera");
    try {
      recorder.startRecording(camera != nullptr ? "aom run --record, camera '" + camera->id + "' (plugin " +
                                                      camera->plugin->name + ")"
                                                : "aom run --record");
    } catch (const Error& error) {
      log.error(std::string("cannot record: ") + error.what());
      return 1;
    }
    log.info("recording every capture and arm action into " + run_directory +
             " (TUM RGB-D layout: rgb/, depth/, rgb.txt, depth.txt, associations.txt, camera.yaml, actions.jsonl" +
             (truth != nullptr ? ", groundtruth.txt, object_mesh.ply)" : ")"));
  }
  HostCheckpoint host(instances, recorder, start);
  pipeline::CheckpointOptions checkpoints;
  checkpoints.enabled = true;
  checkpoints.resume = options.resume;
  checkpoints.host = &host;
  checkpoints.halt_after_steps = options.halt_after_steps;
  FirstFrameView first_frame(log, run_directory, config);  // table.yaml and segmentation.png
  ObserverPair observers(recorder, first_frame);
  pipeline::Pipeline modelling(plugins, pipeline::settingsFrom(config.pipeline), log, run_directory, &observers,
                               checkpoints);
  instances.watchdog().arm([stop = OverrunStop{config, instances, log, run_directory, modelling, host}](
                               const core::CallOverrun& overrun) { writeOverrunStop(stop, overrun); });
  pipeline::Result result;
  try {
    result = modelling.run();
  } catch (const Error& error) {  // resume without a usable checkpoint
    log.error(error.what());
    return 1;
  }
  recorder.finish();
  if (const recording::Writer* written = recorder.recording()) {
    log.info("recorded " + std::to_string(written->frames()) + " frames into " + run_directory);
    if (written->depthsOutOfRange() > 0)
      log.warn("recording: " + std::to_string(written->depthsOutOfRange()) +
               " depth values beyond 13.1 m (the 16-bit TUM range at factor 5000) were stored as no return");
  }
  const double wall_s = host.wallSeconds();
  const double compute_s = wall_s - deviceSeconds(instances.timings(), config);
  nlohmann::json metrics = runMetrics(result, instances.timings(), wall_s, compute_s);
  if (truth != nullptr) {
    try {
      metrics.update(evaluateAgainstTruth(run_directory, truth->objectMesh()));
    } catch (const Error& error) {  // e.g. a run that stopped before its first loop ended has no poses
      metrics["evaluation_error"] = error.what();
      log.warn(std::string("no evaluation against the truth: ") + error.what());
    }
  }
  try {
    writeMetrics((fs::path(run_directory) / "metrics.json").string(), metrics);
  } catch (const Error& error) {
    log.error(error.what());
    return 1;
  }
  if (!result.loops.empty() && !result.model_M.empty()) {
    // The last loop's OBB is in the table frame at the end; the model in M.
    Obb obb_M = result.loops.back().obb;
    obb_M.T_W_B = result.T_W_M.inverse() * obb_M.T_W_B;
    report::writeModelViews(run_directory, result.model_M, obb_M);
    writeModelObb((fs::path(run_directory) / "obb_model.json").string(), obb_M);
  }
  report::writeReportHtml(run_directory);
  std::string summary = std::string(result.complete ? "complete" : "incomplete") + " model of " +
                        std::to_string(result.model_M.size()) + " points after " + std::to_string(result.loops.size()) +
                        " loops; wall " + std::to_string(int(wall_s)) + " s, compute " + std::to_string(int(compute_s)) + " s";
  if (metrics.contains("completeness_3mm"))
    summary += "; completeness " + std::to_string(metrics["completeness_3mm"].get<double>()) + " and F-score " +
               std::to_string(metrics["fscore_3mm"].get<double>()) + " at 3 mm, accuracy " +
               std::to_string(metrics["accuracy_mm"].get<double>()) + " mm";
  log.info(summary + "; report: " + (fs::path(run_directory) / "report.html").string());
  modelling.discardCheckpoint();
  return 0;
}

}  // namespace aom::app
