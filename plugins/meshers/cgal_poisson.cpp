// cgal_poisson: CGAL's Poisson surface reconstruction (Kazhdan et al. 2006,
// CGAL's Delaunay-refinement variant). The implicit function needs oriented
// normals: the cloud's own when present (the model's normals point outwards,
// oriented towards the cameras), else jet-fitted normals oriented by CGAL's
// minimum spanning tree. The level set is meshed with Manifold_tag, so the
// result is closed; vertex colours are those of the nearest input point.
//
// Where the points leave a side unseen (a single view, an unvisited bottom),
// Poisson closes the gap with an invented bulge, centimetres from any point.
// Faces with a vertex farther than trim_distance from every point are
// removed: the mesh is then open there rather than wrong. A cloud covering
// the object stays closed (its vertices lie within a spacing of the points);
// trim_distance 0 always keeps the closed surface.
//
// The surface mesher runs within a budget derived from the cloud (and
// max_seconds): on a partial, open model the level set can wander far from
// the points, and CGAL's make_surface_mesh has no way to be stopped (the
// regression model regressions/partial_open_model.ply ran for over six
// minutes in 2.5 GB). Over budget, the mesh comes from advancing front
// through the points instead (or, with fallback none, the run keeps the model
// without a mesh), and the log says why.
#include "address_ordered_memory.hpp"  // before CGAL: it sets CGAL_ALLOCATOR
#include <array>
#include <chrono>
#include <cmath>
#include <future>
#include <unordered_map>
#include <utility>
#include <vector>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Implicit_surface_3.h>
#include <CGAL/Poisson_reconstruction_function.h>
#include <CGAL/Polygon_mesh_processing/orient_polygon_soup.h>
#include <CGAL/Polygon_mesh_processing/polygon_soup_to_polygon_mesh.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/Surface_mesh_default_triangulation_3.h>
#include <CGAL/compute_average_spacing.h>
#include <CGAL/grid_simplify_point_set.h>
#include <CGAL/jet_estimate_normals.h>
#include <CGAL/make_surface_mesh.h>
#include <CGAL/mst_orient_normals.h>
#include <CGAL/property_map.h>

#include <aom/mesher.hpp>

#include "mesher_support.hpp"

namespace aom::meshers {
namespace {

using K = CGAL::Epick;
using PointNormal = std::pair<K::Point_3, K::Vector_3>;
using PointMap = CGAL::First_of_pair_property_map<PointNormal>;
using NormalMap = CGAL::Second_of_pair_property_map<PointNormal>;
using Function = CGAL::Poisson_reconstruction_function<K>;
using Tr = CGAL::Surface_mesher::Surface_mesh_default_triangulation_3_generator<K>::Type;
using C2t3 = CGAL::Surface_mesh_complex_2_in_triangulation_3<Tr>;
using Surface = CGAL::Implicit_surface_3<K, Function>;
using Mesh = CGAL::Surface_mesh<K::Point_3>;

constexpr std::size_t kMinPoints = 10;  // below this the Poisson system is meaningless

struct Settings {
  double spacing_factor = 1.0, sm_angle = 20.0, sm_radius = 30.0, sm_distance = 0.375;
  int neighbours = 18;
  bool use_input_normals = true;
  double trim_distance = 0.01;
  double input_cell = 0.003;
  double max_seconds = 60.0;
  double max_vertices_per_point = 4.0;
  bool fallback = true;
};

/// The surface mesher ran out of its budget.
struct OverBudget {
  std::string why;
};

/// The surface mesher's budget, checked from the implicit function it
/// queries (the only code of ours it calls): a throw unwinds the mesher's
/// locals, and the fallback takes over. The vertex bound decides on its own
/// (deterministic); the clock is the safety net.
class MeshBudget {
 public:
  MeshBudget(double seconds, std::size_t max_vertices, const Tr& triangulation)
      : deadline_(std::chrono::steady_clock::now() + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                                          std::chrono::duration<double>(seconds))),
        seconds_(seconds),
        max_vertices_(max_vertices),
        triangulation_(triangulation) {}

  void check() const {
    if (++calls_ % 256 != 0) return;
    if (triangulation_.number_of_vertices() > max_vertices_)
      throw OverBudget{"the surface mesher's triangulation passed " + std::to_string(max_vertices_) +
                       " vertices (max_vertices_per_point times the points): the level set wanders far from them"};
    if (std::chrono::steady_clock::now() > deadline_)
      throw OverBudget{"the surface mesher ran past max_seconds " + std::to_string(seconds_) + " s with " +
                       std::to_string(triangulation_.number_of_vertices()) + " vertices"};
  }

