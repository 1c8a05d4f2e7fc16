// The object library against analytic truth: generated shapes and their
// textures (what perception needs of them), the OBJ/PLY/STL loaders on files
// written here, and the YCB models from ../shared/data when they are present.
#include <gtest/gtest.h>

#include <aom/errors.hpp>

#include <unistd.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <set>
#include <string>
#include <vector>

#include "object_model.hpp"
#include "objects_image.hpp"
#include "physics.hpp"

namespace aom::sim {
namespace {

namespace fs = std::filesystem;

/// The message of the ConfigError that f throws (key "object"), or a note that it did not.
std::string configErrorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.key(), "object");
    return e.what();
  } catch (const std::exception& e) {
    return std::string("wrong exception type: ") + e.what();
  }
  return "no exception";
}

// ---------------------------------------------------------------- Texture::sample

Texture rowTexture(const std::vector<Rgb>& texels, int width, int height) {
  Texture t;
  t.width = width;
  t.height = height;
  for (const Rgb& c : texels) t.rgb.insert(t.rgb.end(), {c.r, c.g, c.b});
  return t;
}

TEST(TextureSample, InterpolatesBilinearlyBetweenTexelCentres) {
  const Texture t = rowTexture({{0, 0, 0}, {200, 100, 40}}, 2, 1);
  EXPECT_EQ(t.sample(0.25, 0.5), (Rgb{0, 0, 0}));        // centre of texel 0
  EXPECT_EQ(t.sample(0.75, 0.5), (Rgb{200, 100, 40}));   // centre of texel 1
  EXPECT_EQ(t.sample(0.5, 0.5), (Rgb{100, 50, 20}));     // half way
  EXPECT_EQ(t.sample(0.375, 0.5), (Rgb{50, 25, 10}));    // a quarter of the way
}

TEST(TextureSample, WrapsAroundInUAndV) {
  const Texture row = rowTexture({{0, 0, 0}, {40, 40, 40}, {80, 80, 80}, {200, 100, 0}}, 4, 1);
  EXPECT_EQ(row.sample(0.0, 0.5), (Rgb{100, 50, 0}));  // between the last and the first texel
  EXPECT_EQ(row.sample(1.125, 0.5), (Rgb{0, 0, 0}));
  EXPECT_EQ(row.sample(-0.875, 0.5), (Rgb{0, 0, 0}));
  EXPECT_EQ(row.sample(0.875 + 7, 0.5), (Rgb{200, 100, 0}));

  const Texture column = rowTexture({{10, 20, 30}, {250, 220, 90}}, 1, 2);  // row 0 is the top
  EXPECT_EQ(column.sample(0.5, 0.75), (Rgb{10, 20, 30}));
  EXPECT_EQ(column.sample(0.5, 0.25), (Rgb{250, 220, 90}));  // v = 0 is the bottom row
  EXPECT_EQ(column.sample(0.5, 0.0), (Rgb{130, 120, 60}));   // bottom edge blends with the top
  EXPECT_EQ(column.sample(0.5, -1.25), column.sample(0.5, 0.75));
}

TEST(TextureSample, EmptyTextureOrBadCoordinatesGiveBlack) {
  EXPECT_EQ(Texture{}.sample(0.5, 0.5), (Rgb{0, 0, 0}));
  const Texture t = rowTexture({{9, 9, 9}}, 1, 1);
  EXPECT_EQ(t.sample(std::nan(""), 0.5), (Rgb{0, 0, 0}));
  EXPECT_EQ(t.sample(1e300, -1e300), (Rgb{9, 9, 9}));
}

// ---------------------------------------------------------------- helpers for generated objects

/// A texture region in pixels (row 0 at the top).
struct PixelRect {
  int x0, y0, x1, y1;  // x1, y1 exclusive
  int width() const { return x1 - x0; }
  int height() const { return y1 - y0; }
};

/// The pixel rectangle covered by the UVs of triangles [first, first + count).
PixelRect uvRegion(const ObjectModel& m, std::size_t first, std::size_t count) {
  float u0 = 1, u1 = 0, v0 = 1, v1 = 0;
  for (std::size_t f = first; f < first + count; ++f) {
    for (std::int32_t i : m.mesh.faces[f]) {
      const Eigen::Vector2f& uv = m.mesh.uvs[std::size_t(i)];
      u0 = std::min(u0, uv.x()), u1 = std::max(u1, uv.x());
      v0 = std::min(v0, uv.y()), v1 = std::max(v1, uv.y());
    }
  }
  const int w = m.texture.width, h = m.texture.height;
  return {int(std::lround(u0 * w)), int(std::lround((1 - v1) * h)), int(std::lround(u1 * w)),
          int(std::lround((1 - v0) * h))};
}

/// The six face regions of a generated box (its triangles come in face order, two per face).
std::vector<PixelRect> boxFaceRegions(const ObjectModel& m) {
  std::vector<PixelRect> regions;
  for (std::size_t f = 0; f < 6; ++f) regions.push_back(uvRegion(m, 2 * f, 2));
  return regions;
}

Rgb texel(const Texture& t, int x, int y) {
  const std::size_t i = (std::size_t(y) * t.width + x) * 3;
  return {t.rgb[i], t.rgb[i + 1], t.rgb[i + 2]};
}

double luminance(const Rgb& c) { return 0.299 * c.r + 0.587 * c.g + 0.114 * c.b; }

double luminanceStddev(const Texture& t, const PixelRect& r) {
  double sum = 0, sum2 = 0;
  for (int y = r.y0; y < r.y1; ++y) {
    for (int x = r.x0; x < r.x1; ++x) {
      const double l = luminance(texel(t, x, y));
      sum += l, sum2 += l * l;
    }
  }
  const double n = double(r.width()) * r.height();
  return std::sqrt(std::max(0.0, sum2 / n - (sum / n) * (sum / n)));
}

/// Share of texels whose horizontal or vertical luminance step exceeds 40: edges and corners for keypoints.
double edgeFraction(const Texture& t, const PixelRect& r) {
  int edges = 0, total = 0;
  for (int y = r.y0; y + 1 < r.y1; ++y) {
    for (int x = r.x0; x + 1 < r.x1; ++x, ++total) {
      const double l = luminance(texel(t, x, y));
      edges += std::abs(l - luminance(texel(t, x + 1, y))) > 40 || std::abs(l - luminance(texel(t, x, y + 1))) > 40;
    }
  }
  return double(edges) / total;
}

