// Organised PCD clouds (PCL io) into frames, and the intrinsics their grid gives.
#include <cmath>

#include <pcl/PCLPointCloud2.h>
#include <pcl/conversions.h>
#include <pcl/io/pcd_io.h>
#include <pcl/point_types.h>

#include <aom/errors.hpp>

#include "aom/scene/frame_sources.hpp"

namespace aom::scene {
namespace {

bool hasField(const pcl::PCLPointCloud2& cloud, const std::string& name) {
  for (const auto& f : cloud.fields)
    if (f.name == name) return true;
  return false;
}

std::string fieldNames(const pcl::PCLPointCloud2& cloud) {
  std::string names;
  for (const auto& f : cloud.fields) names += (names.empty() ? "" : " ") + f.name;
  return names;
}

/// Slope and intercept of y = a x + b by least squares, with the RMS residual.
struct Line {
  double slope = 0, intercept = 0, rms = 0;
};
Line fitLine(const std::vector<double>& x, const std::vector<double>& y) {
  const double n = double(x.size());
  double mx = 0, my = 0;
  for (std::size_t i = 0; i < x.size(); ++i) mx += x[i], my += y[i];
  mx /= n, my /= n;
  double sxy = 0, sxx = 0;
  for (std::size_t i = 0; i < x.size(); ++i) sxy += (x[i] - mx) * (y[i] - my), sxx += (x[i] - mx) * (x[i] - mx);
  Line line;
  line.slope = sxx > 0 ? sxy / sxx : 0.0;
  line.intercept = my - line.slope * mx;
  double r2 = 0;
  for (std::size_t i = 0; i < x.size(); ++i) r2 += std::pow(y[i] - (line.slope * x[i] + line.intercept), 2);
  line.rms = std::sqrt(r2 / n);
  return line;
}

}  // namespace

OrganisedCloud readOrganisedPcd(const std::string& path) {
  pcl::PCLPointCloud2 blob;
  if (pcl::io::loadPCDFile(path, blob) != 0)
    throw Error(path + ": not a readable PCD file (PCL's loadPCDFile failed); give an organised cloud as PCL's grabbers "
                "write it (FIELDS x y z rgb(a), WIDTH 640, HEIGHT 480)");
  if (!hasField(blob, "x") || !hasField(blob, "y") || !hasField(blob, "z"))
    throw Error(path + ": FIELDS " + fieldNames(blob) + " lack x y z; aom import needs the points' coordinates");
  if (blob.height <= 1)
    throw Error(path + ": an unorganised point cloud (WIDTH " + std::to_string(blob.width) + ", HEIGHT " +
                std::to_string(blob.height) + "): aom import needs an organised cloud, one point per pixel of the "
                "depth image (HEIGHT > 1, NaN where there is no return); export organised clouds or import the depth "
                "images (TIFF pairs, TUM folder) instead");
  OrganisedCloud cloud;
  cloud.path = path;
  cloud.width = int(blob.width);
  cloud.height = int(blob.height);
  cloud.has_colour = hasField(blob, "rgb") || hasField(blob, "rgba");
  const std::size_t n = std::size_t(cloud.width) * std::size_t(cloud.height);
  cloud.xyz.resize(n);
  cloud.rgb.assign(3 * n, 128);
  if (cloud.has_colour) {
    pcl::PointCloud<pcl::PointXYZRGB> points;
    pcl::fromPCLPointCloud2(blob, points);
    for (std::size_t i = 0; i < n; ++i) {
      cloud.xyz[i] = points[i].getVector3fMap();
      cloud.rgb[3 * i] = points[i].r, cloud.rgb[3 * i + 1] = points[i].g, cloud.rgb[3 * i + 2] = points[i].b;
    }
  } else {
    pcl::PointCloud<pcl::PointXYZ> points;
    pcl::fromPCLPointCloud2(blob, points);
    for (std::size_t i = 0; i < n; ++i) cloud.xyz[i] = points[i].getVector3fMap();
  }
  return cloud;
}

IntrinsicsFit fitIntrinsics(const OrganisedCloud& cloud) {
  std::vector<double> a, u, b, v;
  for (int row = 0; row < cloud.height; ++row)
    for (int col = 0; col < cloud.width; ++col) {
      const Eigen::Vector3f& p = cloud.xyz[std::size_t(row) * cloud.width + col];
      if (!p.allFinite() || p.z() <= 0.0f) continue;
      a.push_back(double(p.x()) / p.z()), u.push_back(col);
      b.push_back(double(p.y()) / p.z()), v.push_back(row);
    }
  if (a.size() < 100)
    throw Error(cloud.path + ": " + std::to_string(a.size()) + " points with depth (z > 0); the intrinsics need at least "
                "100: give them (--fx --fy --cx --cy or --intrinsics FILE)");
  const Line horizontal = fitLine(a, u), vertical = fitLine(b, v);
  IntrinsicsFit fit;
  fit.K.width = cloud.width, fit.K.height = cloud.height;
  fit.K.fx = horizontal.slope, fit.K.cx = horizontal.intercept;
  fit.K.fy = vertical.slope, fit.K.cy = vertical.intercept;
  fit.rms_px = std::hypot(horizontal.rms, vertical.rms);
  fit.points = a.size();
  if (fit.rms_px > 0.5 || fit.K.fx <= 0 || fit.K.fy <= 0)
    throw Error(cloud.path + ": the points are not a pinhole projection of the grid (u = fx x/z + cx fits with RMS " +
                std::to_string(fit.rms_px) + " px, more than 0.5 px; fx " + std::to_string(fit.K.fx) +
                "); give the intrinsics (--fx --fy --cx --cy or --intrinsics FILE)");
  return fit;
}

RgbdFrame frameFromCloud(const OrganisedCloud& cloud, const Intrinsics& K) {
  RgbdFrame frame;
  frame.intrinsics = K;
  frame.rgb = cloud.rgb;
  frame.depth.resize(cloud.xyz.size());
  for (std::size_t i = 0; i < cloud.xyz.size(); ++i) {
    const float z = cloud.xyz[i].z();
    frame.depth[i] = std::isfinite(z) && z > 0.0f ? z : NAN;
  }
  return frame;
}

}  // namespace aom::scene
