#include "address_ordered_memory.hpp"  // before CGAL: it sets CGAL_ALLOCATOR
#include "mesher_support.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>
#include <tuple>
#include <utility>

#include <boost/iterator/counting_iterator.hpp>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Orthogonal_k_neighbor_search.h>
#include <CGAL/Random.h>
#include <CGAL/Search_traits_3.h>
#include <CGAL/Search_traits_adapter.h>
#include <CGAL/property_map.h>

#include <aom/kind_checks.hpp>

namespace aom::meshers {

namespace {
using K = CGAL::Epick;
using PointMap = CGAL::Pointer_property_map<K::Point_3>::type;
using Traits = CGAL::Search_traits_adapter<std::size_t, PointMap, CGAL::Search_traits_3<K>>;
using Search = CGAL::Orthogonal_k_neighbor_search<Traits>;
}  // namespace

std::vector<std::size_t> finitePoints(const PointCloud& cloud, bool with_normals) {
  std::vector<std::size_t> kept;
  kept.reserve(cloud.size());
  for (std::size_t i = 0; i < cloud.size(); ++i)
    if (cloud.xyz[i].allFinite() && (!with_normals || (cloud.normals[i].allFinite() && cloud.normals[i].norm() > 1e-6f)))
      kept.push_back(i);
  return kept;
}

void requirePoints(std::size_t usable, std::size_t total, std::size_t minimum, Context& context,
                   const std::string& why) {
  detail::requireInput(usable >= minimum, context,
                       "needs at least " + std::to_string(minimum) + " finite points (" + why + "); got " +
                           std::to_string(usable) + " of " + std::to_string(total) +
                           "; mesh the fused model, not a few points");
}

std::vector<Nearest> nearestPoints(const std::vector<Eigen::Vector3f>& queries, const PointCloud& cloud) {
  std::vector<K::Point_3> points;
  std::vector<std::size_t> source;  // tree index -> cloud index (finite points only)
  for (std::size_t i = 0; i < cloud.size(); ++i)
    if (cloud.xyz[i].allFinite()) {
      points.emplace_back(cloud.xyz[i].x(), cloud.xyz[i].y(), cloud.xyz[i].z());
      source.push_back(i);
    }
  if (points.empty()) throw Error("nearestPoints: the cloud has no finite point");
  const PointMap point_map(points.data());
  Search::Tree tree(boost::counting_iterator<std::size_t>(0), boost::counting_iterator<std::size_t>(points.size()),
                    Search::Tree::Splitter(), Traits(point_map));
  tree.build();
  const Search::Distance distance(point_map);
  std::vector<Nearest> nearest(queries.size());
  for (std::size_t q = 0; q < queries.size(); ++q) {
    const Search search(tree, K::Point_3(queries[q].x(), queries[q].y(), queries[q].z()), 1, 0, true, distance);
    nearest[q] = {source[search.begin()->first], std::sqrt(search.begin()->second)};  // second: squared distance
  }
  return nearest;
}

std::size_t trimFarFaces(TriangleMesh& mesh, const std::vector<Nearest>& nearest, double max_distance) {
  const auto far = [&](std::int32_t v) { return nearest[std::size_t(v)].distance > max_distance; };
  const std::size_t before = mesh.faces.size();
  mesh.faces.erase(std::remove_if(mesh.faces.begin(), mesh.faces.end(),
                                  [&](const auto& f) { return far(f[0]) || far(f[1]) || far(f[2]); }),
                   mesh.faces.end());
  std::vector<std::int32_t> index(mesh.vertices.size(), -1);
  TriangleMesh kept;
  for (auto& f : mesh.faces)
    for (std::int32_t& v : f) {
      std::int32_t& slot = index[std::size_t(v)];
      if (slot < 0) {
        slot = std::int32_t(kept.vertices.size());
        kept.vertices.push_back(mesh.vertices[std::size_t(v)]);
        if (!mesh.colors.empty()) kept.colors.push_back(mesh.colors[std::size_t(v)]);
      }
      v = slot;
    }
  kept.faces = std::move(mesh.faces);
  mesh = std::move(kept);
  return before - mesh.faces.size();
}

void seedCgalRandom(Context& context) {
  const std::uint64_t seed = context.seed();
  CGAL::get_default_random() = CGAL::Random(unsigned(seed ^ (seed >> 32)));
}

namespace {

// Connected parts: union-find over the vertices that faces join.
std::vector<std::size_t> partOfEachFace(const TriangleMesh& mesh) {
  std::vector<std::size_t> parent(mesh.vertices.size());
  std::iota(parent.begin(), parent.end(), std::size_t(0));
  const auto root = [&](std::size_t v) {
    while (parent[v] != v) v = parent[v] = parent[parent[v]];
    return v;
  };
  for (const auto& f : mesh.faces)
    for (int k = 1; k < 3; ++k) parent[root(std::size_t(f[std::size_t(k)]))] = root(std::size_t(f[0]));
  std::vector<std::size_t> part;
  for (const auto& f : mesh.faces) part.push_back(root(std::size_t(f[0])));
  return part;
}

}  // namespace

void orientOutwards(TriangleMesh& mesh, const std::vector<Eigen::Vector3f>& vertex_normals) {
  const bool normals = vertex_normals.size() == mesh.vertices.size();
  const std::vector<std::size_t> part = partOfEachFace(mesh);
  std::map<std::size_t, Eigen::Vector3d> centroid;
  std::map<std::size_t, double> weight, score;
  for (std::size_t i = 0; i < mesh.faces.size(); ++i)
    for (const std::int32_t v : mesh.faces[i]) centroid[part[i]] += mesh.vertices[std::size_t(v)].cast<double>(), weight[part[i]] += 1.0;
  for (std::size_t i = 0; i < mesh.faces.size(); ++i) {
    const auto& f = mesh.faces[i];
    const Eigen::Vector3d a = mesh.vertices[std::size_t(f[0])].cast<double>(), b = mesh.vertices[std::size_t(f[1])].cast<double>(),
                          c = mesh.vertices[std::size_t(f[2])].cast<double>();
    const Eigen::Vector3d area_normal = (b - a).cross(c - a);
    Eigen::Vector3d outward = (a + b + c) / 3.0 - centroid[part[i]] / weight[part[i]];
    if (normals)
      outward = (vertex_normals[std::size_t(f[0])] + vertex_normals[std::size_t(f[1])] + vertex_normals[std::size_t(f[2])]).cast<double>();
    score[part[i]] += area_normal.dot(outward);
  }
  for (std::size_t i = 0; i < mesh.faces.size(); ++i)
    if (score[part[i]] < 0.0) std::swap(mesh.faces[i][1], mesh.faces[i][2]);
}

void canonicalOrder(TriangleMesh& mesh) {
  std::vector<std::int32_t> order(mesh.vertices.size());
  std::iota(order.begin(), order.end(), 0);
  const auto key = [&](std::int32_t i) {
    const Eigen::Vector3f& p = mesh.vertices[std::size_t(i)];
    const Rgb c = mesh.colors.empty() ? Rgb{} : mesh.colors[std::size_t(i)];
    return std::make_tuple(p.x(), p.y(), p.z(), c.r, c.g, c.b);
  };
  std::sort(order.begin(), order.end(), [&](std::int32_t a, std::int32_t b) { return key(a) < key(b); });
  std::vector<std::int32_t> rank(order.size());
  TriangleMesh sorted;
  for (std::size_t r = 0; r < order.size(); ++r) {
    rank[std::size_t(order[r])] = std::int32_t(r);
    sorted.vertices.push_back(mesh.vertices[std::size_t(order[r])]);
    if (!mesh.colors.empty()) sorted.colors.push_back(mesh.colors[std::size_t(order[r])]);
  }
  for (auto f : mesh.faces) {
    for (auto& v : f) v = rank[std::size_t(v)];
    std::rotate(f.begin(), std::min_element(f.begin(), f.end()), f.end());  // a rotation keeps the winding
    sorted.faces.push_back(f);
  }
  std::sort(sorted.faces.begin(), sorted.faces.end());
  mesh = std::move(sorted);
}

std::size_t openEdges(const TriangleMesh& mesh) {
  std::map<std::pair<std::int32_t, std::int32_t>, int> uses;
  for (const auto& f : mesh.faces)
    for (int k = 0; k < 3; ++k) {
      const std::int32_t a = f[std::size_t(k)], b = f[std::size_t((k + 1) % 3)];
      ++uses[{std::min(a, b), std::max(a, b)}];
    }
  return std::size_t(std::count_if(uses.begin(), uses.end(), [](const auto& e) { return e.second != 2; }));
}

double signedVolume(const TriangleMesh& mesh) {
  double six_volume = 0.0;
  for (const auto& f : mesh.faces) {
    const Eigen::Vector3d a = mesh.vertices[f[0]].cast<double>(), b = mesh.vertices[f[1]].cast<double>(),
                          c = mesh.vertices[f[2]].cast<double>();
    six_volume += a.dot(b.cross(c));
  }
  return six_volume / 6.0;
}

}  // namespace aom::meshers