void expectValidMesh(const ObjectModel& m) {
  ASSERT_FALSE(m.mesh.faces.empty()) << m.name;
  ASSERT_EQ(m.mesh.uvs.size(), m.mesh.positions.size()) << m.name;
  for (const auto& f : m.mesh.faces) {
    for (std::int32_t i : f) ASSERT_TRUE(i >= 0 && std::size_t(i) < m.mesh.positions.size()) << m.name;
  }
  for (const Eigen::Vector2f& uv : m.mesh.uvs) {
    ASSERT_TRUE(uv.x() >= 0 && uv.x() <= 1 && uv.y() >= 0 && uv.y() <= 1) << m.name << " uv " << uv.transpose();
  }
  EXPECT_FALSE(m.texture.empty()) << m.name;
  EXPECT_EQ(m.source, "generated");
}

/// For a convex object centred at the origin every triangle faces away from the centre.
void expectOutwardTriangles(const ObjectModel& m) {
  for (const auto& f : m.mesh.faces) {
    const Eigen::Vector3f a = m.mesh.positions[std::size_t(f[0])], b = m.mesh.positions[std::size_t(f[1])],
                          c = m.mesh.positions[std::size_t(f[2])];
    ASSERT_GT((b - a).cross(c - a).dot((a + b + c) / 3), 0.0f) << m.name << ": a triangle faces inwards";
  }
}

// ---------------------------------------------------------------- generated objects

TEST(GeneratedObjects, ListsTheFourNamesAndEachBuildsAValidMesh) {
  EXPECT_EQ(generatedObjectNames(),
            (std::vector<std::string>{"milk_box_blue", "soup_can", "spray_bottle", "cereal_box"}));
  for (const std::string& name : generatedObjectNames()) {
    const ObjectModel m = generateObject(name);
    EXPECT_EQ(m.name, name);
    expectValidMesh(m);
    EXPECT_FALSE(m.collision.empty()) << name;
    EXPECT_GT(m.default_mass_kg, 0.0) << name;
  }
}

TEST(GeneratedObjects, UnknownNameIsAConfigErrorListingTheKnownOnes) {
  EXPECT_EQ(configErrorOf([] { generateObject("teapot"); }),
            "object: unknown generated object 'teapot'; known: milk_box_blue, soup_can, spray_bottle, cereal_box, "
            "or mesh:PATH");
}

TEST(GeneratedObjects, AreDeterministicBitForBit) {
  for (const std::string& name : generatedObjectNames()) {
    const ObjectModel a = generateObject(name), b = generateObject(name);
    EXPECT_EQ(a.mesh.positions, b.mesh.positions) << name;
    EXPECT_EQ(a.mesh.uvs, b.mesh.uvs) << name;
    EXPECT_EQ(a.mesh.faces, b.mesh.faces) << name;
    EXPECT_EQ(a.texture.rgb, b.texture.rgb) << name;
    ASSERT_EQ(a.collision.size(), b.collision.size()) << name;
    for (std::size_t i = 0; i < a.collision.size(); ++i) {
      EXPECT_EQ(a.collision[i].points, b.collision[i].points) << name;
      EXPECT_EQ(a.collision[i].size, b.collision[i].size) << name;
    }
  }
}

TEST(GeneratedObjects, BuildWellUnder200Milliseconds) {
  for (const std::string& name : generatedObjectNames()) {
    const auto start = std::chrono::steady_clock::now();
    const ObjectModel m = generateObject(name);
    const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    std::cout << "[ timing   ] " << name << ": " << ms << " ms, " << m.mesh.faces.size() << " triangles, texture "
              << m.texture.width << "x" << m.texture.height << "\n";
    RecordProperty(name + "_ms", std::to_string(ms));
#ifdef NDEBUG
    EXPECT_LT(ms, 200.0) << name;  // only optimised builds promise this
#endif
  }
}

TEST(MilkBoxObject, BoundsAreExactlyTheBoxAndCollisionIsOneBox) {
  const ObjectModel m = generateObject("milk_box_blue");
  const Eigen::AlignedBox3f b = m.bounds();
  EXPECT_FLOAT_EQ(b.min().x(), -0.064f);
  EXPECT_FLOAT_EQ(b.max().x(), 0.064f);
  EXPECT_FLOAT_EQ(b.min().y(), -0.1285f);
  EXPECT_FLOAT_EQ(b.max().y(), 0.1285f);
  EXPECT_FLOAT_EQ(b.min().z(), -0.0595f);
  EXPECT_FLOAT_EQ(b.max().z(), 0.0595f);
  ASSERT_EQ(m.collision.size(), 1u);
  EXPECT_EQ(m.collision[0].shape, CollisionPart::Shape::Box);
  EXPECT_TRUE(m.collision[0].size.isApprox(Eigen::Vector3d(0.064, 0.1285, 0.0595)));
  EXPECT_TRUE(m.collision[0].T_O_P.isApprox(Pose3::Identity()));
  EXPECT_DOUBLE_EQ(m.default_mass_kg, 0.5);
}

TEST(MilkBoxObject, HasTwelveOutwardTrianglesWithUvsInTheUnitSquare) {
  const ObjectModel m = generateObject("milk_box_blue");
  EXPECT_EQ(m.mesh.faces.size(), 12u);
  expectValidMesh(m);
  expectOutwardTriangles(m);
}

TEST(MilkBoxObject, FaceRegionsKeepAMarginSoUvsNeverBleed) {
  const ObjectModel m = generateObject("milk_box_blue");
  const std::vector<PixelRect> regions = boxFaceRegions(m);
  constexpr int kMargin = 4;  // texels between any two faces' regions
  for (std::size_t i = 0; i < regions.size(); ++i) {
    // Each region has the face's size at ~2 texels per mm (the largest face is 128 x 257 mm).
    EXPECT_GE(regions[i].width(), 200);
    EXPECT_GE(regions[i].height(), 200);
    EXPECT_GE(regions[i].x0, 0);
    EXPECT_LE(regions[i].x1, m.texture.width);
    for (std::size_t j = i + 1; j < regions.size(); ++j) {
      const PixelRect &a = regions[i], &b = regions[j];
      const bool apart = a.x1 + kMargin <= b.x0 || b.x1 + kMargin <= a.x0 || a.y1 + kMargin <= b.y0 ||
                         b.y1 + kMargin <= a.y0;
      EXPECT_TRUE(apart) << "face regions " << i << " and " << j << " are closer than " << kMargin << " texels";
    }
  }
  // The top face is 128 x 257 mm: its region has that aspect ratio.
  const PixelRect top = regions[4];
  EXPECT_NEAR(double(top.height()) / top.width(), 257.0 / 128.0, 0.02);
}

