#pragma once
// The 8-connected region grown from one pixel of a width x height image, as
// the host's scene survey and the table_cluster segmenter both grow objects.
#include <cstdint>
#include <vector>

namespace aom {

/// Depth-first from `seed` (which the caller has marked as taken): `take(i)`
/// for each pixel as it leaves the stack, and for each of its 8 neighbours j
/// inside the image `joins(i, j)`, which returns true (and marks j, so that
/// it is not offered again) when j belongs to the region. `stack` is working
/// memory kept between calls. The order of `take` is fixed by the pixels alone.
template <class Joins, class Take>
void floodFill8(int width, int height, std::int32_t seed, std::vector<std::int32_t>& stack, Joins&& joins,
                Take&& take) {
  stack.assign(1, seed);
  while (!stack.empty()) {
    const std::int32_t i = stack.back();
    stack.pop_back();
    take(i);
    const int u = i % width, v = i / width;
    for (int dv = -1; dv <= 1; ++dv)
      for (int du = -1; du <= 1; ++du) {
        const int nu = u + du, nv = v + dv;
        if (nu < 0 || nv < 0 || nu >= width || nv >= height) continue;
        const std::int32_t j = nv * width + nu;
        if (joins(i, j)) stack.push_back(j);
      }
  }
}

}  // namespace aom
