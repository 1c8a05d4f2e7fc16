#include "run_evaluation.hpp"

#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <map>
#include <sstream>

#include <aom/errors.hpp>
#include <aom/world.hpp>
#include <aom/whole_file.hpp>

#include "aom/core/config.hpp"
#include "aom/core/ground_truth_access.hpp"
#include "aom/core/instances.hpp"
#include "aom/core/run_log.hpp"
#include "aom/evaluation/metrics.hpp"
#include "commands.hpp"

namespace aom::app {
namespace {
namespace fs = std::filesystem;

double median(std::vector<double> values) {
  if (values.empty()) return 0.0;
  std::sort(values.begin(), values.end());
  return values[values.size() / 2];
}

/// model_truth_distance.ply: each model.ply point's distance to the true
/// surface, in model.ply's order (the report colours the viewer's points by it).
void writePointDistances(const fs::path& path, const std::vector<float>& distance_mm) {
  std::ostringstream out;
  out << "ply\nformat binary_little_endian 1.0\ncomment aom: distance of each model.ply point to the true surface\n"
      << "element vertex " << distance_mm.size() << "\nproperty float distance_mm\nend_header\n";
  out.write(reinterpret_cast<const char*>(distance_mm.data()), std::streamsize(distance_mm.size() * sizeof(float)));
  writeFileWhole(path.string(), {out.str()});
}

}  // namespace

void appendPoses(const std::string& path, const std::vector<FramePose>& poses) {
  const bool fresh = !fs::exists(path);
  std::ofstream out(path, std::ios::app);
  if (!out) throw Error("cannot write '" + path + "'; check that the run folder is writable");
  if (fresh) out << "loop,frame,r00,r01,r02,r10,r11,r12,r20,r21,r22,tx,ty,tz\n";
  out << std::setprecision(12);
  for (const FramePose& p : poses) {
    out << p.loop + 1 << ',' << p.frame;
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) out << ',' << p.pose.linear()(r, c);
    for (int r = 0; r < 3; ++r) out << ',' << p.pose.translation()[r];
    out << '\n';
  }
}

std::vector<FramePose> readPoses(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw Error("cannot read '" + path + "'; is this a run folder of aom run?");
  std::vector<FramePose> poses;
  std::string line;
  std::getline(in, line);  // header
  for (int number = 2; std::getline(in, line); ++number) {
    std::replace(line.begin(), line.end(), ',', ' ');
    std::istringstream fields(line);
    FramePose p;
    double v[12];
    fields >> p.loop >> p.frame;
    for (double& x : v) fields >> x;
    if (!fields) throw Error(path + ":" + std::to_string(number) + ": expected loop, frame and 12 numbers");
    --p.loop;
    p.pose.linear() << v[0], v[1], v[2], v[3], v[4], v[5], v[6], v[7], v[8];
    p.pose.translation() << v[9], v[10], v[11];
    poses.push_back(p);
  }
  return poses;
}

nlohmann::json evaluateAgainstTruth(const std::string& run_folder, const TriangleMesh& mesh_O) {
  const fs::path folder(run_folder);
  nlohmann::json m;
  const std::vector<FramePose> truth = readPoses((folder / "truth_poses.csv").string());
  const std::vector<FramePose> estimated = readPoses((folder / "poses.csv").string());
  std::map<std::pair<int, int>, Pose3> true_at;
  for (const auto& t : truth) true_at[{t.loop, t.frame}] = t.pose;
  const auto first = true_at.find({0, 0});
  if (first == true_at.end()) throw Error(run_folder + "/truth_poses.csv: no row for loop 1, frame 0");
  const Pose3 T_W_O0 = first->second;  // the model frame M is the table frame at that frame

  TriangleMesh mesh_M = mesh_O;
  for (auto& v : mesh_M.vertices) v = (T_W_O0 * v.cast<double>()).cast<float>();
  const PointCloud model = evaluation::readPlyCloud((folder / "model.ply").string());
  const evaluation::SurfaceMetrics s = evaluation::compareToTruth(model, mesh_M);
  writePointDistances(folder / "model_truth_distance.ply", s.point_distance_mm);
  m["accuracy_mm"] = s.accuracy_mean_mm;
  m["accuracy_p95_mm"] = s.accuracy_p95_mm;
  m["chamfer_mm"] = s.chamfer_mm;
  for (const auto& [tau, value] : s.completeness) {
    const std::string at = std::to_string(int(tau)) + "mm";
    m["completeness_" + at] = value;
    m["precision_" + at] = s.precision.at(tau);
    m["fscore_" + at] = s.fscore.at(tau);
  }
  std::vector<double> rotations, translations;
  m["frame_errors"] = nlohmann::json::array();
  for (const auto& e : estimated) {
    const auto t = true_at.find({e.loop, e.frame});
    if (t == true_at.end()) continue;
    // True T_M_j maps frame j's table-frame points into M.
    const evaluation::PoseErrors error = evaluation::poseError(e.pose, T_W_O0 * t->second.inverse());
    rotations.push_back(error.rotation_deg);
    translations.push_back(error.translation_mm);
    m["frame_errors"].push_back(
        {{"loop", e.loop + 1}, {"frame", e.frame}, {"rotation_deg", error.rotation_deg}, {"translation_mm", error.translation_mm}});
  }
  if (rotations.empty()) return m;  // no loop finished: no estimated frame pose to judge, and no 0 that says "exact"
  m["frame_rotation_deg_median"] = median(rotations);
  m["frame_translation_mm_median"] = median(translations);
  return m;
}

int evalCommand(const std::string& run_folder) {
  const fs::path folder(run_folder);
  core::PluginRegistry registry;
  core::ResolvedConfig config;
  ConfigOptions options;
  options.config = (folder / "config.yaml").string();
  if (!resolveOrReport(options, registry, config)) return kExitInvalid;
  core::RunLog log(LogLevel::Warn);
  const fs::path scratch = fs::temp_directory_path() / ("aom_eval_" + std::to_string(::getpid()));
  fs::create_directories(scratch);
  core::InstanceSet instances(config, registry, log, scratch.string());
  const World* world = instances.get<World>("world");
  const GroundTruth* truth = world != nullptr ? GroundTruthAccess::of(*world) : nullptr;
  if (truth == nullptr) {
    std::cerr << "aom eval: " << options.config << " has no world with ground truth (instance 'world'); "
              << "only simulated runs can be evaluated\n";
    return kExitFailure;
  }
  const nlohmann::json figures = evaluateAgainstTruth(run_folder, truth->objectMesh());
  nlohmann::json metrics;
  if (std::ifstream in(folder / "metrics.json"); in) in >> metrics;
  metrics.update(figures);
  std::ostringstream text;
  text << std::setw(2) << metrics << "\n";
  writeFileWhole((folder / "metrics.json").string(), {text.str()});
  fs::remove_all(scratch);
  for (const char* key : {"accuracy_mm", "accuracy_p95_mm", "completeness_3mm", "fscore_3mm", "chamfer_mm",
                          "frame_rotation_deg_median", "frame_translation_mm_median"})
    std::cout << key << ": " << figures[key].get<double>() << "\n";
  std::cout << "written to " << (folder / "metrics.json").string() << "\n";
  return kExitOk;
}

}  // namespace aom::app
