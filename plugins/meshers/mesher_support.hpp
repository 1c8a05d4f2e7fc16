#pragma once
// Helpers shared by the CGAL meshers: input filtering, nearest-point colours
// and the closedness count. CGAL types stay in the .cpp files.
#include <cstddef>
#include <string>
#include <vector>

#include <aom/context.hpp>
#include <aom/types.hpp>

namespace aom::meshers {

/// Indices of the points whose coordinates (and normal, when `with_normals`)
/// are finite; a NaN point would poison CGAL's triangulations.
std::vector<std::size_t> finitePoints(const PointCloud& cloud, bool with_normals);

/// Throws InvalidInputError naming the instance when fewer than `minimum`
/// usable points remain.
void requirePoints(std::size_t usable, std::size_t total, std::size_t minimum, Context& context,
                   const std::string& why);

struct Nearest {
  std::size_t index = 0;  ///< into the cloud
  double distance = 0.0;  ///< metres
};

/// For each query, the nearest finite cloud point (CGAL kd-tree). The cloud
/// must hold at least one finite point.
std::vector<Nearest> nearestPoints(const std::vector<Eigen::Vector3f>& queries, const PointCloud& cloud);

/// Removes the faces with a vertex farther than `max_distance` (m) from its
/// nearest input point, then the vertices (and colours) no face uses.
/// Returns the number of faces removed.
std::size_t trimFarFaces(TriangleMesh& mesh, const std::vector<Nearest>& nearest, double max_distance);

/// Reseeds CGAL's default random generator (the surface mesher's initial
/// points, spatial sorting) from the instance's seed: CGAL seeds it from the
/// clock, so without this the same cloud gives a different mesh each run.
void seedCgalRandom(Context& context);

/// Winds every connected part of the mesh outwards: along the points'
/// normals when `vertex_normals` holds one per vertex, else away from the
/// part's centroid (positive signed volume about it). Advancing front picks
/// each part's winding arbitrarily (it changes from run to run).
void orientOutwards(TriangleMesh& mesh, const std::vector<Eigen::Vector3f>& vertex_normals);

/// Sorts the vertices by position (colours along) and the faces by their
/// vertices, each face starting at its smallest index (winding kept). CGAL
/// emits elements in an order that follows heap addresses (sets of handles),
/// which change from run to run; this makes equal meshes equal vectors.
void canonicalOrder(TriangleMesh& mesh);

/// CGAL's advancing-front surface through the cloud's finite points
/// (cgal_advancing_front, and cgal_poisson's fallback): vertices are input
/// points, faces wound outwards, canonical order.
TriangleMesh advancingFront(const PointCloud& cloud, double radius_ratio_bound, double beta, Context& context);

/// Number of undirected edges not shared by exactly two faces (0: closed).
std::size_t openEdges(const TriangleMesh& mesh);

/// Signed enclosed volume (m³) by the divergence theorem; negative when the
/// faces wind inwards.
double signedVolume(const TriangleMesh& mesh);

}  // namespace aom::meshers