TEST(MilkBoxObject, EveryFaceIsFeatureRichAndTheBoxIsMostlyBlue) {
  const ObjectModel m = generateObject("milk_box_blue");
  std::size_t blue = 0, total = 0;
  for (const PixelRect& r : boxFaceRegions(m)) {
    EXPECT_GT(luminanceStddev(m.texture, r), 25.0) << "a face region is too plain for keypoints";
    EXPECT_GT(edgeFraction(m.texture, r), 0.05) << "a face region has too few edges and corners";
    for (int y = r.y0; y < r.y1; ++y) {
      for (int x = r.x0; x < r.x1; ++x, ++total) {
        const Rgb c = texel(m.texture, x, y);
        blue += c.b > c.r + 20 && c.b > c.g;
      }
    }
  }
  EXPECT_GT(double(blue) / total, 0.6) << "the milk box should be mostly blue";
}

TEST(MilkBoxObject, FacesDifferFromEachOtherAndNoTwoPatchesRepeat) {
  const ObjectModel m = generateObject("milk_box_blue");
  const std::vector<PixelRect> regions = boxFaceRegions(m);
  // Faces compared over the common top-left crop: mean absolute difference of luminance.
  for (std::size_t i = 0; i < regions.size(); ++i) {
    for (std::size_t j = i + 1; j < regions.size(); ++j) {
      const int w = std::min(regions[i].width(), regions[j].width());
      const int h = std::min(regions[i].height(), regions[j].height());
      double diff = 0;
      for (int y = 0; y < h; ++y) {
        for (int x = 0; x < w; ++x) {
          diff += std::abs(luminance(texel(m.texture, regions[i].x0 + x, regions[i].y0 + y)) -
                           luminance(texel(m.texture, regions[j].x0 + x, regions[j].y0 + y)));
        }
      }
      EXPECT_GT(diff / (double(w) * h), 15.0) << "faces " << i << " and " << j << " look alike";
    }
  }
  // Textured 24 x 24 mm patches anywhere on the box are pairwise distinct, so
  // that a keypoint's neighbourhood identifies its place. Normalised cross
  // correlation: a repeated pattern (a plain band of stripes, a tiled motif)
  // scores ~1 whatever its contrast; distinct patches stay below 0.9 (two
  // patches each dominated by one large bright blob reach ~0.85).
  constexpr int kTile = 48;
  std::vector<std::vector<double>> tiles;
  for (const PixelRect& r : regions) {
    for (int y = r.y0; y + kTile <= r.y1; y += kTile) {
      for (int x = r.x0; x + kTile <= r.x1; x += kTile) {
        const double stddev = luminanceStddev(m.texture, {x, y, x + kTile, y + kTile});
        if (stddev < 12) continue;  // a plain patch has no keypoints to confuse
        std::vector<double> tile;
        for (int dy = 0; dy < kTile; ++dy) {
          for (int dx = 0; dx < kTile; ++dx) tile.push_back(luminance(texel(m.texture, x + dx, y + dy)));
        }
        double mean = 0;
        for (double l : tile) mean += l / tile.size();
        for (double& l : tile) l = (l - mean) / (stddev * kTile);  // unit norm
        tiles.push_back(std::move(tile));
      }
    }
  }
  EXPECT_GT(tiles.size(), 150u) << "too few textured patches";
  double most_similar = -1;
  for (std::size_t i = 0; i < tiles.size(); ++i) {
    for (std::size_t j = i + 1; j < tiles.size(); ++j) {
      double ncc = 0;
      for (std::size_t k = 0; k < tiles[i].size(); ++k) ncc += tiles[i][k] * tiles[j][k];
      most_similar = std::max(most_similar, ncc);
    }
  }
  EXPECT_LT(most_similar, 0.9) << "two patches of the texture look nearly the same";
}

TEST(SoupCanObject, IsACylinderOfRadius33mmAndHeight102mm) {
  const ObjectModel m = generateObject("soup_can");
  expectValidMesh(m);
  expectOutwardTriangles(m);
  const Eigen::AlignedBox3f b = m.bounds();
  for (int axis = 0; axis < 2; ++axis) {
    EXPECT_NEAR(b.min()[axis], -0.033, 1e-4);
    EXPECT_NEAR(b.max()[axis], 0.033, 1e-4);
  }
  EXPECT_NEAR(b.min().z(), -0.051, 1e-6);
  EXPECT_NEAR(b.max().z(), 0.051, 1e-6);
  for (const Eigen::Vector3f& p : m.mesh.positions) {
    const double r = std::hypot(p.x(), p.y());
    ASSERT_TRUE(r < 1e-7 || std::abs(r - 0.033) < 1e-6) << "vertex off the cylinder at radius " << r;
  }
  ASSERT_EQ(m.collision.size(), 1u);
  EXPECT_EQ(m.collision[0].shape, CollisionPart::Shape::Cylinder);
  EXPECT_NEAR(m.collision[0].size.x(), 0.033, 1e-9);
  EXPECT_NEAR(m.collision[0].size.y(), 0.051, 1e-9);
  EXPECT_DOUBLE_EQ(m.default_mass_kg, 0.35);
}