 private:
  std::chrono::steady_clock::time_point deadline_;
  double seconds_;
  std::size_t max_vertices_;
  const Tr& triangulation_;
  mutable std::uint64_t calls_ = 0;
};

class CgalPoisson final : public Mesher {
 public:
  static constexpr const char* kSummary = "CGAL Poisson surface reconstruction: closed where the points cover the object, colours from the nearest point";

  static ParamSchema parameters() {
    ParamSchema s;
    s.real("spacing_factor", 1.0, "", "Poisson size parameter in units of the average spacing (6 nearest); smaller = finer and slower")
        .range(0.1, 10.0);
    s.real("sm_angle", 20.0, "deg", "lower bound of the output triangles' angles (CGAL's mesher terminates up to 30)")
        .range(1.0, 30.0);
    s.real("sm_radius", 30.0, "", "upper bound of the surface Delaunay balls' radius, in Poisson spacings (spacing_factor x average spacing)").range(0.1, 1000.0);
    s.real("sm_distance", 0.375, "", "upper bound of the distance from a triangle to the surface, in Poisson spacings")
        .range(0.01, 10.0);
    s.integer("normal_neighbours", 18, "", "neighbours for jet normal fitting and MST orientation (clouds without normals)")
        .range(4, 200);
    s.flag("use_input_normals", true, "use the cloud's normals when it has them (else always estimate)");
    s.real("trim_distance", 0.01, "m", "remove faces with a vertex farther than this from every point (invented surface); 0 keeps all")
        .range(0.0, 1.0);
    // Poisson's time is its Delaunay refinement and surface mesher, both
    // driven by the input points. aom-bench-mesher on the default run's
    // model, 2, 3 and 4 mm cells: 4 mm is the fastest and keeps the box's
    // volume best, the points' mean distance to the mesh grows a little (it
    // includes the points' own noise), every face stays within 2 mm of a
    // point (figures in docs/performance.md, "Meshers").
    s.real("input_cell", 0.004, "m",
           "keep one point per cell of this size before reconstructing (CGAL grid_simplify_point_set); the "
           "output's resolution still follows the whole cloud's spacing; 0 keeps all")
        .range(0.0, 0.05);
    s.real("max_seconds", 60.0, "s", "longest time the surface mesher may take before the fallback meshes instead")
        .range(1.0, 86400.0);
    s.real("max_vertices_per_point", 4.0, "",
           "the surface mesher may put at most this many vertices per input point into its triangulation; a "
           "surface at the points' spacing needs about one, a level set wandering off the points many more")
        .range(0.001, 1000.0);
    s.choice("fallback", "advancing_front", {"advancing_front", "none"},
             "what meshes the model when Poisson gives no sound surface within its budget (none: the run keeps "
             "the model without a mesh)");
    return s;
  }

 protected:
  void onConfigure(const Params& params, Context&) override {
    settings_ = {params.real("spacing_factor"), params.real("sm_angle"),           params.real("sm_radius"),
                 params.real("sm_distance"),    int(params.integer("normal_neighbours")), params.flag("use_input_normals"),
                 params.real("trim_distance"),  params.real("input_cell"),
                 params.real("max_seconds"),    params.real("max_vertices_per_point"),
                 params.text("fallback") == "advancing_front"};
  }

  TriangleMesh doReconstruct(const PointCloud& cloud) override {
    try {
      return reconstruct(cloud);
    } catch (const OverBudget& over) {
      if (!settings_.fallback)
        throw Error(detail::who(context()) + ": no sound Poisson surface within its budget (" + over.why +
                    "); the model is kept without a mesh (fallback none; advancing_front would mesh it)");
      log().warn("cgal_poisson: no sound Poisson surface within its budget (" + over.why +
                 "); meshing with advancing front through the points instead (open where the model is)");
      return advancingFront(cloud, 5.0, 0.52, context());
    }
  }

