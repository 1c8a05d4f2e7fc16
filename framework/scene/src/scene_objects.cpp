// Objects above the table plane: 8-connected pixels between min and max
// height whose neighbouring points are within `gap` of each other.
#include "aom/scene/scene_objects.hpp"

#include <algorithm>
#include <cmath>

#include <aom/flood_fill.hpp>

namespace aom::scene {
namespace {

struct Candidates {
  std::vector<Eigen::Vector3f> points;
  std::vector<std::uint8_t> above;
};

Candidates pixelsAbove(const RgbdFrame& frame, const TablePlane& plane, double min_height, double max_height) {
  const Intrinsics& K = frame.intrinsics;
  Candidates c{std::vector<Eigen::Vector3f>(K.pixelCount()), std::vector<std::uint8_t>(K.pixelCount(), 0)};
  for (int v = 0; v < K.height; ++v)
    for (int u = 0; u < K.width; ++u) {
      const std::size_t i = std::size_t(v) * K.width + u;
      const float z = frame.depth[i];
      if (!std::isfinite(z) || z <= 0.0f) continue;
      const Eigen::Vector3d p = K.backProject(u, v, z);
      const double h = plane.height(p);
      if (h < min_height || h > max_height) continue;
      c.points[i] = p.cast<float>();
      c.above[i] = 1;
    }
  return c;
}

SceneObject grow(const Intrinsics& K, const Candidates& c, std::vector<std::uint8_t>& seen, std::int32_t seed,
                 float gap2) {
  SceneObject object;
  std::vector<std::int32_t> stack;
  seen[std::size_t(seed)] = 1;
  floodFill8(
      K.width, K.height, seed, stack,
      [&](std::int32_t i, std::int32_t j) {
        if (!c.above[std::size_t(j)] || seen[std::size_t(j)]) return false;
        if ((c.points[std::size_t(j)] - c.points[std::size_t(i)]).squaredNorm() > gap2) return false;
        seen[std::size_t(j)] = 1;
        return true;
      },
      [&](std::int32_t i) { object.pixels.push_back(i); });
  std::sort(object.pixels.begin(), object.pixels.end());
  return object;
}

void describe(const Intrinsics& K, const Candidates& c, const TablePlane& plane, SceneObject& object) {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  Eigen::Vector2d px = Eigen::Vector2d::Zero();
  for (const auto i : object.pixels) {
    const Eigen::Vector3d p = c.points[std::size_t(i)].cast<double>();
    sum += p;
    px += Eigen::Vector2d(i % K.width, i / K.width);
    object.top_m = std::max(object.top_m, plane.height(p));
  }
  object.centroid_C = sum / double(object.pixels.size());
  object.centroid_px = px / double(object.pixels.size());
}

}  // namespace

std::vector<SceneObject> objectsAbovePlane(const RgbdFrame& frame, const TablePlane& plane, const ObjectSettings& settings,
                                           double* used_min_height) {
  const Intrinsics& K = frame.intrinsics;
  const double min_height = std::max(settings.min_height, 3.0 * plane.rms_mm * 1e-3);
  if (used_min_height != nullptr) *used_min_height = min_height;
  const Candidates c = pixelsAbove(frame, plane, min_height, settings.max_height);
  std::vector<std::uint8_t> seen(K.pixelCount(), 0);
  std::vector<SceneObject> objects;
  const float gap2 = float(settings.gap * settings.gap);
  for (std::int32_t seed = 0; seed < std::int32_t(K.pixelCount()); ++seed) {
    if (!c.above[std::size_t(seed)] || seen[std::size_t(seed)]) continue;
    SceneObject object = grow(K, c, seen, seed, gap2);
    if (int(object.pixels.size()) < settings.min_pixels) continue;
    describe(K, c, plane, object);
    objects.push_back(std::move(object));
  }
  std::stable_sort(objects.begin(), objects.end(),
                   [](const SceneObject& a, const SceneObject& b) { return a.pixels.size() > b.pixels.size(); });
  return objects;
}

}  // namespace aom::scene