TEST(SoupCanObject, LabelIsRedAndWhiteAndDoesNotRepeatAroundTheCan) {
  const ObjectModel m = generateObject("soup_can");
  // The side's triangles come first: 64 segments x 2.
  const PixelRect label = uvRegion(m, 0, 128);
  EXPECT_NEAR(double(label.width()) / label.height(), 2 * M_PI * 33 / 102, 0.02);
  EXPECT_GT(luminanceStddev(m.texture, label), 40.0);
  std::size_t red = 0, white = 0, total = 0;
  for (int y = label.y0; y < label.y1; ++y) {
    for (int x = label.x0; x < label.x1; ++x, ++total) {
      const Rgb c = texel(m.texture, x, y);
      red += c.r > 150 && c.g < 80 && c.b < 80;
      white += c.r > 220 && c.g > 220 && c.b > 220;
    }
  }
  EXPECT_GT(double(red) / total, 0.3);
  EXPECT_GT(double(white) / total, 0.15);
  // Eight slices around the can: no two alike (the pose around the axis is observable).
  const int slice = label.width() / 8;
  for (int i = 0; i < 8; ++i) {
    for (int j = i + 1; j < 8; ++j) {
      double diff = 0;
      for (int y = label.y0; y < label.y1; ++y) {
        for (int x = 0; x < slice; ++x) {
          diff += std::abs(luminance(texel(m.texture, label.x0 + i * slice + x, y)) -
                           luminance(texel(m.texture, label.x0 + j * slice + x, y)));
        }
      }
      EXPECT_GT(diff / (double(slice) * label.height()), 8.0) << "label slices " << i << " and " << j;
    }
  }
}

TEST(SprayBottleObject, HasTheStatedSizeAndOneHullPartPerSubMesh) {
  const ObjectModel m = generateObject("spray_bottle");
  expectValidMesh(m);
  const Eigen::AlignedBox3f b = m.bounds();
  const Eigen::Vector3f size = b.sizes();
  EXPECT_GE(size.z(), 0.25f);
  EXPECT_LE(size.z(), 0.28f);
  EXPECT_NEAR(size.y(), 0.060, 1e-3);  // the body's diameter; head and trigger are narrower
  EXPECT_GT(size.x(), 0.070f);         // the nozzle points forward beyond the body
  EXPECT_LT(b.center().norm(), 1e-6f) << "the origin is the centre of the bounds";
  ASSERT_GE(m.collision.size(), 4u);
  std::size_t points = 0;
  std::set<std::array<float, 3>> vertices;
  for (const Eigen::Vector3f& p : m.mesh.positions) vertices.insert({p.x(), p.y(), p.z()});
  for (const CollisionPart& part : m.collision) {
    EXPECT_EQ(part.shape, CollisionPart::Shape::ConvexHull);
    EXPECT_GE(part.points.size(), 8u);
    for (const Eigen::Vector3f& p : part.points) {
      ASSERT_TRUE(vertices.count({p.x(), p.y(), p.z()})) << "a hull point is not a mesh vertex";
    }
    points += part.points.size();
  }
  EXPECT_EQ(points, m.mesh.positions.size()) << "the parts split the mesh's vertices between them";
  EXPECT_DOUBLE_EQ(m.default_mass_kg, 0.4);
}

TEST(SprayBottleObject, BodyRadiusFollowsTheLatheProfile) {
  const ObjectModel m = generateObject("spray_bottle");
  const float bottom = m.bounds().min().z();
  // Between 6 and 160 mm above the floor the body is a 30 mm cylinder and
  // nothing else is that low, so every vertex there is on it. The body part's
  // bounds give the axis (the bottle's origin is off-axis because of the nozzle).
  Eigen::AlignedBox3f body;
  for (const Eigen::Vector3f& p : m.collision[0].points) body.extend(p);
  const Eigen::Vector2f axis = body.center().head<2>();
  int checked = 0;
  for (const Eigen::Vector3f& p : m.mesh.positions) {
    const float z = p.z() - bottom;
    if (z < 0.0055f || z > 0.1605f) continue;
    EXPECT_NEAR((p.head<2>() - axis).norm(), 0.030, 1e-5);
    ++checked;
  }
  EXPECT_GT(checked, 40);
}

TEST(SprayBottleObject, SubMeshesAreClosedAndFaceOutwards) {
  const ObjectModel m = generateObject("spray_bottle");
  // The collision parts are the sub-meshes' vertex ranges, in order; a
  // triangle belongs to the range of its first corner. The signed volume
  // (divergence theorem) is the enclosed volume for a closed, outward-facing
  // surface and wrong or negative otherwise.
  std::vector<std::size_t> ends;
  for (const CollisionPart& part : m.collision) ends.push_back((ends.empty() ? 0 : ends.back()) + part.points.size());
  ASSERT_EQ(ends.size(), 5u);
  std::vector<double> volume(ends.size(), 0.0);
  for (const auto& f : m.mesh.faces) {
    const std::size_t group = std::size_t(std::upper_bound(ends.begin(), ends.end(), std::size_t(f[0])) - ends.begin());
    const Eigen::Vector3d a = m.mesh.positions[std::size_t(f[0])].cast<double>(),
                          b = m.mesh.positions[std::size_t(f[1])].cast<double>(),
                          c = m.mesh.positions[std::size_t(f[2])].cast<double>();
    volume[group] += a.dot(b.cross(c)) / 6.0;
  }
  // Body and neck close each other (the neck starts on the body's top ring):
  // about pi * 30^2 * 154 mm^3 of wall, plus foot, shoulder and neck.
  EXPECT_GT(volume[0] + volume[1], 4.5e-4);
  EXPECT_LT(volume[0] + volume[1], 6.0e-4);
  EXPECT_NEAR(volume[2], 0.044 * 0.030 * 0.040, 1e-8);  // the head box
  EXPECT_GT(volume[3], 0.0);                            // the nozzle
  EXPECT_NEAR(volume[4], 0.008 * 0.012 * 0.026, 1e-9);  // the trigger box
}

TEST(CerealBoxObject, BoundsAreTheBoxAndFacesHaveDifferentColours) {
  const ObjectModel m = generateObject("cereal_box");
  expectValidMesh(m);
  expectOutwardTriangles(m);
  const Eigen::AlignedBox3f b = m.bounds();
  EXPECT_TRUE(b.max().isApprox(Eigen::Vector3f(0.095f, 0.035f, 0.135f)));
  EXPECT_TRUE(b.min().isApprox(Eigen::Vector3f(-0.095f, -0.035f, -0.135f)));
  ASSERT_EQ(m.collision.size(), 1u);
  EXPECT_EQ(m.collision[0].shape, CollisionPart::Shape::Box);
  EXPECT_TRUE(m.collision[0].size.isApprox(Eigen::Vector3d(0.095, 0.035, 0.135)));
  EXPECT_DOUBLE_EQ(m.default_mass_kg, 0.45);
  std::vector<Eigen::Vector3d> means;
  for (const PixelRect& r : boxFaceRegions(m)) {
    EXPECT_GT(luminanceStddev(m.texture, r), 25.0);
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    for (int y = r.y0; y < r.y1; ++y) {
      for (int x = r.x0; x < r.x1; ++x) {
        const Rgb c = texel(m.texture, x, y);
        sum += Eigen::Vector3d(c.r, c.g, c.b);
      }
    }
    means.push_back(sum / (double(r.width()) * r.height()));
  }
  for (std::size_t i = 0; i < means.size(); ++i) {
    for (std::size_t j = i + 1; j < means.size(); ++j) {
      EXPECT_GT((means[i] - means[j]).norm(), 20.0) << "faces " << i << " and " << j << " have the same colours";
    }
  }
}