 private:
  TriangleMesh reconstruct(const PointCloud& cloud) {
    seedCgalRandom(context());
    const std::vector<PointNormal> points = orientedPoints(cloud);
    // The spacing of the whole cloud sets the output's resolution, so that
    // thinning the input only makes the implicit function cheaper. Only the
    // surface mesher needs it: it is found on a second core while the
    // implicit function is solved (CGAL's searches, outside this thread's
    // AddressOrderedMemory, take std::allocator's memory there).
    std::shared_future<double> spacing_found = std::async(std::launch::async, [this, &points] {
      return CGAL::compute_average_spacing<CGAL::Sequential_tag>(points, 6, CGAL::parameters::point_map(PointMap())) *
             settings_.spacing_factor;
    });
    Mesh mesh;
    if (settings_.input_cell > 0.0) {
      mesh = poisson(thinned(points), spacing_found, points.size());
      // Seen on a one-loop mustard bottle model (open bottom): 13.9 k thinned
      // points gave no level set where all 22.8 k did.
      if (mesh.number_of_faces() == 0)
        log().debug("cgal_poisson: no surface from the points thinned to input_cell cells; using all " +
                    std::to_string(points.size()) + " points");
    }
    if (mesh.number_of_faces() == 0) mesh = poisson(points, spacing_found, points.size());
    const double spacing = spacing_found.get();
    if (mesh.number_of_faces() == 0)
      throw Error(detail::who(context()) + ": the Poisson level set has no surface inside the bounds (" +
                  std::to_string(points.size()) + " points); the cloud may be too sparse or flat to enclose a volume");
    TriangleMesh out = toMesh(mesh);
    if (signedVolume(out) < 0.0)  // inward normals (MST's guess) wind the faces inwards
      for (auto& f : out.faces) std::swap(f[1], f[2]);
    const std::vector<Nearest> nearest = nearestPoints(out.vertices, cloud);
    if (cloud.hasColors())
      for (const Nearest& n : nearest) out.colors.push_back(cloud.rgb[n.index]);
    if (settings_.trim_distance > 0.0) trim(out, nearest);
    canonicalOrder(out);
    log().debug("cgal_poisson: " + std::to_string(points.size()) + " points, spacing " + std::to_string(spacing) +
                " m -> " + std::to_string(out.vertices.size()) + " vertices, " + std::to_string(out.faces.size()) + " faces");
    return out;
  }

  std::vector<PointNormal> orientedPoints(const PointCloud& cloud) const {
    const bool given = cloud.hasNormals() && settings_.use_input_normals;
    const std::vector<std::size_t> kept = finitePoints(cloud, given);
    const std::size_t minimum = given ? kMinPoints : std::max<std::size_t>(kMinPoints, std::size_t(settings_.neighbours) + 1);
    requirePoints(kept.size(), cloud.size(), minimum, context(),
                  given ? "Poisson reconstruction" : "Poisson reconstruction with normal_neighbours for the normals");
    std::vector<PointNormal> points;
    points.reserve(kept.size());
    for (const std::size_t i : kept) {
      const Eigen::Vector3f& p = cloud.xyz[i];
      const Eigen::Vector3f n = given ? cloud.normals[i].normalized() : Eigen::Vector3f::UnitZ();
      points.emplace_back(K::Point_3(p.x(), p.y(), p.z()), K::Vector_3(n.x(), n.y(), n.z()));
    }
    if (!given) estimateNormals(points);
    return points;
  }

  void estimateNormals(std::vector<PointNormal>& points) const {
    const auto np = CGAL::parameters::point_map(PointMap()).normal_map(NormalMap());
    CGAL::jet_estimate_normals<CGAL::Sequential_tag>(points, unsigned(settings_.neighbours), np);
    // The MST starts at the topmost point with its normal up, so a closed model comes out outwards.
    const auto unoriented = CGAL::mst_orient_normals(points, unsigned(settings_.neighbours), np);
    const auto dropped = std::size_t(points.end() - unoriented);
    points.erase(unoriented, points.end());
    if (dropped) log().debug("cgal_poisson: " + std::to_string(dropped) + " points without an oriented normal dropped");
    requirePoints(points.size(), points.size() + dropped, kMinPoints, context(), "points with oriented normals");
  }

  std::vector<PointNormal> thinned(std::vector<PointNormal> points) const {
    const std::size_t before = points.size();
    points.erase(CGAL::grid_simplify_point_set(points, settings_.input_cell, CGAL::parameters::point_map(PointMap())),
                 points.end());
    requirePoints(points.size(), before, kMinPoints, context(), "Poisson reconstruction after input_cell thinning");
    return points;
  }

  void trim(TriangleMesh& mesh, const std::vector<Nearest>& nearest) const {
    const std::size_t total = mesh.faces.size(), removed = trimFarFaces(mesh, nearest, settings_.trim_distance);
    if (mesh.faces.empty())
      throw Error(detail::who(context()) + ": every one of " + std::to_string(total) + " faces lies farther than trim_distance " +
                  std::to_string(settings_.trim_distance) + " m from the points; raise trim_distance or set it to 0");
    if (removed != 0)
      log().warn("cgal_poisson: removed " + std::to_string(removed) + " of " + std::to_string(total) +
                 " faces farther than trim_distance from the points (unseen sides); the mesh is open there (" +
                 std::to_string(openEdges(mesh)) + " boundary edges)");
  }

