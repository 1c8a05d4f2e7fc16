// Closing a loop (the loop optimiser, closure errors) and its registration quality figures, computed in the background. See pipeline_impl.hpp.
#include "pipeline_impl.hpp"

namespace aom::pipeline {

Eigen::Vector3d Pipeline::Impl::meanPoint(const PointCloud& cloud) {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  std::size_t n = 0;
  for (const auto& p : cloud.xyz)
    if (p.allFinite()) sum += p.cast<double>(), ++n;
  return n == 0 ? sum : Eigen::Vector3d(sum / double(n));
}

void Pipeline::Impl::closeLoop(LoopRecord& record) {
  std::vector<PointCloud> clouds;
  for (const auto& f : record.frames) clouds.push_back(f.object_W);
  LoopGraph graph;
  for (const auto& f : record.frames) graph.initial_poses.push_back(f.T_L_odometry);
  graph.edges = edges_;
  const int n = int(clouds.size());
  const auto addEdge = [&](int from, int to) {
    const Pose3 guess = graph.initial_poses[std::size_t(from)].inverse() * graph.initial_poses[std::size_t(to)];
    const RegistrationResult r = p_.registration->align(clouds[std::size_t(to)], clouds[std::size_t(from)], guess);
    if (!r.converged || r.fitness < s_.min_step_fitness) return false;
    graph.edges.push_back({from, to, r.T_target_source, r.information, r.correspondences});
    return true;
  };
  const bool closed = addEdge(n - 1, 0);
  if (!closed) log_.warn("loop " + std::to_string(record.loop + 1) + ": the closure edge did not register; optimising without it");
  for (int i = 0; i + 2 < n; i += s_.non_neighbour_stride) addEdge(i, i + 2);
  record.solution = p_.loop_optimizer->optimize(clouds, graph);
  for (std::size_t i = 0; i < record.frames.size(); ++i) record.frames[i].T_L = record.solution.poses[i];
  if (s_.planar_motion)
    for (auto& f : record.frames) f.T_L = perception::planarMotion(f.T_L, meanPoint(f.object_W));
  if (closed) closureErrors(record, graph);
  log_.info("loop " + std::to_string(record.loop + 1) + " closed: " + std::to_string(n) + " frames, " +
            std::to_string(record.pushes) + " pushes, turned " + fixed(std::abs(record.turned_deg), 1) +
            " deg; closure error " + fixed(record.closure_before_deg, 2) + " deg / " +
            fixed(record.closure_before_mm, 1) + " mm -> " + fixed(record.closure_after_deg, 2) + " deg / " +
            fixed(record.closure_after_mm, 1) + " mm");
}

void Pipeline::Impl::closureErrors(LoopRecord& record, const LoopGraph& graph) {
  const LoopEdge* closure = nullptr;
  for (const auto& edge : graph.edges)
    if (edge.from == int(record.frames.size()) - 1 && edge.to == 0) closure = &edge;
  const auto error = [&](const Pose3& first, const Pose3& last, double& deg, double& mm) {
    const Pose3 gap = closure->T_from_to.inverse() * (last.inverse() * first);
    deg = Eigen::AngleAxisd(gap.linear()).angle() / kDeg;
    mm = gap.translation().norm() * 1e3;
  };
  error(record.frames.front().T_L_odometry, record.frames.back().T_L_odometry, record.closure_before_deg,
        record.closure_before_mm);
  error(record.frames.front().T_L, record.frames.back().T_L, record.closure_after_deg, record.closure_after_mm);
}

/// Fig. 6 is an output only: its K = 100 searches run on a second thread
/// while the next loop turns (its physics leaves a core free) or the model
/// is meshed (one core). The rows are appended on this thread once they are
/// ready: at a checkpoint, at the next loop's end (when its own figures
/// start) or at the end of the run; a checkpoint taken
/// before that counts the loops written, and a resumed run computes the
/// rest again (resumeQuality).
void Pipeline::Impl::startQuality(const LoopRecord& record) {
  finishQuality(true);
  const PhaseTimer timer(phases_, "quality");
  std::vector<PointCloud> before, after;
  for (const auto& f : record.frames) {
    before.push_back(perception::transformed(f.object_W, f.T_L_odometry));
    after.push_back(perception::transformed(f.object_W, f.T_L));
  }
  quality_loop_ = record.loop;
  // One thread: the physics and the mesher each leave one core free; more
  // would only take time from the loop's own work.
  quality_ = std::async(std::launch::async, [before = std::move(before), after = std::move(after)] {
    return Outputs::registrationQuality(before, after, 1);
  });
}

/// Appends the pending figures when they are ready, or, with `wait`, once
/// they are. A failure to write them costs the figures, not the run.
void Pipeline::Impl::finishQuality(bool wait) {
  if (!quality_.valid()) return;
  if (!wait && quality_.wait_for(std::chrono::seconds(0)) != std::future_status::ready) return;
  const PhaseTimer timer(phases_, "quality");
  try {
    outputs_.writeRegistrationQuality(quality_loop_, quality_.get());
  } catch (const Error& error) {
    log_.warn(std::string("registration_quality.csv and its histograms were not written: ") + error.what());
  }
  ++quality_loops_written_;
}

/// The closed loops whose figures the checkpoint did not have yet.
void Pipeline::Impl::resumeQuality() {
  for (std::size_t l = std::size_t(quality_loops_written_); l < loops_.size(); ++l) {
    log_.info("loop " + std::to_string(l + 1) + ": computing the registration quality figures again (they were "
              "still being computed at the checkpoint)");
    startQuality(loops_[l]);
    finishQuality(true);
  }
}

}  // namespace aom::pipeline
