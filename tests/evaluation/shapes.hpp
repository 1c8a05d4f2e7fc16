#pragma once
// Analytic test shapes: an axis-aligned box as a 12-triangle mesh and as
// points on a regular grid over its faces, and a sphere sampled evenly.
#include <array>
#include <cmath>

#include <aom/types.hpp>

namespace aom::test {

/// The box [-e/2, e/2] (metres) as 8 vertices and 12 outward-wound triangles.
inline TriangleMesh boxMesh(const Eigen::Vector3f& extents) {
  TriangleMesh mesh;
  for (int c = 0; c < 8; ++c)
    mesh.vertices.push_back(0.5f * Eigen::Vector3f((c & 1) ? extents.x() : -extents.x(), (c & 2) ? extents.y() : -extents.y(),
                                                   (c & 4) ? extents.z() : -extents.z()));
  // Corner c has bit 0 = +x, bit 1 = +y, bit 2 = +z.
  const std::array<std::array<int, 4>, 6> quads = {{{1, 3, 7, 5}, {0, 4, 6, 2}, {2, 6, 7, 3},
                                                    {0, 1, 5, 4}, {4, 5, 7, 6}, {0, 2, 3, 1}}};
  for (const auto& q : quads) {
    mesh.faces.push_back({q[0], q[1], q[2]});
    mesh.faces.push_back({q[0], q[2], q[3]});
  }
  return mesh;
}

/// Points at the centres of a grid of cells of edge `cell` (m) over each face
/// of the box whose bit is set in `faces` (bit 2*axis for +, 2*axis+1 for -),
/// moved `offset` (m) along the outward normal, with that normal.
inline PointCloud boxGrid(const Eigen::Vector3f& extents, float cell, float offset = 0.0f, int faces = 0x3f) {
  PointCloud cloud;
  for (int axis = 0; axis < 3; ++axis)
    for (int sign = 0; sign < 2; ++sign) {
      if (!(faces & (1 << (2 * axis + sign)))) continue;
      const int u = (axis + 1) % 3, v = (axis + 2) % 3;
      const int nu = int(std::lround(extents[u] / cell)), nv = int(std::lround(extents[v] / cell));
      const float s = sign == 0 ? 1.0f : -1.0f;
      for (int i = 0; i < nu; ++i)
        for (int j = 0; j < nv; ++j) {
          Eigen::Vector3f p, n = Eigen::Vector3f::Zero();
          n[axis] = s;
          p[axis] = s * (0.5f * extents[axis] + offset);
          p[u] = -0.5f * extents[u] + (float(i) + 0.5f) * extents[u] / float(nu);
          p[v] = -0.5f * extents[v] + (float(j) + 0.5f) * extents[v] / float(nv);
          cloud.xyz.push_back(p);
          cloud.normals.push_back(n);
        }
    }
  return cloud;
}

/// About `count` points evenly over a sphere (Fibonacci spiral) with outward
/// normals; red above the equator, blue below.
inline PointCloud spherePoints(float radius, int count) {
  PointCloud cloud;
  const double golden = M_PI * (3.0 - std::sqrt(5.0));
  for (int i = 0; i < count; ++i) {
    const double z = 1.0 - 2.0 * (i + 0.5) / count, r = std::sqrt(1.0 - z * z), phi = golden * i;
    const Eigen::Vector3f n(float(r * std::cos(phi)), float(r * std::sin(phi)), float(z));
    cloud.xyz.push_back(radius * n);
    cloud.normals.push_back(n);
    cloud.rgb.push_back(z > 0 ? Rgb{220, 30, 30} : Rgb{30, 30, 220});
  }
  return cloud;
}

}  // namespace aom::test
