// aom-bench-mesher: the mesher plugins and cgal_poisson's speed keys side by
// side on one model.ply (a run folder's, `make run` writes one), each
// variant's time as a ratio of the default's. Usage:
//   aom-bench-mesher [RUN_DIR/model.ply]
// Without a file (as `make bench` runs it): a 95 x 65 x 195 mm box, about
// the milk box, sampled every 1.4 mm like the default run's model with
// 0.5 mm of noise along its outward normals.
// Times are wall and process CPU time of reconstruct() alone (the plugin's
// whole work: normals, thinning, solve, surface meshing, trimming); the
// mesh's vertices, faces, open edges and volume show what a variant gives
// up. Each variant runs twice and the faster run counts (the machine may be
// shared).
#include <time.h>

#include <random>

#include <chrono>
#include <cstdio>
#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include <aom/evaluation/metrics.hpp>
#include <aom/mesher.hpp>

#include "noisy_box.hpp"
#include "plugin_host.hpp"

namespace {

using namespace aom;

double cpuSeconds() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return double(t.tv_sec) + 1e-9 * double(t.tv_nsec);
}

struct Figures {
  double wall_s = 0, cpu_s = 0, volume_l = 0;
  double fit_mm = 0, supported = 0;  // points -> mesh mean distance; share of the mesh within 2 mm of a point
  std::size_t vertices = 0, faces = 0, open_edges = 0;
  std::string error;
};

std::size_t openEdges(const TriangleMesh& mesh) {
  std::map<std::pair<int, int>, int> uses;
  for (const auto& f : mesh.faces)
    for (int k = 0; k < 3; ++k) {
      const int a = f[std::size_t(k)], b = f[std::size_t((k + 1) % 3)];
      ++uses[{std::min(a, b), std::max(a, b)}];
    }
  std::size_t open = 0;
  for (const auto& [edge, count] : uses) open += count != 2;
  return open;
}

double volumeLitres(const TriangleMesh& mesh) {
  double six_v = 0;
  for (const auto& f : mesh.faces) {
    const Eigen::Vector3d a = mesh.vertices[std::size_t(f[0])].cast<double>();
    const Eigen::Vector3d b = mesh.vertices[std::size_t(f[1])].cast<double>();
    const Eigen::Vector3d c = mesh.vertices[std::size_t(f[2])].cast<double>();
    six_v += a.dot(b.cross(c));
  }
  return six_v / 6.0 * 1e3;
}

Figures measure(Mesher& mesher, const PointCloud& cloud) {
  Figures best;
  for (int run = 0; run < 2; ++run) {
    const auto wall = std::chrono::steady_clock::now();
    const double cpu = cpuSeconds();
    Figures f;
    try {
      const TriangleMesh mesh = mesher.reconstruct(cloud);
      f.vertices = mesh.vertices.size(), f.faces = mesh.faces.size();
      f.open_edges = openEdges(mesh), f.volume_l = volumeLitres(mesh);
      if (run == 0) {
        // The mesh in the truth's place: accuracy is how far the points lie
        // from it, completeness how much of it has a point nearby (the rest
        // is surface the mesher invented).
        const evaluation::SurfaceMetrics m = evaluation::compareToTruth(cloud, mesh, {2.0});
        f.fit_mm = m.accuracy_mean_mm, f.supported = m.completeness.at(2.0);
      }
    } catch (const std::exception& e) {
      f.error = e.what();
    }
    f.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall).count();
    f.cpu_s = cpuSeconds() - cpu;
    if (run == 0) {
      best = f;
    } else if (f.wall_s < best.wall_s) {
      best.wall_s = f.wall_s, best.cpu_s = f.cpu_s;
    }
  }
  return best;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc > 2) {
    std::fprintf(stderr, "usage: %s [MODEL_PLY] (e.g. a run folder's model.ply; without it a noisy box)\n", argv[0]);
    return 2;
  }
  PointCloud cloud;
  const std::string source = argc == 2 ? argv[1] : "a 95 x 65 x 195 mm box, 1.4 mm apart, 0.5 mm noise";
  try {
    cloud = argc == 2 ? evaluation::readPlyCloud(argv[1]) : test::noisyBox({0.095f, 0.065f, 0.195f}, 0.0014f, 0.0005f);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 1;
  }
  std::printf("aom-bench-mesher: %zu points from %s (normals: %s)\n", cloud.size(), source.c_str(),
              cloud.hasNormals() ? "yes" : "no");
  const std::vector<std::pair<std::string, std::string>> variants = {
      {"cgal_poisson", ""},
      {"cgal_poisson", "input_cell: 0.002"},
      {"cgal_poisson", "input_cell: 0.004"},
      {"cgal_poisson", "input_cell: 0.005"},
      {"cgal_poisson", "sm_distance: 0.75"},
      {"cgal_poisson", "sm_distance: 0.5"},
      {"cgal_poisson", "input_cell: 0.004, sm_distance: 0.75"},
      {"cgal_poisson", "input_cell: 0.0035, sm_distance: 0.5"},
      {"cgal_poisson", "sm_radius: 60"},
      };
  std::printf("%-46s %7s %7s %6s %8s %8s %6s %9s %7s %7s\n", "mesher", "wall s", "cpu s", "ratio", "vertices", "faces",
              "open", "volume l", "fit mm", "<=2mm");
  double reference = 0;
  for (const auto& [plugin, keys] : variants) {
    const std::string label = keys.empty() ? plugin : plugin + " " + keys;
    std::unique_ptr<test::PluginHost> host;
    try {
      host = std::make_unique<test::PluginHost>("mesher: {plugin: " + plugin + (keys.empty() ? "" : ", " + keys) + "}\n",
                                                LogLevel::Error);
    } catch (const std::exception& e) {
      std::printf("%-42s not available: %s\n", label.c_str(), e.what());
      continue;
    }
    const Figures f = measure(host->get<Mesher>(), cloud);
    if (!f.error.empty()) {
      std::printf("%-42s failed: %s\n", label.c_str(), f.error.c_str());
      continue;
    }
    if (reference == 0) reference = f.wall_s;
    std::printf("%-46s %7.2f %7.2f %6.2f %8zu %8zu %6zu %9.4f %7.2f %7.3f\n", label.c_str(), f.wall_s, f.cpu_s,
                f.wall_s / reference, f.vertices, f.faces, f.open_edges, f.volume_l, f.fit_mm, f.supported);
    std::fflush(stdout);  // a row as soon as it is measured
  }
  std::printf("(ratio: wall time over the first row's; open: edges not shared by exactly two faces; fit: mean distance "
              "of the points to the mesh; <=2mm: share of the mesh's area within 2 mm of a point)\n");
  return 0;
}
