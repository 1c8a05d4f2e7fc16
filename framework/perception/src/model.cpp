#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <numeric>
#include <sstream>

#include <pcl/filters/voxel_grid.h>
#include <pcl/kdtree/kdtree_flann.h>
#include <pcl/point_types.h>

#include <Eigen/Eigenvalues>

#include <aom/errors.hpp>
#include <aom/parallel.hpp>

#include "aom/perception/model.hpp"
#include "aom/perception/quality.hpp"
#include "neighbour_grid.hpp"

namespace aom::perception {

namespace {

pcl::PointCloud<pcl::PointXYZRGBNormal>::Ptr toPcl(const PointCloud& cloud) {
  pcl::PointCloud<pcl::PointXYZRGBNormal>::Ptr out(new pcl::PointCloud<pcl::PointXYZRGBNormal>);
  out->reserve(cloud.size());
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    pcl::PointXYZRGBNormal p;
    p.getVector3fMap() = cloud.xyz[i];
    if (cloud.hasColors()) p.r = cloud.rgb[i].r, p.g = cloud.rgb[i].g, p.b = cloud.rgb[i].b;
    p.getNormalVector3fMap() = cloud.hasNormals() ? cloud.normals[i] : Eigen::Vector3f::Zero();
    out->push_back(p);
  }
  return out;
}

PointCloud fromPcl(const pcl::PointCloud<pcl::PointXYZRGBNormal>& cloud, bool colors, bool normals) {
  PointCloud out;
  for (const auto& p : cloud) {
    out.xyz.push_back(p.getVector3fMap());
    if (colors) out.rgb.push_back({p.r, p.g, p.b});
    if (normals) {
      const Eigen::Vector3f n = p.getNormalVector3fMap();
      out.normals.push_back(n.norm() > 1e-6f ? n.normalized() : Eigen::Vector3f::UnitZ());
    }
  }
  return out;
}

}  // namespace

PointCloud transformed(const PointCloud& cloud, const Pose3& T) {
  PointCloud out = cloud;
  const Eigen::Affine3f Tf = T.cast<float>();
  for (auto& p : out.xyz) p = Tf * p;
  for (auto& n : out.normals) n = Tf.linear() * n;
  return out;
}

PointCloud fuseVoxelGrid(const std::vector<PointCloud>& clouds, double voxel) {
  if (!(voxel > 0.0)) throw InvalidInputError("fuseVoxelGrid: voxel must be > 0 m; got " + std::to_string(voxel));
  pcl::PointCloud<pcl::PointXYZRGBNormal>::Ptr all(new pcl::PointCloud<pcl::PointXYZRGBNormal>);
  bool colors = true, normals = true;
  for (const auto& cloud : clouds) {
    if (cloud.empty()) continue;
    colors &= cloud.hasColors();
    normals &= cloud.hasNormals();
    *all += *toPcl(cloud);
  }
  if (all->empty()) return {};
  // PCL's voxel grid averages every field, colour and normals included.
  pcl::VoxelGrid<pcl::PointXYZRGBNormal> grid;
  grid.setInputCloud(all);
  grid.setLeafSize(float(voxel), float(voxel), float(voxel));
  grid.setDownsampleAllData(true);
  pcl::PointCloud<pcl::PointXYZRGBNormal> fused;
  grid.filter(fused);
  return fromPcl(fused, colors, normals);
}

