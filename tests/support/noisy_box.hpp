#pragma once
// A synthetic scan for the benchmarks: the surface of an axis-aligned box
// centred on the origin, a point every `spacing` on each face, pushed along
// its outward normal by N(0, noise) (seed 1).
#include <random>

#include <aom/types.hpp>

namespace aom::test {

inline PointCloud noisyBox(const Eigen::Vector3f& size, float spacing, float noise) {
  std::mt19937 rng(1);
  std::normal_distribution<float> offset(0.0f, noise);
  PointCloud cloud;
  for (int axis = 0; axis < 3; ++axis)
    for (const float side : {-1.0f, 1.0f}) {
      const int u = (axis + 1) % 3, v = (axis + 2) % 3;
      for (float a = -size[u] / 2; a <= size[u] / 2; a += spacing)
        for (float b = -size[v] / 2; b <= size[v] / 2; b += spacing) {
          Eigen::Vector3f normal = Eigen::Vector3f::Zero(), p;
          normal[axis] = side;
          p[axis] = side * size[axis] / 2, p[u] = a, p[v] = b;
          cloud.xyz.push_back(p + offset(rng) * normal);
          cloud.normals.push_back(normal);
        }
    }
  return cloud;
}

}  // namespace aom::test
