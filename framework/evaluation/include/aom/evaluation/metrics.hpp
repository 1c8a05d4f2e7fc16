#pragma once
// Evaluation of a model against the truth: surface metrics of a point model
// against the true mesh, pose errors, and PLY files for models and meshes.
// Standard library, Eigen and aom types only; CGAL stays in the .cpp files.
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include <aom/types.hpp>

namespace aom::evaluation {

/// How well a point model covers and fits the true surface. Distances in mm;
/// shares in [0, 1]. Maps are keyed by the threshold τ in mm.
///
/// - accuracy: for each model point, the exact distance to the nearest point
///   of the true mesh's triangles; mean and 95th percentile (nearest rank).
/// - completeness@τ: share of truth samples (area-weighted uniform samples of
///   the mesh) whose nearest model point lies within τ.
/// - precision@τ: share of model points within τ of the true surface.
/// - fscore@τ = 2 P R / (P + R) with P = precision@τ, R = completeness@τ
///   (0 when both are 0).
/// - chamfer: the symmetric mean of the two directed mean distances,
///   (mean over model points of the distance to the surface
///    + mean over truth samples of the distance to the nearest model point) / 2.
///   Distances, not squared distances.
/// An empty model gives zeros everywhere (completeness 0), truth_samples set.
struct SurfaceMetrics {
  double accuracy_mean_mm = 0.0;
  double accuracy_p95_mm = 0.0;
  std::map<double, double> completeness;
  std::map<double, double> precision;
  std::map<double, double> fscore;
  double chamfer_mm = 0.0;
  std::size_t model_points = 0;
  std::size_t truth_samples = 0;
  /// Each model point's distance to the true surface (mm), in the model's
  /// point order; NaN for a point without finite coordinates.
  std::vector<float> point_distance_mm;
};

/// Compares `model` with `truth_mesh`; both must be in the same frame (metres).
/// Truth samples: about one per sample_spacing² of area (at least one per
/// triangle's share), drawn from `seed` (same inputs and seed, same result).
/// Throws InvalidInputError for an empty or degenerate mesh, a face index
/// outside the vertices, thresholds <= 0 or sample_spacing <= 0.
SurfaceMetrics compareToTruth(const PointCloud& model, const TriangleMesh& truth_mesh,
                              const std::vector<double>& thresholds_mm = {2.0, 3.0, 5.0},
                              double sample_spacing = 0.001, std::uint64_t seed = 1);

/// Area-weighted uniform samples of the mesh's surface, about one per
/// spacing² of area, deterministic from `seed` (used by compareToTruth).
std::vector<Eigen::Vector3d> sampleSurface(const TriangleMesh& mesh, double spacing, std::uint64_t seed);

struct PoseErrors {
  double rotation_deg = 0.0;    ///< angle of R_estimate R_truthᵀ
  double translation_mm = 0.0;  ///< |t_estimate − t_truth|
};

PoseErrors poseError(const Pose3& estimate, const Pose3& truth);

/// Binary little-endian PLY: x y z float, red green blue uchar when the cloud
/// has colours, nx ny nz float when it has normals. Throws Error naming the file.
void writePly(const std::string& path, const PointCloud& cloud);

/// Binary little-endian PLY: vertices (x y z float, colours when present) and
/// faces as `list uchar int vertex_indices`.
void writePly(const std::string& path, const TriangleMesh& mesh);

/// Reads the vertex element of a binary little-endian PLY (any scalar
/// property types; x y z required, colours and normals when present), such as
/// the files writePly writes. Throws Error naming the file and what is wrong.
PointCloud readPlyCloud(const std::string& path);

}  // namespace aom::evaluation