// Own first-order moving least squares: each point onto the plane of its
// Gaussian-weighted neighbours. PCL's MovingLeastSquares (order 1) is many
// times slower on the default run's model: this skips MLS's general polynomial
// machinery that order 1 does not need, and its radius searches run on
// NeighbourGrid, which is faster than KdTreeFLANN (aom-bench-model, smoothing).
PointCloud smoothSurface(const PointCloud& cloud, double radius, int polynomial_order, double max_normal_deg) {
  if (!(radius > 0.0) || cloud.size() < 10) return cloud;
  if (polynomial_order != 1)
    throw InvalidInputError("smoothSurface: only polynomial order 1 (planes) is implemented; got " +
                            std::to_string(polynomial_order));
  const NeighbourGrid grid(cloud.xyz, float(radius));
  PointCloud out = cloud;
  if (!out.hasNormals()) out.normals.assign(cloud.size(), Eigen::Vector3f::UnitZ());
  const double h2 = radius * radius / 4.0;  // Gaussian weight exp(-d² / h²), h = radius / 2
  const bool by_normal = cloud.hasNormals() && max_normal_deg < 180.0;
  const float min_cos = float(std::cos(std::clamp(max_normal_deg, 0.0, 180.0) * M_PI / 180.0));
  // Each point reads the input cloud only and writes its own output slot.
  parallelFor(cloud.size(), [&](std::size_t i) {
    thread_local std::vector<int> indices;
    thread_local std::vector<float> squared;
    indices.clear(), squared.clear();
    grid.forEachWithin(cloud.xyz[i], float(radius), [&](std::uint32_t j, float d2) {
      // only the neighbours on the point's own face
      if (by_normal && cloud.normals[j].dot(cloud.normals[i]) < min_cos) return;
      indices.push_back(int(j)), squared.push_back(d2);
    });
    if (indices.size() < 5) return;
    double total = 0;
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    for (std::size_t k = 0; k < indices.size(); ++k) {
      const double w = std::exp(-squared[k] / h2);
      mean += w * cloud.xyz[std::size_t(indices[k])].cast<double>();
      total += w;
    }
    mean /= total;
    Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
    for (std::size_t k = 0; k < indices.size(); ++k) {
      const Eigen::Vector3d d = cloud.xyz[std::size_t(indices[k])].cast<double>() - mean;
      covariance += std::exp(-squared[k] / h2) * d * d.transpose();
    }
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eigen(covariance);
    Eigen::Vector3d normal = eigen.eigenvectors().col(0);
    const Eigen::Vector3d p = cloud.xyz[i].cast<double>();
    out.xyz[i] = (p - normal.dot(p - mean) * normal).cast<float>();
    if (cloud.hasNormals() && normal.dot(cloud.normals[i].cast<double>()) < 0) normal = -normal;
    out.normals[i] = normal.cast<float>();
  });
  return out;
}

// PCL's StatisticalOutlierRemoval, rule for rule (k + 1 nearest with the
// point itself first, the mean of the k distances, the threshold mean +
// std_ratio x sample deviation, keep distance <= threshold), with the
// searches in parallel and on a grid (NeighbourGrid): PCL's filter is
// single-threaded, and with three calls a run on the fused model it is the
// largest framework phase when run that way (framework_seconds.merge).
// ModelFusion.StatisticalOutlierRemovalKeepsExactlyWhatPclKeeps compares the two.
PointCloud removeStatisticalOutliers(const PointCloud& cloud, int neighbours, double std_ratio) {
  if (int(cloud.size()) <= neighbours) return cloud;
  const std::size_t count = std::size_t(neighbours) + 1;
  const NeighbourGrid grid(cloud.xyz, NeighbourGrid::cellFor(cloud.xyz, count));
  std::vector<float> mean_distance(cloud.size(), 0.0f);
  parallelFor(cloud.size(), [&](std::size_t i) {
    thread_local std::vector<float> squared, scratch;
    grid.nearestSquared(cloud.xyz[i], count, squared, scratch);
    double sum = 0.0;
    for (std::size_t k = 1; k < squared.size(); ++k) sum += std::sqrt(squared[k]);
    mean_distance[i] = float(sum / neighbours);
  });
  double sum = 0.0, squares = 0.0;
  for (const float d : mean_distance) sum += d, squares += d * d;  // a float square, as PCL's
  const double n = double(cloud.size());
  const double threshold = sum / n + std_ratio * std::sqrt((squares - sum * sum / n) / (n - 1.0));
  PointCloud kept;
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    if (double(mean_distance[i]) > threshold) continue;
    kept.xyz.push_back(cloud.xyz[i]);
    if (cloud.hasColors()) kept.rgb.push_back(cloud.rgb[i]);
    if (cloud.hasNormals()) kept.normals.push_back(cloud.normals[i]);
  }
  return kept;
}

