#include "aom/pipeline/outputs.hpp"

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>

#include <aom/errors.hpp>

#include "aom/evaluation/metrics.hpp"
#include "aom/perception/quality.hpp"
#include "aom/pipeline/pipeline.hpp"

namespace aom::pipeline {
namespace {

bool hasContent(const std::string& path) {
  std::error_code error;
  return std::filesystem::file_size(path, error) > 0 && !error;
}

std::ofstream openFor(const std::string& path, bool append) {
  std::ofstream out(path, append ? std::ios::app : std::ios::trunc);
  if (!out) throw Error("cannot write '" + path + "'; check that the run folder exists and is writable");
  return out;
}

/// A full disk shows only when the bytes leave the stream's buffer: flush and say so by name.
void finish(std::ofstream& out, const std::string& path) {
  out.flush();
  if (!out) throw Error("writing '" + path + "' failed: " + std::strerror(errno) + "; free space on the run folder's disk");
}

/// Every `stride`-th point of every cloud: the quality figures cost K = 100
/// neighbours per point, so a loop's ~500 k points are thinned first.
PointCloud merged(const std::vector<PointCloud>& clouds, std::size_t stride) {
  PointCloud all;
  for (std::size_t i = 0; i < clouds.size(); ++i)
    for (std::size_t k = i % stride; k < clouds[i].size(); k += stride) all.xyz.push_back(clouds[i].xyz[k]);
  return all;
}

/// A CSV field: quoted when it holds a comma, quote or line break.
std::string csvField(const std::string& text) {
  if (text.find_first_of(",\"\n") == std::string::npos) return text;
  std::string quoted = "\"";
  for (const char c : text) quoted += c == '"' ? std::string("\"\"") : std::string(1, c == '\n' ? ' ' : c);
  return quoted + "\"";
}

std::vector<double> counted(const std::vector<int>& counts) { return {counts.begin(), counts.end()}; }

}  // namespace

Outputs::Outputs(std::string run_directory) : directory_(std::move(run_directory)) {}

std::vector<std::string> Outputs::appendedFiles() {
  return {"loops.csv", "tasks.csv", "registration_quality.csv", "verdicts.csv", "steps.csv"};
}

std::string Outputs::path(const std::string& name) const { return (std::filesystem::path(directory_) / name).string(); }

void Outputs::writeModel(const PointCloud& model_M) const { evaluation::writePly(path("model.ply"), model_M); }

void Outputs::writeMesh(const TriangleMesh& mesh) const { evaluation::writePly(path("mesh.ply"), mesh); }

void Outputs::writeModelLoops(const std::vector<std::uint8_t>& loop_of_point, double radius_m) const {
  const std::string file = path("model_loops.ply");
  std::ofstream out(file, std::ios::binary | std::ios::trunc);
  out << "ply\nformat binary_little_endian 1.0\ncomment aom: for each model.ply point (same order), the loop (1, 2, ...) "
         "whose frames first saw it: the first with a point within "
      << radius_m * 1e3 << " mm of it; 0: none\nelement vertex " << loop_of_point.size()
      << "\nproperty uchar loop\nend_header\n";
  out.write(reinterpret_cast<const char*>(loop_of_point.data()), std::streamsize(loop_of_point.size()));
  if (!out) throw Error("cannot write '" + file + "'; check that the run folder exists and is writable");
}

void Outputs::writeObb(const Obb& obb) const {
  std::ofstream out = openFor(path("obb.json"), false);
  const Eigen::Matrix4d T = obb.T_W_B.matrix();
  out << "{\n  \"frame\": \"table frame at the end of the run\",\n  \"extents_m\": [" << obb.extents.x() << ", "
      << obb.extents.y() << ", " << obb.extents.z() << "],\n  \"T_W_B\": [";
  for (int r = 0; r < 4; ++r)
    out << (r ? ", " : "") << "[" << T(r, 0) << ", " << T(r, 1) << ", " << T(r, 2) << ", " << T(r, 3) << "]";
  out << "]\n}\n";
  finish(out, path("obb.json"));
}

void Outputs::writeLoopRow(const LoopRecord& r) const {
  const bool header = !hasContent(path("loops.csv"));
  std::ofstream out = openFor(path("loops.csv"), true);
  if (header)
    out << "loop,frames,pushes,turned_deg,obb_x_mm,obb_y_mm,obb_z_mm,map_x,map_y,map_z,empty,occupied,occluded,ocplane,"
           "unlabeled,closure_before_deg,closure_after_deg,inter_loop_fitness,chosen_task,theta,support_change\n";
  out << r.loop + 1 << ',' << r.frames.size() << ',' << r.pushes << ',' << std::abs(r.turned_deg) << ','
      << r.obb.extents.x() * 1e3 << ',' << r.obb.extents.y() * 1e3 << ',' << r.obb.extents.z() * 1e3 << ','
      << r.map_dims.x() << ',' << r.map_dims.y() << ',' << r.map_dims.z() << ',' << r.counts.empty << ','
      << r.counts.occupied << ',' << r.counts.occluded << ',' << r.counts.ocplane << ',' << r.counts.unlabeled << ','
      << r.closure_before_deg << ',' << r.closure_after_deg << ',' << r.inter_loop_fitness << ','
      << (r.chosen_task.empty() ? "-" : r.chosen_task) << ',' << r.chosen_theta << ','
      << csvField(r.support_change.empty() ? "-" : r.support_change) << '\n';
  finish(out, path("loops.csv"));
}

void Outputs::writeTasks(int loop, const std::vector<planning::CandidateEvaluation>& candidates) const {
  const bool header = !hasContent(path("tasks.csv"));
  std::ofstream out = openFor(path("tasks.csv"), true);
  if (header) planning::writeTasksCsvHeader(out);
  planning::writeTasksCsvRows(out, loop + 1, candidates);
  finish(out, path("tasks.csv"));
}

void Outputs::writeVerdict(const ActionVerdict& v) const {
  const bool header = !hasContent(path("verdicts.csv"));
  std::ofstream out = openFor(path("verdicts.csv"), true);
  if (header) out << "loop,action,verdict,fitness,tilt_deg,height_change_mm,yaw_deg,arm,note\n";
  out << v.loop + 1 << ',' << csvField(v.action) << ',' << csvField(v.verdict) << ',' << v.fitness << ',' << v.tilt_deg
      << ',' << v.height_change_mm << ',' << v.yaw_deg << ',' << csvField(v.arm) << ',' << csvField(v.note) << '\n';
  finish(out, path("verdicts.csv"));
}

void Outputs::writeStep(const StepRecord& s) const {
  const bool header = !hasContent(path("steps.csv"));
  std::ofstream out = openFor(path("steps.csv"), true);
  if (header) out << "loop,push,verdict,kept,fitness,rmse_mm,keypoint_inliers,identity_guess\n";
  out << s.loop + 1 << ',' << s.push << ',' << csvField(s.verdict) << ',' << s.kept << ',' << s.fitness << ','
      << s.rmse_m * 1e3 << ',' << s.keypoint_inliers << ',' << s.identity_guess << '\n';
  finish(out, path("steps.csv"));
}

Outputs::RegistrationQuality Outputs::registrationQuality(const std::vector<PointCloud>& before,
                                                          const std::vector<PointCloud>& after, std::size_t threads) {
  // Neighbours among every 8th point, asked for every 4th of those: the same
  // histograms' shape for a quarter of the searches (without the query
  // stride they are a large share of the default run's compute).
  return {perception::computeQuality(merged(before, 8), 100, 0.003, 4, threads),
          perception::computeQuality(merged(after, 8), 100, 0.003, 4, threads)};
}

void Outputs::writeRegistrationQuality(int loop, const RegistrationQuality& quality) const {
  const perception::QualityFigures& before_q = quality.before;
  const perception::QualityFigures& after_q = quality.after;
  const auto distance = [](const perception::QualityFigures& q) {
    return perception::histogram(q.mean_knn_distance, 0.0, 0.02, 40);
  };
  const auto neighbours = [](const perception::QualityFigures& q) {
    return perception::histogram(counted(q.neighbours_within), 0.0, 60.0, 30);
  };
  const std::string tag = "loop" + std::to_string(loop + 1);
  const bool header = !hasContent(path("registration_quality.csv"));
  std::ofstream out = openFor(path("registration_quality.csv"), true);
  if (header) out << "loop,figure,bin_start,bin_end,before,after\n";
  const auto rows = [&](const char* figure, const perception::Histogram& b, const perception::Histogram& a) {
    for (std::size_t i = 0; i < b.counts.size(); ++i)
      out << loop + 1 << ',' << figure << ',' << b.lo + double(i) * b.binWidth() << ','
          << b.lo + double(i + 1) * b.binWidth() << ',' << b.counts[i] << ',' << a.counts[i] << '\n';
  };
  rows("mean_distance_k100_m", distance(before_q), distance(after_q));
  rows("neighbours_within_3mm", neighbours(before_q), neighbours(after_q));
  perception::writeHistogramSvg(path("quality_mean_distance_" + tag + ".svg"), distance(before_q), distance(after_q),
                                "Loop " + std::to_string(loop + 1) + ": mean distance to the 100 nearest neighbours",
                                "mean distance (m)");
  perception::writeHistogramSvg(path("quality_neighbours_" + tag + ".svg"), neighbours(before_q), neighbours(after_q),
                                "Loop " + std::to_string(loop + 1) + ": neighbours within 3 mm", "neighbours");
  finish(out, path("registration_quality.csv"));
}

void Outputs::writeMap(int loop, const planning::VoxelMap& map) const {
  map.save(path("voxel_map_loop" + std::to_string(loop + 1) + ".bin"));
}

}  // namespace aom::pipeline