// ---------------------------------------------------------------- mesh files written here

class MeshFiles : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() / ("aom_objects_test_" + std::to_string(::getpid()) + "_" + info->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  fs::path write(const std::string& name, const std::string& content) const {
    const fs::path path = dir_ / name;
    fs::create_directories(path.parent_path());
    std::ofstream(path, std::ios::binary) << content;
    return path;
  }

  /// A w x h PNG: red at the top-left texel, blue elsewhere.
  void writePng(const std::string& name, int w, int h) const {
    Texture t;
    t.width = w;
    t.height = h;
    for (int i = 0; i < w * h; ++i) t.rgb.insert(t.rgb.end(), {std::uint8_t(i == 0 ? 255 : 0), 0, 255});
    fs::create_directories((dir_ / name).parent_path());
    ASSERT_TRUE(writeTextureImage(t, (dir_ / name).string()));
  }

  fs::path dir_;
};

// A unit square cut along its diagonal into two UV islands (corners 1 and 3 get
// two UVs each: a seam), a quad one unit above it written with negative
// indices, and a triangle whose (v, vt) pairs all occurred before.
const char* kSeamObj = R"(# test square
mtllib materials/square.mtl
v 0 0 0
v 1 0 0
v 1 1 0
v 0 1 0
vt 0 0
vt 0.5 0
vt 0.5 1
vt 0.5 0.5
vt 1 1
vt 1 0.5
vn 0 0 1
usemtl paper
f 1/1/1 2/2/1 3/3/1
f 1/4/1 3/5/1 4/6/1
v 0 0 1
v 1 0 1
v 1 1 1
v 0 1 1
f -4/-6 -3/-5 -2/-4 -1/-3
f 2/2/1 3/3/1 6/2
)";

TEST_F(MeshFiles, ObjUnweldsSeamsTriangulatesQuadsAndResolvesNegativeIndices) {
  write("square.obj", kSeamObj);
  write("materials/square.mtl", "newmtl paper\nKd 1 1 1\nmap_Kd textures/square.png \n");
  writePng("materials/textures/square.png", 8, 4);  // relative to the MTL's folder
  const ObjectModel m = loadMeshObject((dir_ / "square.obj").string());
  EXPECT_EQ(m.name, "square");
  EXPECT_EQ(m.source, (dir_ / "square.obj").string());
  EXPECT_DOUBLE_EQ(m.default_mass_kg, 0.3);
  EXPECT_EQ(m.mesh.positions.size(), 10u);  // 3 + 3 (seam) + 4 (quad) + 0 (all pairs seen)
  ASSERT_EQ(m.mesh.faces.size(), 5u);       // 1 + 1 + 2 + 1
  ASSERT_EQ(m.mesh.uvs.size(), m.mesh.positions.size());
  EXPECT_TRUE(m.mesh.colors.empty());
  ASSERT_EQ(m.texture.width, 8);
  ASSERT_EQ(m.texture.height, 4);
  EXPECT_EQ(texel(m.texture, 0, 0), (Rgb{255, 0, 255}));
  EXPECT_EQ(texel(m.texture, 1, 0), (Rgb{0, 0, 255}));
  // The origin corner appears twice, once per UV island.
  std::vector<Eigen::Vector2f> origin_uvs;
  for (std::size_t i = 0; i < m.mesh.positions.size(); ++i) {
    if (m.mesh.positions[i].isZero()) origin_uvs.push_back(m.mesh.uvs[i]);
  }
  EXPECT_EQ(origin_uvs, (std::vector<Eigen::Vector2f>{{0, 0}, {0.5f, 0.5f}}));
  // The quad's second triangle is its fan: corners 5, 7, 8 with vt 1, 3, 4.
  const auto& quad2 = m.mesh.faces[3];
  EXPECT_EQ(m.mesh.positions[std::size_t(quad2[0])], Eigen::Vector3f(0, 0, 1));
  EXPECT_EQ(m.mesh.positions[std::size_t(quad2[1])], Eigen::Vector3f(1, 1, 1));
  EXPECT_EQ(m.mesh.positions[std::size_t(quad2[2])], Eigen::Vector3f(0, 1, 1));
  EXPECT_EQ(m.mesh.uvs[std::size_t(quad2[2])], Eigen::Vector2f(0.5f, 0.5f));
  // The last triangle reuses vertices: the same (v, vt) pair is one vertex.
  EXPECT_EQ(m.mesh.faces[4][0], m.mesh.faces[0][1]);
  EXPECT_EQ(m.mesh.faces[4][2], m.mesh.faces[2][1]);
  // No coacd STL beside it: one hull of all (distinct) vertices.
  ASSERT_EQ(m.collision.size(), 1u);
  EXPECT_EQ(m.collision[0].shape, CollisionPart::Shape::ConvexHull);
  EXPECT_EQ(m.collision[0].points.size(), 8u);
}

TEST_F(MeshFiles, ObjAcceptsEveryCornerFormAndWorksWithoutMaterials) {
  write("forms.obj", "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvn 0 0 1\nf 1 2 3\r\nf 1//1 3//1 4//1\n");
  const ObjectModel m = loadMeshObject((dir_ / "forms.obj").string());
  EXPECT_EQ(m.mesh.positions.size(), 4u);
  EXPECT_EQ(m.mesh.faces.size(), 2u);
  EXPECT_TRUE(m.mesh.uvs.empty());
  EXPECT_TRUE(m.texture.empty());
}