PointCloud removeLocalOutliers(const PointCloud& cloud, int neighbours, double std_ratio) {
  if (neighbours < 1) throw InvalidInputError("removeLocalOutliers: neighbours must be >= 1; got " + std::to_string(neighbours));
  const std::size_t n = cloud.size();
  if (int(n) <= neighbours) return cloud;
  pcl::PointCloud<pcl::PointXYZ>::Ptr points(new pcl::PointCloud<pcl::PointXYZ>);
  for (const auto& p : cloud.xyz) points->push_back({p.x(), p.y(), p.z()});
  pcl::KdTreeFLANN<pcl::PointXYZ> tree;
  tree.setInputCloud(points);
  const std::size_t k = std::size_t(neighbours);
  std::vector<int> nearest(n * k);  // each point's neighbours, itself excluded
  std::vector<double> spacing(n);   // mean distance to them
  parallelFor(n, [&](std::size_t i) {
    thread_local std::vector<int> indices;
    thread_local std::vector<float> squared;
    indices.assign(k + 1, 0);
    squared.assign(k + 1, 0.0f);
    const int found = tree.nearestKSearch(points->at(i), int(k + 1), indices, squared);
    double sum = 0.0;
    std::size_t used = 0;
    for (int j = 0; j < found && used < k; ++j) {
      if (std::size_t(indices[std::size_t(j)]) == i) continue;
      nearest[i * k + used++] = indices[std::size_t(j)];
      sum += std::sqrt(double(squared[std::size_t(j)]));
    }
    for (; used < k; ++used) nearest[i * k + used] = int(i);  // duplicates at one position: n <= k never reaches here
    spacing[i] = sum / double(k);
  });
  std::vector<double> ratio(n, 1.0);
  parallelFor(n, [&](std::size_t i) {
    thread_local std::vector<double> around;
    around.resize(k);
    for (std::size_t j = 0; j < k; ++j) around[j] = spacing[std::size_t(nearest[i * k + j])];
    std::nth_element(around.begin(), around.begin() + std::ptrdiff_t(k / 2), around.end());
    const double median = around[k / 2];
    ratio[i] = median > 0.0 ? spacing[i] / median : (spacing[i] > 0.0 ? std::numeric_limits<double>::infinity() : 1.0);
  });
  double sum = 0.0, sum2 = 0.0;
  std::size_t finite = 0;
  for (const double r : ratio)
    if (std::isfinite(r)) sum += r, sum2 += r * r, ++finite;
  const double mean = finite > 0 ? sum / double(finite) : 1.0;
  const double deviation = finite > 1 ? std::sqrt(std::max(0.0, (sum2 - double(finite) * mean * mean) / double(finite - 1))) : 0.0;
  const double threshold = mean + std_ratio * deviation;
  PointCloud out;
  for (std::size_t i = 0; i < n; ++i) {
    if (!(ratio[i] <= threshold)) continue;
    out.xyz.push_back(cloud.xyz[i]);
    if (cloud.hasColors()) out.rgb.push_back(cloud.rgb[i]);
    if (cloud.hasNormals()) out.normals.push_back(cloud.normals[i]);
    if (cloud.hasPixels()) out.pixel.push_back(cloud.pixel[i]);
  }
  return out;
}

QualityFigures computeQuality(const PointCloud& cloud, int k, double radius, std::size_t query_stride,
                              std::size_t threads) {
  QualityFigures figures;
  figures.k = k;
  figures.radius = radius;
  if (int(cloud.size()) <= k) return figures;
  query_stride = std::max<std::size_t>(1, query_stride);
  const std::size_t count = std::size_t(k) + 1;  // the first is the point itself
  const NeighbourGrid grid(cloud.xyz, NeighbourGrid::cellFor(cloud.xyz, count));
  const std::size_t queries = (cloud.size() + query_stride - 1) / query_stride;
  figures.mean_knn_distance.resize(queries);
  figures.neighbours_within.resize(queries);
  // K = 100 searches for every point: the loop's largest cost after the
  // frames themselves (on one core with PCL's kd-tree). The searches only
  // read the grid, so they run in parallel.
  parallelFor(queries, [&](std::size_t i) {
    thread_local std::vector<float> squared, scratch;
    const Eigen::Vector3f& p = cloud.xyz[i * query_stride];
    grid.nearestSquared(p, count, squared, scratch);
    double sum = 0.0;
    int within = 0;
    for (std::size_t j = 1; j < squared.size(); ++j) {
      sum += std::sqrt(double(squared[j]));
      within += std::sqrt(double(squared[j])) <= radius;
    }
    figures.mean_knn_distance[i] = sum / double(squared.size() - 1);
    // Beyond K neighbours, count the rest of the radius.
    if (within == k) within = int(grid.countWithin(p, float(radius))) - 1;
    figures.neighbours_within[i] = within;
  }, 256, threads);
  return figures;
}

double Histogram::mean() const {
  double sum = 0, n = 0;
  for (std::size_t i = 0; i < counts.size(); ++i) {
    sum += (lo + (double(i) + 0.5) * binWidth()) * double(counts[i]);
    n += double(counts[i]);
  }
  return n > 0 ? sum / n : 0.0;
}

Histogram histogram(const std::vector<double>& values, double lo, double hi, int bins) {
  if (!(hi > lo) || bins < 1) throw InvalidInputError("histogram: need hi > lo and bins >= 1");
  Histogram h{lo, hi, std::vector<std::size_t>(std::size_t(bins), 0)};
  for (const double v : values) {
    const int bin = std::clamp(int(std::floor((v - lo) / h.binWidth())), 0, bins - 1);
    ++h.counts[std::size_t(bin)];
  }
  return h;
}

