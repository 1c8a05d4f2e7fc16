// The generated objects: shapes built from boxes and lathe profiles, textures
// painted into one atlas per object. Everything is drawn from a fixed seed per
// object, so the same name always gives the same mesh and texture, bit for bit.
//
// The textures stand in for printed packaging: the perception pipeline needs
// SIFT/ORB keypoints that can be matched uniquely, so every face carries
// panels, stripes, a logo, text-like rows and marks of 2-30 mm laid out at
// random (nothing repeats, no two faces alike). 2 texels per mm is finer than
// what the camera resolves (~1.5 mm per pixel at 0.8 m).
#include <aom/errors.hpp>

#include <array>
#include <cmath>
#include <cstdint>
#include <string>
#include <utility>

#include <opencv2/imgproc.hpp>

#include "object_model.hpp"
#include "objects_builder.hpp"
#include "objects_paint.hpp"

namespace aom::sim {

namespace {
// floor without the libm call (the x86-64 baseline has no SSE4.1 round): the
// camera samples a texture for every pixel, and the libm call is a large
// share of that cost.
inline double fastFloor(double x) {
  const double truncated = double(static_cast<long long>(x));
  return truncated > x ? truncated - 1.0 : truncated;
}
}  // namespace

Rgb Texture::sample(double u, double v) const {
  if (empty() || rgb.size() < std::size_t(width) * height * 3 || !std::isfinite(u) || !std::isfinite(v)) return {};
  // Texel i covers [i, i + 1) in pixel units, its centre is at i + 0.5. Reducing
  // u and v to [0, 1) first keeps huge coordinates from overflowing the index.
  if (std::abs(u) > 1e15) u = std::fmod(u, 1.0);  // rare slow path: beyond long long range
  if (std::abs(v) > 1e15) v = std::fmod(v, 1.0);
  const double x = (u - fastFloor(u)) * width - 0.5;
  const double y = (1.0 - (v - fastFloor(v))) * height - 0.5;  // v = 0 is the bottom row
  const double x0 = fastFloor(x), y0 = fastFloor(y);
  const double fx = x - x0, fy = y - y0;
  // x0 lies in [-1, width - 1], so one conditional wraps it.
  const int xa = int(x0) < 0 ? width - 1 : int(x0), xb = int(x0) + 1 >= width ? 0 : int(x0) + 1;
  const int ya = int(y0) < 0 ? height - 1 : int(y0), yb = int(y0) + 1 >= height ? 0 : int(y0) + 1;
  const std::uint8_t* a = &rgb[(std::size_t(ya) * width + xa) * 3];
  const std::uint8_t* b = &rgb[(std::size_t(ya) * width + xb) * 3];
  const std::uint8_t* c = &rgb[(std::size_t(yb) * width + xa) * 3];
  const std::uint8_t* d = &rgb[(std::size_t(yb) * width + xb) * 3];
  const double wa = (1 - fx) * (1 - fy), wb = fx * (1 - fy), wc = (1 - fx) * fy, wd = fx * fy;
  const auto channel = [&](int k) { return std::uint8_t(wa * a[k] + wb * b[k] + wc * c[k] + wd * d[k] + 0.5); };
  return {channel(0), channel(1), channel(2)};
}

Eigen::AlignedBox3f ObjectModel::bounds() const {
  Eigen::AlignedBox3f box;  // empty until a point is added
  for (const Eigen::Vector3f& p : mesh.positions) box.extend(p);
  return box;
}

namespace {

using paint::AtlasLayout;
using paint::Palette;
using paint::Rng;

constexpr double kTexelsPerMm = 2.0;
constexpr int kAtlasMaxWidth = 1100;
constexpr int kAtlasPadding = 4;  // 8 texels between any two faces' UV rectangles
constexpr double kMm = 0.001;     // the recipes are in millimetres, the models in metres

int texels(double mm) { return int(std::ceil(mm * kTexelsPerMm)); }

/// The atlas image, a cv::Mat header writing straight into the texture's buffer.
struct Atlas {
  Texture texture;
  cv::Mat image;
  Atlas(const Atlas&) = delete;  // a copy's image would still draw into the original's buffer
  Atlas& operator=(const Atlas&) = delete;
  Atlas(const AtlasLayout& layout, const cv::Scalar& background) {
    texture.width = layout.width();
    texture.height = layout.height();
    texture.rgb.assign(std::size_t(texture.width) * texture.height * 3, 0);
    image = cv::Mat(texture.height, texture.width, CV_8UC3, texture.rgb.data());
    image.setTo(background);
  }
  cv::Mat region(const AtlasLayout& layout, int index) { return image(layout.padded(index)); }
  UvRect uv(const AtlasLayout& layout, int index) const {
    const cv::Rect r = layout.visible(index);
    return uvRectOfPixels(r.x, r.y, r.width, r.height, texture.width, texture.height);
  }
};

std::vector<LathePoint> toMetres(std::vector<LathePoint> profile_mm) {
  for (LathePoint& p : profile_mm) p = {p.r * kMm, p.z * kMm};
  return profile_mm;
}

Eigen::Isometry3d translation(double x_mm, double y_mm, double z_mm) {
  return Eigen::Isometry3d(Eigen::Translation3d(x_mm * kMm, y_mm * kMm, z_mm * kMm));
}

CollisionPart boxPart(const Eigen::Vector3d& half_extents) {
  CollisionPart part;
  part.shape = CollisionPart::Shape::Box;
  part.size = half_extents;
  return part;
}

// ---------------------------------------------------------------- boxes

/// A box of size_mm (x, y, z) centred at the origin, one packaging design per face.
ObjectModel makeBox(const std::string& name, const Eigen::Vector3d& size_mm, const std::array<Palette, 6>& faces,
                    std::uint32_t seed, double mass_kg) {
  AtlasLayout layout(kAtlasMaxWidth, kAtlasPadding);
  std::array<int, 6> region{};
  for (int f = 0; f < 6; ++f) {
    const FaceAxes axes = boxFaceAxes(BoxFace(f));
    region[f] = layout.add(texels(axes.right.cwiseAbs().dot(size_mm)), texels(axes.up.cwiseAbs().dot(size_mm)));
  }
  Atlas atlas(layout, faces[0].base);
  Rng rng(seed);
  std::array<UvRect, 6> uv;
  for (int f = 0; f < 6; ++f) {
    paint::paintPackagingFace(atlas.region(layout, region[f]), faces[f], kTexelsPerMm, rng);
    uv[f] = atlas.uv(layout, region[f]);
  }
  const Eigen::Vector3d half = size_mm * (0.5 * kMm);
  MeshBuilder builder;
  builder.addBox(Eigen::Isometry3d::Identity(), half, uv);

  ObjectModel model;
  model.name = name;
  model.source = "generated";
  model.mesh = std::move(builder.mesh());
  model.texture = std::move(atlas.texture);
  model.collision.push_back(boxPart(half));
  model.default_mass_kg = mass_kg;
  return model;
}

/// Blue packaging: shades of blue, bluish-white and navy print, a few white,
/// yellow and red accents (kept small so the box stays mostly blue).
Palette milkPalette(int face) {
  Palette p;
  p.base = cv::Scalar(28 + 4 * face, 88 + 5 * face, 190 - 3 * face);
  p.shades = {cv::Scalar(16, 60, 150), cv::Scalar(62, 132, 222), cv::Scalar(36, 112, 205), cv::Scalar(12, 42, 112),
              cv::Scalar(90, 160, 235)};
  p.inks = {cv::Scalar(232, 242, 255), cv::Scalar(8, 26, 82), cv::Scalar(180, 210, 250)};
  p.accents = {cv::Scalar(255, 255, 255), cv::Scalar(250, 208, 40), cv::Scalar(215, 38, 44), cv::Scalar(10, 30, 95)};
  return p;
}

/// Loud breakfast colours, a different base on every face.
Palette cerealPalette(int face) {
  static const cv::Scalar kBases[6] = {cv::Scalar(245, 196, 30), cv::Scalar(226, 60, 36), cv::Scalar(250, 140, 30),
                                       cv::Scalar(70, 160, 60),  cv::Scalar(150, 60, 160), cv::Scalar(240, 220, 170)};
  Palette p;
  p.base = kBases[face];
  p.shades = {kBases[(face + 1) % 6], kBases[(face + 3) % 6], cv::Scalar(255, 236, 150), cv::Scalar(120, 40, 20)};
  p.inks = {cv::Scalar(255, 255, 255), cv::Scalar(60, 30, 12), cv::Scalar(200, 20, 30), cv::Scalar(20, 40, 120)};
  p.accents = {cv::Scalar(220, 30, 40), cv::Scalar(30, 150, 60), cv::Scalar(255, 255, 255), cv::Scalar(40, 80, 200),
               cv::Scalar(255, 210, 0)};
  return p;
}

template <class Make>
std::array<Palette, 6> sixPalettes(Make make) {
  std::array<Palette, 6> palettes;
  for (int f = 0; f < 6; ++f) palettes[std::size_t(f)] = make(f);
  return palettes;
}

// Masses are assumptions (no real product is modelled): a 1 l carton half
// full, a 400 g tin without some content, an empty-ish spray bottle and a
// partly eaten cereal box. Configs override them per object.
ObjectModel milkBox() {
  return makeBox("milk_box_blue", {128, 257, 119}, sixPalettes(milkPalette), 0x6d696c6bu, 0.5);
}

ObjectModel cerealBox() {
  return makeBox("cereal_box", {190, 70, 270}, sixPalettes(cerealPalette), 0x63657265u, 0.45);
}

// ---------------------------------------------------------------- soup can

/// A red/white label: a red upper band with a white title, a white band with
/// red small print and a logo, a red lower band, thin gold lines between.
void paintSoupLabel(cv::Mat image, Rng& rng) {
  const cv::Scalar red(196, 24, 32), white(246, 244, 238), gold(212, 172, 70), dark(40, 20, 20);
  const int h = image.rows, w = image.cols;
  const int white_top = int(h * 0.36), white_bottom = int(h * 0.78);
  image.setTo(red);
  cv::rectangle(image, cv::Rect(0, white_top, w, white_bottom - white_top), white, cv::FILLED);
  for (int y : {white_top, white_bottom}) {
    paint::drawStripes(image, cv::Rect(0, y - 3, w, 6), false, 1.0, 3.0, gold, white, rng);
  }
  const double px = kTexelsPerMm;
  paint::drawTextRows(image, cv::Rect(int(w * 0.05), int(h * 0.04), int(w * 0.5), int(h * 0.28)), 11 * px, white, rng);
  paint::drawTextRows(image, cv::Rect(int(w * 0.6), int(h * 0.06), int(w * 0.35), int(h * 0.25)), 4 * px, white, rng);
  paint::drawTextRows(image, cv::Rect(int(w * 0.3), white_top + 8, int(w * 0.65), white_bottom - white_top - 16),
                      3.5 * px, red, rng);
  paint::drawLogo(image, {w * 0.15, (white_top + white_bottom) / 2.0}, 15 * px, gold, white, rng);
  paint::drawTextRows(image, cv::Rect(int(w * 0.1), white_bottom + 8, int(w * 0.8), h - white_bottom - 10), 3 * px,
                      white, rng);
  paint::drawMarks(image, 40, 2 * px, 14 * px, {white, dark, gold, red}, rng);
}

ObjectModel soupCan() {
  constexpr double kRadiusMm = 33, kHeightMm = 102, kPi = 3.14159265358979323846;
  constexpr int kSegments = 64;
  AtlasLayout layout(kAtlasMaxWidth, kAtlasPadding);
  const int label = layout.add(texels(2 * kPi * kRadiusMm), texels(kHeightMm));
  const int lid = layout.add(texels(2 * kRadiusMm), texels(2 * kRadiusMm));
  const int bottom = layout.add(texels(2 * kRadiusMm), texels(2 * kRadiusMm));
  Atlas atlas(layout, cv::Scalar(150, 150, 155));
  Rng rng(0x736f7570u);
  paintSoupLabel(atlas.region(layout, label), rng);
  paint::paintMetalCap(atlas.region(layout, lid), kTexelsPerMm, rng);
  paint::paintMetalCap(atlas.region(layout, bottom), kTexelsPerMm, rng);

  const UvRect lid_uv = atlas.uv(layout, lid), bottom_uv = atlas.uv(layout, bottom);
  MeshBuilder builder;
  builder.addLathe(Eigen::Isometry3d::Identity(), toMetres({{kRadiusMm, -kHeightMm / 2}, {kRadiusMm, kHeightMm / 2}}),
                   kSegments, atlas.uv(layout, label), &bottom_uv, &lid_uv);

  ObjectModel model;
  model.name = "soup_can";
  model.source = "generated";
  model.mesh = std::move(builder.mesh());
  model.texture = std::move(atlas.texture);
  CollisionPart can;
  can.shape = CollisionPart::Shape::Cylinder;
  can.size = {kRadiusMm * kMm, kHeightMm / 2 * kMm, 0.0};
  model.collision.push_back(can);
  model.default_mass_kg = 0.35;
  return model;
}

// ---------------------------------------------------------------- spray bottle

/// Bottle body profile (mm, z from the floor): a rounded foot, a straight
/// wall, a quarter-ellipse shoulder that narrows to the neck. Convex, so the
/// body's convex hull is the body itself.
std::vector<LathePoint> sprayBodyProfile() {
  std::vector<LathePoint> profile = {{26, 0}, {28.5, 1}, {29.6, 3}, {30, 6}, {30, 160}};
  constexpr double kPi = 3.14159265358979323846;
  for (int k = 1; k <= 8; ++k) {
    const double t = k / 8.0 * kPi / 2;
    profile.push_back({12 + 18 * std::cos(t), 160 + 36 * std::sin(t)});
  }
  return profile;  // ends at (12, 196), where the neck starts
}

/// Body colour with a wrap-around label covering part of the circumference.
void paintSprayBody(cv::Mat image, const std::vector<LathePoint>& profile_mm, Rng& rng) {
  const cv::Scalar teal(38, 168, 150);
  image.setTo(teal);
  // Moulding marks and printed small text on the back keep the plastic outside
  // the label trackable while the bottle turns.
  paint::drawMarks(image, 70, 1.5 * kTexelsPerMm, 8 * kTexelsPerMm,
                   {cv::Scalar(20, 120, 108), cv::Scalar(90, 205, 190), cv::Scalar(235, 240, 230)}, rng);
  // The label spans z = 35..140 mm; find those heights on the unrolled side.
  const std::vector<double> arc = profileArcLengths(profile_mm);
  auto row_at_z = [&](double z) {  // the straight wall starts at profile point 3 (z = 6)
    const double s = arc[3] + (z - profile_mm[3].z);
    return kAtlasPadding + int((image.rows - 2 * kAtlasPadding) * (1.0 - s / arc.back()));
  };
  const int top = row_at_z(140), bottom = row_at_z(35);
  const cv::Rect label(int(image.cols * 0.08), top, int(image.cols * 0.6), bottom - top);
  Palette palette;
  palette.base = cv::Scalar(248, 248, 240);
  palette.shades = {cv::Scalar(225, 240, 250), cv::Scalar(255, 236, 200), cv::Scalar(235, 235, 225)};
  palette.inks = {cv::Scalar(20, 60, 140), cv::Scalar(30, 30, 30), cv::Scalar(200, 30, 60)};
  palette.accents = {cv::Scalar(20, 120, 200), cv::Scalar(230, 60, 40), cv::Scalar(40, 160, 80)};
  paint::paintPackagingFace(image(label), palette, kTexelsPerMm, rng);
  const cv::Rect back(int(image.cols * 0.74), row_at_z(125), int(image.cols * 0.22), row_at_z(60) - row_at_z(125));
  paint::drawTextRows(image, back, 3 * kTexelsPerMm, cv::Scalar(240, 245, 240), rng);
}

/// The trigger head's plastic: white with a few darker marks and embossed text.
void paintSprayPlastic(cv::Mat image, Rng& rng) {
  image.setTo(cv::Scalar(236, 236, 230));
  paint::drawTextRows(image, cv::Rect(8, 8, image.cols - 16, image.rows / 3), 3 * kTexelsPerMm,
                      cv::Scalar(190, 190, 186), rng);
  paint::drawMarks(image, 30, 1.5 * kTexelsPerMm, 8 * kTexelsPerMm,
                   {cv::Scalar(60, 90, 170), cv::Scalar(200, 200, 196), cv::Scalar(150, 150, 150)}, rng);
}

ObjectModel sprayBottle() {
  constexpr double kPi = 3.14159265358979323846;
  constexpr int kSegments = 48;
  const std::vector<LathePoint> body_mm = sprayBodyProfile();
  const std::vector<LathePoint> neck_mm = {{12, 196}, {14, 198}, {14, 203}, {12, 205}, {12, 224}};
  const std::vector<LathePoint> nozzle_mm = {{5.5, 0}, {5.5, 14}, {4.2, 18}, {3.5, 22}};

  AtlasLayout layout(kAtlasMaxWidth, kAtlasPadding);
  const int body = layout.add(texels(2 * kPi * 30), texels(profileArcLengths(body_mm).back()));
  const int foot = layout.add(texels(52), texels(52));
  const int neck = layout.add(texels(2 * kPi * 14), texels(profileArcLengths(neck_mm).back()));
  const int plastic = layout.add(160, 160);
  Atlas atlas(layout, cv::Scalar(38, 168, 150));
  Rng rng(0x73707279u);
  paintSprayBody(atlas.region(layout, body), body_mm, rng);
  atlas.region(layout, foot).setTo(cv::Scalar(30, 150, 134));
  paintSprayPlastic(atlas.region(layout, neck), rng);
  paintSprayPlastic(atlas.region(layout, plastic), rng);
  const UvRect foot_uv = atlas.uv(layout, foot), plastic_uv = atlas.uv(layout, plastic);
  std::array<UvRect, 6> plastic_faces;
  plastic_faces.fill(plastic_uv);

  // Each sub-mesh is a vertex range: body, neck, head, nozzle, trigger.
  MeshBuilder builder;
  std::vector<std::size_t> ends;
  builder.addLathe(Eigen::Isometry3d::Identity(), toMetres(body_mm), kSegments, atlas.uv(layout, body), &foot_uv,
                   nullptr);
  ends.push_back(builder.vertexCount());
  builder.addLathe(Eigen::Isometry3d::Identity(), toMetres(neck_mm), kSegments / 2, atlas.uv(layout, neck), nullptr,
                   &plastic_uv);  // the neck's top cap hides inside the head
  ends.push_back(builder.vertexCount());
  builder.addBox(translation(4, 0, 242), Eigen::Vector3d(22, 15, 20) * kMm, plastic_faces);
  ends.push_back(builder.vertexCount());
  const Eigen::Isometry3d nozzle_pose = translation(26, 0, 252) * Eigen::AngleAxisd(kPi / 2, Eigen::Vector3d::UnitY());
  builder.addLathe(nozzle_pose, toMetres(nozzle_mm), kSegments / 2, plastic_uv, &plastic_uv, &plastic_uv);
  ends.push_back(builder.vertexCount());
  const Eigen::Isometry3d trigger_pose = translation(31, 0, 212) * Eigen::AngleAxisd(-0.26, Eigen::Vector3d::UnitY());
  builder.addBox(trigger_pose, Eigen::Vector3d(4, 6, 13) * kMm, plastic_faces);
  ends.push_back(builder.vertexCount());

  // The object frame's origin is the centre of the bounds (the head and nozzle make it off-axis).
  const Eigen::AlignedBox3f box = [&] {
    Eigen::AlignedBox3f b;
    for (const Eigen::Vector3f& p : builder.mesh().positions) b.extend(p);
    return b;
  }();
  builder.translate(-box.center());

  ObjectModel model;
  model.name = "spray_bottle";
  model.source = "generated";
  std::size_t first = 0;
  for (std::size_t end : ends) {
    model.collision.push_back(builder.hullPart(first, end));
    first = end;
  }
  model.mesh = std::move(builder.mesh());
  model.texture = std::move(atlas.texture);
  model.default_mass_kg = 0.4;
  return model;
}

}  // namespace

const std::vector<std::string>& generatedObjectNames() {
  static const std::vector<std::string> kNames = {"milk_box_blue", "soup_can", "spray_bottle", "cereal_box"};
  return kNames;
}

ObjectModel generateObject(const std::string& name) {
  if (name == "milk_box_blue") return milkBox();
  if (name == "soup_can") return soupCan();
  if (name == "spray_bottle") return sprayBottle();
  if (name == "cereal_box") return cerealBox();
  throw ConfigError("object", "unknown generated object '" + name +
                                  "'; known: milk_box_blue, soup_can, spray_bottle, cereal_box, or mesh:PATH");
}

}  // namespace aom::sim