TEST_F(MeshFiles, ObjWithSeveralTexturesUsesTheFirstUsedMaterial) {
  write("two.obj",
        "mtllib two.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 0 1\n"
        "usemtl second\nf 1/1 2/2 3/3\nusemtl first\nf 1/1 3/3 2/2\n");
  write("two.mtl", "newmtl first\nmap_Kd first.png\nnewmtl second\nmap_Kd second.png\n");
  writePng("first.png", 4, 4);
  writePng("second.png", 2, 6);
  const ObjectModel m = loadMeshObject((dir_ / "two.obj").string());
  EXPECT_EQ(m.texture.width, 2);
  EXPECT_EQ(m.texture.height, 6);
}

TEST_F(MeshFiles, TextureChannelsArriveAsRgb) {
  // A PPM is written byte by byte here, independent of OpenCV: red then blue.
  write("tex.ppm", std::string("P6\n2 1\n255\n") + std::string("\xff\x00\x00\x00\x00\xff", 6));
  write("c.obj", "mtllib c.mtl\nusemtl m\nv 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 0 1\nf 1/1 2/2 3/3\n");
  write("c.mtl", "newmtl m\nmap_Kd tex.ppm\n");
  const ObjectModel m = loadMeshObject((dir_ / "c.obj").string());
  EXPECT_EQ(m.texture.rgb, (std::vector<std::uint8_t>{255, 0, 0, 0, 0, 255}));
}

const char* kPlyHeaderAscii = R"(ply
format ascii 1.0
comment a coloured quad and a triangle
element vertex 5
property float x
property float y
property float z
property uchar red
property uchar green
property uchar blue
element face 2
property list uchar int vertex_indices
end_header
)";

TEST_F(MeshFiles, AsciiPlyWithColoursLoads) {
  write("quad.ply", std::string(kPlyHeaderAscii) +
                        "0 0 0 255 0 0\n1 0 0 0 255 0\n1 1 0 0 0 255\n0 1 0 255 255 255\n0.5 0.5 1 10 20 30\n"
                        "4 0 1 2 3\n3 0 1 4\n");
  const ObjectModel m = loadMeshObject((dir_ / "quad.ply").string());
  EXPECT_EQ(m.name, "quad");
  EXPECT_EQ(m.mesh.positions.size(), 5u);
  EXPECT_EQ(m.mesh.faces.size(), 3u);
  ASSERT_EQ(m.mesh.colors.size(), 5u);
  EXPECT_EQ(m.mesh.colors[1], (Rgb{0, 255, 0}));
  EXPECT_EQ(m.mesh.colors[4], (Rgb{10, 20, 30}));
  EXPECT_EQ(m.mesh.positions[4], Eigen::Vector3f(0.5f, 0.5f, 1.0f));
  EXPECT_TRUE(m.texture.empty());
  EXPECT_TRUE(m.mesh.uvs.empty());
  EXPECT_EQ((m.mesh.faces[1]), (std::array<std::int32_t, 3>{0, 2, 3}));
}

template <class T>
void append(std::string& bytes, T value) {
  char raw[sizeof(T)];
  std::memcpy(raw, &value, sizeof(T));
  bytes.append(raw, sizeof(T));
}

/// A binary PLY: double coordinates, an extra normal property, uint indices named
/// vertex_index, and an element the loader does not use.
std::string binaryPly(bool truncate) {
  std::string s =
      "ply\nformat binary_little_endian 1.0\nelement vertex 4\nproperty double x\nproperty double y\n"
      "property double z\nproperty float nx\nproperty uchar red\nproperty uchar green\nproperty uchar blue\n"
      "element face 1\nproperty list uchar uint vertex_index\nelement edge 1\nproperty int vertex1\n"
      "property int vertex2\nend_header\n";
  const double xyz[4][3] = {{0, 0, 0}, {0.1, 0, 0}, {0.1, 0.1, 0}, {0, 0.1, 0}};
  for (int v = 0; v < 4; ++v) {
    for (double c : xyz[v]) append(s, c);
    append(s, 0.0f);
    for (int c = 0; c < 3; ++c) append(s, std::uint8_t(v * 60 + c));
  }
  append(s, std::uint8_t(4));
  for (std::uint32_t i : {0u, 1u, 2u, 3u}) append(s, i);
  append(s, std::int32_t(0));
  append(s, std::int32_t(1));
  if (truncate) s.resize(s.size() - 20);
  return s;
}

TEST_F(MeshFiles, BinaryPlyWithColoursLoads) {
  write("bin.ply", binaryPly(false));
  const ObjectModel m = loadMeshObject((dir_ / "bin.ply").string());
  EXPECT_EQ(m.mesh.positions.size(), 4u);
  EXPECT_EQ(m.mesh.faces.size(), 2u);
  ASSERT_EQ(m.mesh.colors.size(), 4u);
  EXPECT_EQ(m.mesh.colors[2], (Rgb{120, 121, 122}));
  EXPECT_EQ(m.mesh.positions[2], Eigen::Vector3f(0.1f, 0.1f, 0.0f));
  EXPECT_TRUE(m.texture.empty());
}

/// A tetrahedron as ASCII STL.
std::string asciiStl() {
  const char* facets[4][3] = {{"0 0 0", "0 1 0", "1 0 0"},
                              {"0 0 0", "1 0 0", "0 0 1"},
                              {"0 0 0", "0 0 1", "0 1 0"},
                              {"1 0 0", "0 1 0", "0 0 1"}};
  std::string s = "solid part\n";
  for (const auto& facet : facets) {
    s += " facet normal 0 0 0\n  outer loop\n";
    for (const char* v : facet) s += std::string("   vertex ") + v + "\n";
    s += "  endloop\n endfacet\n";
  }
  return s + "endsolid part\n";
}

/// Two triangles sharing an edge as binary STL (whose header starts with "solid", as many do).
std::string binaryStl() {
  std::string s = "solid but binary";
  s.resize(80, ' ');
  append(s, std::uint32_t(2));
  const float triangles[2][9] = {{0, 0, 0, 2, 0, 0, 0, 2, 0}, {2, 0, 0, 2, 2, 0, 0, 2, 0}};
  for (const auto& t : triangles) {
    for (int i = 0; i < 3; ++i) append(s, 0.0f);  // normal
    for (float c : t) append(s, c);
    append(s, std::uint16_t(0));
  }
  return s;
}