void writeHistogramCsv(const std::string& path, const Histogram& before, const Histogram& after) {
  std::ofstream out(path);
  out << "bin_start,bin_end,before,after\n";
  for (std::size_t i = 0; i < before.counts.size(); ++i)
    out << before.lo + double(i) * before.binWidth() << ',' << before.lo + double(i + 1) * before.binWidth() << ','
        << before.counts[i] << ',' << (i < after.counts.size() ? after.counts[i] : 0) << '\n';
  if (!out) throw Error("cannot write " + path);
}

void writeHistogramSvg(const std::string& path, const Histogram& before, const Histogram& after, const std::string& title,
                       const std::string& x_label) {
  const double width = 640, height = 360, left = 60, right = 20, top = 40, bottom = 50;
  const std::size_t bins = before.counts.size();
  std::size_t peak = 1;
  for (std::size_t i = 0; i < bins; ++i) peak = std::max({peak, before.counts[i], i < after.counts.size() ? after.counts[i] : 0});
  const double bar = (width - left - right) / double(bins);
  std::ostringstream svg;
  svg << "<svg xmlns='http://www.w3.org/2000/svg' width='" << width << "' height='" << height
      << "' font-family='sans-serif' font-size='12'>\n<rect width='100%' height='100%' fill='white'/>\n"
      << "<text x='" << width / 2 << "' y='22' text-anchor='middle' font-size='14'>" << title << "</text>\n";
  const auto bars = [&](const Histogram& h, const char* colour, double shift) {
    for (std::size_t i = 0; i < bins && i < h.counts.size(); ++i) {
      const double bar_height = (height - top - bottom) * double(h.counts[i]) / double(peak);
      svg << "<rect x='" << left + double(i) * bar + shift * bar << "' y='" << height - bottom - bar_height << "' width='"
          << bar / 2 << "' height='" << bar_height << "' fill='" << colour << "'/>\n";
    }
  };
  bars(before, "#d95f02", 0.0);
  bars(after, "#1b9e77", 0.5);
  svg << "<line x1='" << left << "' y1='" << height - bottom << "' x2='" << width - right << "' y2='" << height - bottom
      << "' stroke='black'/>\n<line x1='" << left << "' y1='" << top << "' x2='" << left << "' y2='" << height - bottom
      << "' stroke='black'/>\n";
  for (int t = 0; t <= 4; ++t) {
    const double x = left + (width - left - right) * t / 4.0;
    svg << "<text x='" << x << "' y='" << height - bottom + 16 << "' text-anchor='middle'>"
        << before.lo + (before.hi - before.lo) * t / 4.0 << "</text>\n";
  }
  svg << "<text x='" << width / 2 << "' y='" << height - 10 << "' text-anchor='middle'>" << x_label << "</text>\n"
      << "<text x='15' y='" << height / 2 << "' transform='rotate(-90 15 " << height / 2
      << ")' text-anchor='middle'>points (max " << peak << ")</text>\n"
      << "<rect x='" << width - 190 << "' y='34' width='12' height='12' fill='#d95f02'/><text x='" << width - 172
      << "' y='45'>before loop optimisation</text>\n<rect x='" << width - 190
      << "' y='52' width='12' height='12' fill='#1b9e77'/><text x='" << width - 172 << "' y='63'>after</text>\n</svg>\n";
  std::ofstream out(path);
  out << svg.str();
  if (!out) throw Error("cannot write " + path);
}

std::vector<std::uint8_t> firstLoopLabels(const std::vector<Eigen::Vector3f>& model,
                                          const std::vector<std::vector<Eigen::Vector3f>>& loops, double radius) {
  if (!(radius > 0.0))
    throw InvalidInputError("firstLoopLabels: radius must be > 0 m; got " + std::to_string(radius));
  std::vector<std::uint8_t> label(model.size(), 0);
  for (std::size_t l = 0; l < loops.size(); ++l) {
    if (loops[l].empty()) continue;
    const NeighbourGrid grid(loops[l], float(radius));
    const auto tag = std::uint8_t(std::min<std::size_t>(l + 1, 255));
    parallelFor(model.size(), [&](std::size_t i) {
      if (label[i] == 0 && grid.countWithin(model[i], float(radius)) > 0) label[i] = tag;
    });
  }
  return label;
}

}  // namespace aom::perception