  // CGAL's poisson_surface_reconstruction_delaunay, with Manifold_tag so that the result is closed.
  /// `cloud_points`: the whole cloud's, whose spacing sets the output's resolution (and so the vertex budget).
  Mesh poisson(const std::vector<PointNormal>& points, const std::shared_future<double>& spacing_found,
               std::size_t cloud_points) const {
    // First, so that it outlives every CGAL object below; the returned
    // Surface_mesh keeps its data in std::vectors, outside it.
    const AddressOrderedMemory memory;
    Function function(points.begin(), points.end(), PointMap(), NormalMap());
    if (!function.compute_implicit_function())
      throw Error(detail::who(context()) + ": the Poisson solver failed on " + std::to_string(points.size()) +
                  " points; check that the normals are oriented consistently (outwards)");
    const K::Sphere_3 bounds = function.bounding_sphere();
    const double radius = 5.0 * std::sqrt(bounds.squared_radius());
    const double spacing = spacing_found.get();
    const double dichotomy = settings_.sm_distance * spacing / 1000.0;
    Tr triangulation;
    const MeshBudget budget(settings_.max_seconds,
                            std::size_t(settings_.max_vertices_per_point * double(cloud_points)), triangulation);
    const auto budgeted = [&function, &budget](const K::Point_3& p) {
      budget.check();
      return function(p);
    };
    const Surface surface(budgeted, K::Sphere_3(function.get_inner_point(), radius * radius), dichotomy / radius);
    const CGAL::Surface_mesh_default_criteria_3<Tr> criteria(settings_.sm_angle, settings_.sm_radius * spacing,
                                                             settings_.sm_distance * spacing);
    C2t3 complex(triangulation);
    CGAL::make_surface_mesh(complex, surface, criteria, CGAL::Manifold_tag());
    return surfaceFacets(complex);  // empty when the level set has no surface inside the bounds
  }

  // The surface's facets as a polygon soup, oriented and stitched by PMP.
  // CGAL's facets_in_complex_2_to_triangle_mesh looks for the topmost of the
  // facets it oriented even when there are none: SIGSEGV on the mustard
  // bottle's one-loop model thinned to 2 mm cells, whose level set had no
  // surface. orient_polygon_soup also copes with facets it cannot orient.
  static Mesh surfaceFacets(const C2t3& complex) {
    const Tr& tr = complex.triangulation();
    std::vector<K::Point_3> points;
    std::vector<std::array<std::size_t, 3>> faces;
    std::unordered_map<Tr::Vertex_handle, std::size_t> index;
    const auto indexOf = [&](Tr::Vertex_handle v) {
      const auto [at, added] = index.emplace(v, points.size());
      if (added) points.push_back(v->point());
      return at->second;
    };
    for (auto f = tr.finite_facets_begin(); f != tr.finite_facets_end(); ++f) {
      if (!f->first->is_facet_on_surface(f->second)) continue;
      std::array<std::size_t, 3> face{};
      for (int k = 0; k < 3; ++k) face[std::size_t(k)] = indexOf(f->first->vertex(tr.vertex_triple_index(f->second, k)));
      faces.push_back(face);
    }
    Mesh mesh;
    if (faces.empty()) return mesh;
    CGAL::Polygon_mesh_processing::orient_polygon_soup(points, faces);
    CGAL::Polygon_mesh_processing::polygon_soup_to_polygon_mesh(points, faces, mesh);
    return mesh;
  }

  static TriangleMesh toMesh(const Mesh& mesh) {
    TriangleMesh out;
    std::vector<std::int32_t> index(mesh.number_of_vertices() + mesh.number_of_removed_vertices(), -1);
    for (const auto v : mesh.vertices()) {
      index[std::size_t(v)] = std::int32_t(out.vertices.size());
      const K::Point_3& p = mesh.point(v);
      out.vertices.emplace_back(float(p.x()), float(p.y()), float(p.z()));
    }
    for (const auto f : mesh.faces()) {
      std::array<std::int32_t, 3> face{};
      int k = 0;
      for (const auto v : CGAL::vertices_around_face(mesh.halfedge(f), mesh)) face[std::size_t(k++ % 3)] = index[std::size_t(v)];
      out.faces.push_back(face);
    }
    return out;
  }

  Settings settings_;
};

}  // namespace

AOM_PLUGIN(mesher, CgalPoisson, "cgal_poisson")

}  // namespace aom::meshers
