#pragma once
// A table-top scene rendered exactly (no noise) for the tests of aom import and
// the table plane: the plane z = 0 of the table frame and an axis-aligned box
// standing on it, seen by a pinhole camera; written as a TUM RGB-D folder or
// as ASCII PCD clouds. Everything is computed here, so the truth is known.
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <opencv2/imgcodecs.hpp>

#include <aom/types.hpp>

namespace aom::test {

struct SyntheticScene {
  Intrinsics K{64 * 10, 48 * 10, 525.0, 525.0, 319.5, 239.5};
  Pose3 T_W_C = Pose3::Identity();
  Eigen::Vector3d box_min{-0.05, -0.04, 0.0}, box_max{0.05, 0.04, 0.12};

  /// Camera `height` m above the table, `distance` m back along -x, looking at the origin.
  static SyntheticScene looking(double height, double distance) {
    SyntheticScene s;
    s.T_W_C = lookAt(Eigen::Vector3d(-distance, 0.0, height), Eigen::Vector3d::Zero());
    return s;
  }

  /// Depth along the optical axis at pixel (u, v) and whether the ray hit the box.
  double depthAt(int u, int v, bool* on_box = nullptr) const {
    const Eigen::Vector3d ray_C = K.backProject(u, v, 1.0);
    const Eigen::Vector3d o = T_W_C.translation(), d = T_W_C.linear() * ray_C;
    double t_near = -INFINITY, t_far = INFINITY;
    for (int i = 0; i < 3; ++i) {
      const double a = (box_min[i] - o[i]) / d[i], b = (box_max[i] - o[i]) / d[i];
      t_near = std::max(t_near, std::min(a, b)), t_far = std::min(t_far, std::max(a, b));
    }
    const bool box = t_near <= t_far && t_far > 0;
    const double t_table = d.z() < 0 ? -o.z() / d.z() : INFINITY;
    if (on_box) *on_box = box && t_near < t_table;
    return box && t_near < t_table ? t_near : t_table;  // t along a ray of z = 1 is the depth
  }

  RgbdFrame frame() const {
    RgbdFrame f;
    f.intrinsics = K;
    f.T_W_C = T_W_C;
    for (int v = 0; v < K.height; ++v)
      for (int u = 0; u < K.width; ++u) {
        bool box = false;
        const double z = depthAt(u, v, &box);
        f.depth.push_back(std::isfinite(z) && z < 8.0 ? float(z) : NAN);
        const std::uint8_t shade = std::uint8_t(100 + (u * 7 + v * 13) % 60);  // texture for the feature matchers
        f.rgb.insert(f.rgb.end(), box ? std::initializer_list<std::uint8_t>{std::uint8_t(150 + shade / 2), 40, 40}
                                      : std::initializer_list<std::uint8_t>{shade, shade, std::uint8_t(shade / 2)});
      }
    return f;
  }

  /// A TUM RGB-D folder of `frames` identical frames: rgb/, depth/ (16-bit, 5000 per metre), rgb.txt, depth.txt
  /// with the depth stamps 10 ms after the colour ones.
  void writeTum(const std::filesystem::path& folder, int frames, bool with_depth_list = true) const {
    namespace fs = std::filesystem;
    fs::create_directories(folder / "rgb");
    fs::create_directories(folder / "depth");
    const RgbdFrame f = frame();
    cv::Mat rgb(K.height, K.width, CV_8UC3), depth(K.height, K.width, CV_16U);
    for (std::size_t i = 0; i < K.pixelCount(); ++i) {
      rgb.data[3 * i] = f.rgb[3 * i + 2], rgb.data[3 * i + 1] = f.rgb[3 * i + 1], rgb.data[3 * i + 2] = f.rgb[3 * i];
      depth.ptr<std::uint16_t>()[i] = std::isfinite(f.depth[i]) ? std::uint16_t(std::lround(f.depth[i] * 5000.0)) : 0;
    }
    std::ofstream rgb_list(folder / "rgb.txt"), depth_list;
    if (with_depth_list) depth_list.open(folder / "depth.txt");
    rgb_list << "# color images\n# file: 'synthetic'\n# timestamp filename\n";
    for (int i = 0; i < frames; ++i) {
      const std::string name = std::to_string(1305031102 + i) + ".100000.png";
      cv::imwrite((folder / "rgb" / name).string(), rgb);
      cv::imwrite((folder / "depth" / name).string(), depth);
      rgb_list << 1305031102 + i << ".100000 rgb/" << name << "\n";
      if (with_depth_list) depth_list << 1305031102 + i << ".110000 depth/" << name << "\n";
    }
  }
};

/// An ASCII PCD of the given points (x y z rgb), WIDTH x HEIGHT as given.
inline void writeAsciiPcd(const std::filesystem::path& path, int width, int height,
                          const std::vector<Eigen::Vector3f>& points) {
  std::ofstream out(path);
  out << "# .PCD v0.7 - Point Cloud Data file format\nVERSION 0.7\nFIELDS x y z rgb\nSIZE 4 4 4 4\nTYPE F F F F\n"
         "COUNT 1 1 1 1\nWIDTH "
      << width << "\nHEIGHT " << height << "\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS " << points.size() << "\nDATA ascii\n";
  for (const auto& p : points) out << p.x() << " " << p.y() << " " << p.z() << " 4.2108e+06\n";
}

/// The scene as an organised cloud at a smaller size (width x height pixels of a camera with f = width).
inline std::vector<Eigen::Vector3f> projectiveCloud(int width, int height) {
  std::vector<Eigen::Vector3f> points;
  for (int v = 0; v < height; ++v)
    for (int u = 0; u < width; ++u) {
      const double z = 1.0 + 0.002 * v;
      points.emplace_back(float((u - width / 2.0) * z / width), float((v - height / 2.0) * z / width), float(z));
    }
  return points;
}

}  // namespace aom::test
