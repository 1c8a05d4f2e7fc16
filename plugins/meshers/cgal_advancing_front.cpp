// cgal_advancing_front: CGAL's advancing-front surface reconstruction (Cohen-
// Steiner and Da, 2004). It selects facets of the points' 3-D Delaunay
// triangulation, so the vertices are input points (exact positions and
// colours) and no normals are needed; the surface is open where the model has
// holes (unseen sides), unlike cgal_poisson. CGAL winds each part either
// way; the faces are turned outwards (along the points' normals, else away
// from the part's centroid).
#include "address_ordered_memory.hpp"  // before CGAL: it sets CGAL_ALLOCATOR
#include <array>
#include <vector>

#include <CGAL/Advancing_front_surface_reconstruction.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include <aom/mesher.hpp>

#include "mesher_support.hpp"

namespace aom::meshers {
namespace {

using K = CGAL::Epick;
using Facet = std::array<std::size_t, 3>;

constexpr std::size_t kMinPoints = 4;  // a tetrahedron, the least a 3-D Delaunay triangulation spans

// Only the points that some facet uses become vertices; colours (and, into
// `normals`, the normals) come with them.
TriangleMesh compact(const std::vector<Facet>& facets, const std::vector<std::size_t>& kept, const PointCloud& cloud,
                     std::vector<Eigen::Vector3f>& normals) {
  TriangleMesh mesh;
  std::vector<std::int32_t> index(kept.size(), -1);
  for (const Facet& facet : facets) {
    std::array<std::int32_t, 3> face{};
    for (std::size_t k = 0; k < 3; ++k) {
      std::int32_t& slot = index[facet[k]];
      if (slot < 0) {
        slot = std::int32_t(mesh.vertices.size());
        mesh.vertices.push_back(cloud.xyz[kept[facet[k]]]);
        if (cloud.hasColors()) mesh.colors.push_back(cloud.rgb[kept[facet[k]]]);
        if (cloud.hasNormals()) normals.push_back(cloud.normals[kept[facet[k]]]);
      }
      face[k] = slot;
    }
    mesh.faces.push_back(face);
  }
  return mesh;
}

class CgalAdvancingFront final : public Mesher {
 public:
  static constexpr const char* kSummary = "CGAL advancing-front surface through the points (no normals needed)";

  static ParamSchema parameters() {
    ParamSchema s;
    s.real("radius_ratio_bound", 5.0, "",
           "candidate triangles whose circumradius exceeds this many times the local spacing are refused (CGAL's default 5)")
        .range(1.0, 100.0);
    s.real("beta", 0.52, "rad", "largest dihedral angle deviation between a new triangle and its neighbour (CGAL's default 0.52)")
        .range(0.05, 3.1);
    return s;
  }

 protected:
  void onConfigure(const Params& params, Context&) override {
    radius_ratio_bound_ = params.real("radius_ratio_bound");
    beta_ = params.real("beta");
  }

  TriangleMesh doReconstruct(const PointCloud& cloud) override {
    return advancingFront(cloud, radius_ratio_bound_, beta_, context());
  }

 private:
  double radius_ratio_bound_ = 5.0;
  double beta_ = 0.52;
};

}  // namespace

TriangleMesh advancingFront(const PointCloud& cloud, double radius_ratio_bound, double beta, Context& context) {
  const std::vector<std::size_t> kept = finitePoints(cloud, false);
  requirePoints(kept.size(), cloud.size(), kMinPoints, context, "advancing-front reconstruction");
  std::vector<K::Point_3> points;
  points.reserve(kept.size());
  for (const std::size_t i : kept) points.emplace_back(cloud.xyz[i].x(), cloud.xyz[i].y(), cloud.xyz[i].z());
  std::vector<Facet> facets;
  seedCgalRandom(context);
  {
    const AddressOrderedMemory memory;  // the triangulation's handles in allocation order
    CGAL::advancing_front_surface_reconstruction(points.begin(), points.end(), std::back_inserter(facets),
                                                 radius_ratio_bound, beta);
  }
  if (facets.empty())
    throw Error(detail::who(context) + ": no surface found through " + std::to_string(points.size()) +
                " points (coplanar or too sparse?); raise radius_ratio_bound or mesh a denser model");
  std::vector<Eigen::Vector3f> normals;
  TriangleMesh mesh = compact(facets, kept, cloud, normals);
  orientOutwards(mesh, normals);
  canonicalOrder(mesh);
  return mesh;
}

AOM_PLUGIN(mesher, CgalAdvancingFront, "cgal_advancing_front")

}  // namespace aom::meshers