TEST_F(MeshFiles, CoacdStlFilesBecomeHullPartsInNameOrder) {
  write("forms.obj", "v 0 0 0\nv 1 0 0\nv 1 1 0\nf 1 2 3\n");
  write("forms_coacd_1.stl", asciiStl());
  write("forms_coacd_0.stl", binaryStl());
  write("notes_coacd.txt", "not a part");
  const ObjectModel m = loadMeshObject((dir_ / "forms.obj").string());
  ASSERT_EQ(m.collision.size(), 2u);
  EXPECT_EQ(m.collision[0].points.size(), 4u);  // binary: 6 corners, 4 distinct
  EXPECT_EQ(m.collision[1].points.size(), 4u);  // ASCII tetrahedron
  for (const CollisionPart& part : m.collision) EXPECT_EQ(part.shape, CollisionPart::Shape::ConvexHull);
  EXPECT_EQ(m.collision[0].points.back(), Eigen::Vector3f(2, 2, 0));
}

TEST_F(MeshFiles, ErrorsNameTheFileAndTheFix) {
  const std::string missing = (dir_ / "nothing.obj").string();
  std::string message = configErrorOf([&] { loadMeshObject(missing); });
  EXPECT_NE(message.find("mesh file '" + missing + "' not found"), std::string::npos) << message;

  write("part.stl", asciiStl());
  message = configErrorOf([&] { loadMeshObject((dir_ / "part.stl").string()); });
  EXPECT_NE(message.find("extension '.stl'; supported are .obj"), std::string::npos) << message;
  EXPECT_NE(message.find(".ply"), std::string::npos) << message;

  write("points.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\n");
  message = configErrorOf([&] { loadMeshObject((dir_ / "points.obj").string()); });
  EXPECT_NE(message.find("points.obj' has no faces"), std::string::npos) << message;

  write("range.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 5\n");
  message = configErrorOf([&] { loadMeshObject((dir_ / "range.obj").string()); });
  EXPECT_NE(message.find("range.obj:4: v index 5 is out of range: 3 v entries"), std::string::npos) << message;

  write("negative.obj", "v 0 0 0\nv 1 0 0\nvt 0 0\nf -1/1 -2/1 -3/1\n");
  message = configErrorOf([&] { loadMeshObject((dir_ / "negative.obj").string()); });
  EXPECT_NE(message.find("negative.obj:4: v index -3 is out of range"), std::string::npos) << message;

  write("notex.obj", "mtllib notex.mtl\nusemtl m\nv 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nf 1/1 2/1 3/1\n");
  write("notex.mtl", "newmtl m\nmap_Kd missing.png\n");
  message = configErrorOf([&] { loadMeshObject((dir_ / "notex.obj").string()); });
  EXPECT_NE(message.find("texture image '" + (dir_ / "missing.png").string() + "' named by map_Kd at " +
                         (dir_ / "notex.mtl").string() + ":2 not found"),
            std::string::npos)
      << message;

  write("nomtl.obj", "mtllib absent.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
  message = configErrorOf([&] { loadMeshObject((dir_ / "nomtl.obj").string()); });
  EXPECT_NE(message.find("material library '" + (dir_ / "absent.mtl").string() + "'"), std::string::npos) << message;

  write("badtex.obj", "mtllib badtex.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nf 1/1 2/1 3/1\n");
  write("badtex.mtl", "newmtl m\nmap_Kd badtex.png\n");
  write("badtex.png", "this is not a PNG");
  message = configErrorOf([&] { loadMeshObject((dir_ / "badtex.obj").string()); });
  EXPECT_NE(message.find("cannot decode texture image"), std::string::npos) << message;

  write("number.obj", "v 0 0 0\nv 1,5 0 0\n");
  message = configErrorOf([&] { loadMeshObject((dir_ / "number.obj").string()); });
  EXPECT_NE(message.find("number.obj:2: cannot read '1,5'"), std::string::npos) << message;
}

TEST_F(MeshFiles, PlyAndStlErrorsNameTheFile) {
  write("range.ply", std::string(kPlyHeaderAscii) +
                         "0 0 0 1 2 3\n1 0 0 1 2 3\n1 1 0 1 2 3\n0 1 0 1 2 3\n0 0 1 1 2 3\n3 0 1 2\n3 0 1 9\n");
  std::string message = configErrorOf([&] { loadMeshObject((dir_ / "range.ply").string()); });
  EXPECT_NE(message.find("range.ply:20: face 1 uses vertex index 9, out of range: the file has 5 vertices"),
            std::string::npos)
      << message;

  write("cut.ply", binaryPly(true));
  message = configErrorOf([&] { loadMeshObject((dir_ / "cut.ply").string()); });
  EXPECT_NE(message.find("cut.ply' ends before all elements"), std::string::npos) << message;

  write("big.ply", "ply\nformat binary_big_endian 1.0\nend_header\n");
  message = configErrorOf([&] { loadMeshObject((dir_ / "big.ply").string()); });
  EXPECT_NE(message.find("big.ply:2: PLY format 'binary_big_endian' is not supported"), std::string::npos) << message;

  write("huge.ply", "ply\nformat ascii 1.0\nelement vertex 99999999999\nproperty float x\nend_header\n");
  message = configErrorOf([&] { loadMeshObject((dir_ / "huge.ply").string()); });
  EXPECT_NE(message.find("huge.ply:3: element count '99999999999' is more than the file's"), std::string::npos)
      << message;

  write("good.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
  write("good_coacd_0.stl", "\x01\x02garbage");
  message = configErrorOf([&] { loadMeshObject((dir_ / "good.obj").string()); });
  EXPECT_NE(message.find("collision STL '" + (dir_ / "good_coacd_0.stl").string() + "' is unreadable"),
            std::string::npos)
      << message;

  write("good_coacd_0.stl", "solid flat\n facet normal 0 0 1\n  outer loop\n   vertex 0 0 0\n   vertex 1 0 0\n"
                            "   vertex 0 1 0\n  endloop\n endfacet\nendsolid flat\n");
  message = configErrorOf([&] { loadMeshObject((dir_ / "good.obj").string()); });
  EXPECT_NE(message.find("good_coacd_0.stl' has 3 distinct vertices; a convex part needs at least 4"),
            std::string::npos)
      << message;
}

TEST_F(MeshFiles, DamagedFilesGiveConfigErrorsNeverCrashes) {
  // Valid files with random bytes overwritten and cut short: each load either
  // succeeds or throws a ConfigError, nothing else (run under ASan to see more).
  const std::vector<std::pair<std::string, std::string>> originals = {
      {"m.obj", kSeamObj},
      {"m.ply", std::string(kPlyHeaderAscii) + "0 0 0 1 2 3\n1 0 0 1 2 3\n1 1 0 1 2 3\n0 1 0 1 2 3\n0 0 1 1 2 3\n"
                                               "4 0 1 2 3\n3 0 1 4\n"},
      {"b.ply", binaryPly(false)}};
  write("materials/square.mtl", "newmtl paper\nmap_Kd textures/square.png\n");
  writePng("materials/textures/square.png", 4, 4);
  std::uint32_t state = 12345;
  auto random = [&state](std::size_t n) {
    state = state * 1664525u + 1013904223u;
    return std::size_t(state >> 8) % n;
  };
  static const char kBytes[] = "0123456789 -+/.\nfvte#\xff\x00";
  for (int trial = 0; trial < 300; ++trial) {
    const auto& [name, original] = originals[std::size_t(trial) % originals.size()];
    std::string bytes = original;
    for (int k = 0; k < 4; ++k) bytes[random(bytes.size())] = kBytes[random(sizeof(kBytes) - 1)];
    if (trial % 3 == 0) bytes.resize(random(bytes.size()));
    write(name, bytes);
    write("m_coacd_0.stl", trial % 5 == 0 ? binaryStl().substr(0, random(134)) : binaryStl());
    try {
      loadMeshObject((dir_ / name).string());
    } catch (const ConfigError&) {
    }
  }
}

// ---------------------------------------------------------------- YCB models (shared data)

fs::path sharedDataFolder() {
  if (const char* env = std::getenv("AOM_SHARED_DATA"); env && *env) return env;
  return fs::path(AOM_SOURCE_DIR) / ".." / "shared" / "data";
}

TEST(YcbMeshes, LoadWithTexturesCoacdPartsAndTheirKnownExtents) {
  const fs::path ycb = sharedDataFolder() / "ycb";
  if (!fs::is_directory(ycb)) {
    GTEST_SKIP() << "../shared/data absent: " << ycb << " not found (set AOM_SHARED_DATA to use the YCB models)";
  }
  const std::vector<std::pair<std::string, std::array<float, 3>>> models = {
      {"cracker_box", {72, 164, 213}},
      {"sugar_box", {49, 94, 175}},
      {"tomato_soup_can", {68, 68, 102}},
      {"mustard_bottle", {97, 67, 191}}};
  for (const auto& [name, extents_mm] : models) {
    const auto start = std::chrono::steady_clock::now();
    const ObjectModel m = loadMeshObject((ycb / name / "textured.obj").string());
    const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    std::cout << "[ timing   ] " << name << ": " << ms << " ms, " << m.mesh.positions.size() << " vertices\n";
    EXPECT_EQ(m.name, name);
    EXPECT_NEAR(double(m.mesh.faces.size()), 16384, 100) << name;
    EXPECT_GT(m.mesh.positions.size(), 8194u) << name << ": seams must be un-welded";
    EXPECT_EQ(m.mesh.uvs.size(), m.mesh.positions.size()) << name;
    EXPECT_EQ(m.texture.width, 1024) << name;
    EXPECT_EQ(m.texture.height, 1024) << name;
    EXPECT_GE(m.collision.size(), 2u) << name;
    for (const CollisionPart& part : m.collision) EXPECT_GE(part.points.size(), 4u) << name;
    std::array<float, 3> size{};
    for (int a = 0; a < 3; ++a) size[std::size_t(a)] = m.bounds().sizes()[a] * 1000.0f;
    std::array<float, 3> expected = extents_mm;
    std::sort(size.begin(), size.end());
    std::sort(expected.begin(), expected.end());
    for (std::size_t a = 0; a < 3; ++a) EXPECT_NEAR(size[a], expected[a], 5.0) << name << " axis " << a;
  }
}

// The YCB convex parts (18 vertices each) bulge up to 4.7 mm below the cracker
// box's scanned bottom; on them it rocked 8 deg and toppled when pushed. Fitted
// to the scan's own vertices, its parts make a bottom that it rests flat on.
TEST(YcbMeshes, CollisionPartsFollowTheScanSoTheCrackerBoxRestsOnItsBottom) {
  const fs::path mesh = sharedDataFolder() / "ycb" / "cracker_box" / "textured.obj";
  if (!fs::exists(mesh)) GTEST_SKIP() << "../shared/data absent: " << mesh << " not found (set AOM_SHARED_DATA)";
  ObjectModel m = loadMeshObject(mesh.string());
  float lowest_mesh = 1.0f, lowest_part = 1.0f;
  for (const auto& p : m.mesh.positions) lowest_mesh = std::min(lowest_mesh, p.z());
  for (const CollisionPart& part : m.collision) {
    EXPECT_LE(part.points.size(), 256u) << "a few hundred points at most: MuJoCo 2.2 let hulls of thousands sink";
    for (const auto& p : part.points) lowest_part = std::min(lowest_part, p.z());
  }
  EXPECT_GE(lowest_part, lowest_mesh - 1e-6f) << "no part reaches below the scan";
  // Dropped 10 deg tilted onto each side of its bottom, it comes to rest on it.
  for (const double sign : {1.0, -1.0}) {
    ObjectModel tilted = m;
    const Eigen::Matrix3f R = Eigen::AngleAxisf(float(sign * 10 * M_PI / 180), Eigen::Vector3f::UnitY()).toRotationMatrix();
    for (CollisionPart& part : tilted.collision)
      for (auto& p : part.points) p = R * p;
    for (auto& p : tilted.mesh.positions) p = R * p;
    PhysicsConfig config;
    config.object_mass = 0.411;
    config.gripper_park.translation() = Eigen::Vector3d(0.15, -0.55, 0.45);
    Physics physics(config, tilted);
    physics.advance(4.0);
    const Eigen::Vector3d up = physics.objectPose().linear() * R.cast<double>() * Eigen::Vector3d::UnitZ();
    EXPECT_LT(std::acos(std::clamp(up.z(), -1.0, 1.0)) * 180 / M_PI, 2.0) << "dropped tilted " << sign * 10 << " deg";
  }
}

}  // namespace
}  // namespace aom::sim
