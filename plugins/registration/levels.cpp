#include "levels.hpp"

#include <sstream>
#include <string>

#include <aom/errors.hpp>

namespace aom::registration {
namespace {

template <class T>
std::string listText(const std::vector<T>& values) {
  std::ostringstream out;
  out << '[';
  for (std::size_t i = 0; i < values.size(); ++i) out << (i ? ", " : "") << values[i];
  out << ']';
  return out.str();
}

}  // namespace

void declareAcceptance(ParamSchema& s) {
  s.real("min_fitness", 0.3, "",
         "converged is reported only when at least this fraction of source points has a correspondence")
      .range(0.0, 1.0);
  s.real("degeneracy_threshold", 0.01, "",
         "converged is reported only when the smallest/largest eigenvalue of the point-to-plane information "
         "(rotation scaled by the cloud radius) reaches this; a plane alone gives ~0 (plugins that match by colour "
         "test the second smallest: colour holds a slide along an edge)")
      .range(0.0, 1.0);
  s.integer("min_correspondences", 30, "points", "converged is reported only with at least this many correspondences")
      .range(0, 1000000);
}

Acceptance readAcceptance(const Params& p) {
  Acceptance a;
  a.min_fitness = p.real("min_fitness");
  a.degeneracy_threshold = p.real("degeneracy_threshold");
  a.min_correspondences = std::size_t(p.integer("min_correspondences"));
  return a;
}

void declareIcpSettings(ParamSchema& s, const LevelDefaults& d) {
  s.reals("voxel_sizes", d.voxels, "m",
          "voxel edge of each level, coarse to fine (0 = that level uses the points as given)")
      .range(0.0, 0.2);
  s.reals("max_correspondence_distances", d.distances, "m",
          "largest source-target distance of a correspondence at each level, coarse to fine")
      .range(1e-4, 1.0);
  s.integers("max_iterations", d.iterations, "", "Gauss-Newton iterations at most at each level, coarse to fine")
      .range(1, 1000);
  s.integer("source_budget", d.source_budget, "points",
            "source points used per level at most, evenly spread after downsampling (0 = all)")
      .range(0, 10000000);
  if (d.normal_neighbours > 0)
    s.integer("normal_neighbours", d.normal_neighbours, "points",
              "k nearest neighbours for PCA normals (and intensity gradients) when the clouds have none")
        .range(3, 64);
  s.real("rotation_tolerance", d.rotation_tolerance, "rad", "a level ends when an update rotates less than this ...")
      .range(0.0, 0.1);
  s.real("translation_tolerance", d.translation_tolerance, "m", "... and translates less than this").range(0.0, 0.1);
  s.real("update_sigma_tolerance", d.update_sigma_tolerance, "sd",
         "a level also ends when an update moves the pose by less than this many standard deviations of the pose "
         "its pairs determine (the update's Mahalanobis norm: J^T J over the mean squared residual); colour-guided "
         "pairs keep a motion only colour holds (a can about its axis) creeping by their own resolution, above "
         "rotation_tolerance, for as long as the level runs; 0: off")
      .range(0.0, 10.0);
  s.integer("min_points", 10, "points",
            "fewer finite points than this in either cloud: no alignment is tried, converged = false")
      .range(3, 1000000);
  declareAcceptance(s);
}

IcpSettings readIcpSettings(const Params& p) {
  const auto& voxels = p.reals("voxel_sizes");
  const auto& distances = p.reals("max_correspondence_distances");
  const auto& iterations = p.integers("max_iterations");
  if (voxels.empty())
    throw ConfigError("voxel_sizes", "is empty; give one voxel size per level, e.g. [0.012, 0.006, 0.003]");
  if (distances.size() != voxels.size() || iterations.size() != voxels.size())
    throw ConfigError("max_correspondence_distances",
                      "voxel_sizes " + listText(voxels) + ", max_correspondence_distances " + listText(distances) +
                          " and max_iterations " + listText(iterations) +
                          " must have one entry per level; give the three lists the same length");
  for (std::size_t i = 1; i < voxels.size(); ++i)
    if (voxels[i - 1] == 0.0 ? voxels[i] > 0.0 : voxels[i] > voxels[i - 1])
      throw ConfigError("voxel_sizes", listText(voxels) +
                                           " grows from one level to the next; levels run coarse to fine, so list "
                                           "the voxel sizes in decreasing order");
  IcpSettings settings;
  for (std::size_t i = 0; i < voxels.size(); ++i) settings.levels.push_back({voxels[i], distances[i], int(iterations[i])});
  settings.source_budget = std::size_t(p.integer("source_budget"));
  if (p.has("normal_neighbours")) settings.normal_neighbours = int(p.integer("normal_neighbours"));
  settings.rotation_tolerance = p.real("rotation_tolerance");
  settings.translation_tolerance = p.real("translation_tolerance");
  settings.update_sigma_tolerance = p.real("update_sigma_tolerance");
  settings.min_points = std::size_t(p.integer("min_points"));
  settings.acceptance = readAcceptance(p);
  return settings;
}

}  // namespace aom::registration
