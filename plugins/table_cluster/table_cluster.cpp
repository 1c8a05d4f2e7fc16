// table_cluster: depth -> table-frame points -> crop to the workspace above
// the table -> Euclidean clusters (PCL) -> the cluster nearest the object's
// last position, with normals, colours, pixel indices and an image mask.
#include <cmath>
#include <sstream>

#include <Eigen/Eigenvalues>
#include <pcl/features/normal_3d.h>
#include <pcl/kdtree/kdtree_flann.h>
#include <pcl/point_types.h>
#include <pcl/search/kdtree.h>
#include <pcl/segmentation/extract_clusters.h>

#include <aom/flood_fill.hpp>
#include <aom/parallel.hpp>
#include <aom/segmenter.hpp>

namespace aom::table_cluster {
namespace {

class TableCluster final : public Segmenter {
 public:
  static constexpr const char* kSummary = "points above the table, Euclidean clusters (PCL), the one nearest the last position";

  static ParamSchema parameters() {
    ParamSchema s;
    s.real("min_height", 0.005, "m", "points at least this far above the table top can be the object").range(0.0, 0.1);
    s.real("max_height", 0.6, "m", "and at most this far").range(0.01, 3.0);
    s.real("workspace_radius", 0.35, "m", "crop radius around the last position (table origin at first)").range(0.02, 5.0);
    s.reals("start_position", {0.0, 0.0}, "m", "where to look for the object before it was first found").elements(2);
    s.real("cluster_tolerance", 0.008, "m", "largest gap between points of one cluster").range(0.001, 0.1);
    s.integer("min_cluster_size", 300, "points", "smaller clusters are noise").range(1, 10000000);
    s.integer("normal_neighbours", 40, "points", "pcl method: neighbours used for each normal (0: no normals)").range(0, 200);
    s.choice("method", "organised", {"organised", "pcl"},
             "organised: connected components and windowed normals on the image grid (fast); pcl: "
             "EuclideanClusterExtraction and NormalEstimation on a kd-tree (far slower at 640 x 480)");
    s.integer("normal_window", 3, "px", "organised method: normals fit over a (2w+1)^2 pixel window").range(1, 10);
    return s;
  }

 protected:
  void onConfigure(const Params& params, Context&) override {
    min_height_ = params.real("min_height");
    max_height_ = params.real("max_height");
    if (max_height_ <= min_height_)
      throw ConfigError("max_height", "must exceed min_height (" + std::to_string(min_height_) + " m)");
    radius_ = params.real("workspace_radius");
    last_centre_ = {params.reals("start_position")[0], params.reals("start_position")[1], 0.0};
    tolerance_ = params.real("cluster_tolerance");
    min_cluster_ = int(params.integer("min_cluster_size"));
    normal_k_ = int(params.integer("normal_neighbours"));
    organised_ = params.text("method") == "organised";
    window_ = int(params.integer("normal_window"));
  }

  Segmentation doSegment(const RgbdFrame& frame, const SegmentationHint& hint) override {
    const Eigen::Vector3d centre = hint.last_centroid_W.value_or(last_centre_);
    if (organised_) return segmentOrganised(frame, centre);
    pcl::PointCloud<pcl::PointXYZ>::Ptr cropped(new pcl::PointCloud<pcl::PointXYZ>);
    std::vector<std::int32_t> pixels;
    crop(frame, centre, *cropped, pixels);
    Segmentation result;
    if (int(cropped->size()) < min_cluster_) return lost(result, cropped->size(), centre, "points above the table");

    std::vector<pcl::PointIndices> clusters;
    cluster(cropped, clusters);
    const pcl::PointIndices* best = nearestCluster(*cropped, clusters, centre);
    if (best == nullptr) return lost(result, cropped->size(), centre, "points above the table but no cluster");

    fill(frame, *cropped, pixels, best->indices, result);
    last_centre_ = result.centroid_W;
    return result;
  }

 private:
  void crop(const RgbdFrame& frame, const Eigen::Vector3d& centre, pcl::PointCloud<pcl::PointXYZ>& out,
            std::vector<std::int32_t>& pixels) const {
    const Intrinsics& K = frame.intrinsics;
    const Eigen::Matrix3f R = frame.T_W_C.linear().cast<float>();
    const Eigen::Vector3f t = frame.T_W_C.translation().cast<float>();
    for (int v = 0; v < K.height; ++v)
      for (int u = 0; u < K.width; ++u) {
        const float z = frame.depthAt(u, v);
        if (!std::isfinite(z) || z <= 0.0f) continue;
        const Eigen::Vector3f p = R * K.backProject(u, v, z).cast<float>() + t;
        if (p.z() < min_height_ || p.z() > max_height_ || (p.head<2>().cast<double>() - centre.head<2>()).norm() > radius_)
          continue;
        out.push_back({p.x(), p.y(), p.z()});
        pixels.push_back(v * K.width + u);
      }
  }

  void cluster(const pcl::PointCloud<pcl::PointXYZ>::Ptr& cloud, std::vector<pcl::PointIndices>& clusters) const {
    pcl::search::KdTree<pcl::PointXYZ>::Ptr tree(new pcl::search::KdTree<pcl::PointXYZ>);
    tree->setInputCloud(cloud);
    pcl::EuclideanClusterExtraction<pcl::PointXYZ> extraction;
    extraction.setClusterTolerance(tolerance_);
    extraction.setMinClusterSize(min_cluster_);
    extraction.setMaxClusterSize(int(cloud->size()));
    extraction.setSearchMethod(tree);
    extraction.setInputCloud(cloud);
    extraction.extract(clusters);
  }

  static const pcl::PointIndices* nearestCluster(const pcl::PointCloud<pcl::PointXYZ>& cloud,
                                                 const std::vector<pcl::PointIndices>& clusters, const Eigen::Vector3d& centre) {
    const pcl::PointIndices* best = nullptr;
    double best_distance = INFINITY;
    for (const auto& c : clusters) {
      Eigen::Vector3d sum = Eigen::Vector3d::Zero();
      for (const int i : c.indices) sum += cloud[i].getVector3fMap().cast<double>();
      const double distance = (sum / double(c.indices.size()) - centre).head<2>().norm();
      if (distance < best_distance) best_distance = distance, best = &c;
    }
    return best;
  }

  void fill(const RgbdFrame& frame, const pcl::PointCloud<pcl::PointXYZ>& cloud, const std::vector<std::int32_t>& pixels,
            const std::vector<int>& indices, Segmentation& result) const {
    const Intrinsics& K = frame.intrinsics;
    result.found = true;
    result.mask = {K.width, K.height, std::vector<std::uint8_t>(K.pixelCount(), 0)};
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    for (const int i : indices) {
      const std::int32_t pixel = pixels[std::size_t(i)];
      result.mask.data[std::size_t(pixel)] = 1;
      result.object_W.xyz.push_back(cloud[i].getVector3fMap());
      result.object_W.rgb.push_back({frame.rgb[3 * pixel], frame.rgb[3 * pixel + 1], frame.rgb[3 * pixel + 2]});
      result.object_W.pixel.push_back(pixel);
      sum += cloud[i].getVector3fMap().cast<double>();
    }
    result.centroid_W = sum / double(indices.size());
    if (normal_k_ > 0) result.object_W.normals = normals(result.object_W, frame.T_W_C.translation());
  }

  /// PCL normals over the object's points, oriented towards the camera.
  std::vector<Eigen::Vector3f> normals(const PointCloud& object, const Eigen::Vector3d& camera_W) const {
    pcl::PointCloud<pcl::PointXYZ>::Ptr points(new pcl::PointCloud<pcl::PointXYZ>);
    for (const auto& p : object.xyz) points->push_back({p.x(), p.y(), p.z()});
    pcl::NormalEstimation<pcl::PointXYZ, pcl::Normal> estimation;
    estimation.setInputCloud(points);
    estimation.setSearchMethod(pcl::search::KdTree<pcl::PointXYZ>::Ptr(new pcl::search::KdTree<pcl::PointXYZ>));
    estimation.setKSearch(std::min<int>(normal_k_, int(points->size()) - 1));
    estimation.setViewPoint(float(camera_W.x()), float(camera_W.y()), float(camera_W.z()));
    pcl::PointCloud<pcl::Normal> normals;
    estimation.compute(normals);
    std::vector<Eigen::Vector3f> out;
    out.reserve(normals.size());
    for (const auto& n : normals) {
      const Eigen::Vector3f v = n.getNormalVector3fMap();
      out.push_back(v.allFinite() ? v : Eigen::Vector3f::UnitZ());  // degenerate neighbourhoods: table normal
    }
    return out;
  }

  Segmentation& lost(Segmentation& result, std::size_t points, const Eigen::Vector3d& centre, const char* what) const {
    std::ostringstream reason;
    reason.precision(3);
    reason << "object lost: " << points << " " << what << " within " << radius_ << " m of (" << centre.x() << ", "
           << centre.y() << "); need a cluster of " << min_cluster_ << " points";
    result.found = false;
    result.reason = reason.str();
    return result;
  }

  // --- organised method: the depth image's grid gives the neighbours for free.
  // On a 640 x 480 milk-box frame this 8-connected component search with
  // 7 x 7 windowed normals is far faster than PCL kd-tree clustering and
  // normals (figures in docs/performance.md, "Segmentation").

  Segmentation segmentOrganised(const RgbdFrame& frame, const Eigen::Vector3d& centre) {
    const Intrinsics& K = frame.intrinsics;
    std::vector<Eigen::Vector3f> points(K.pixelCount());
    std::vector<std::uint8_t> candidate(K.pixelCount(), 0);
    const std::size_t candidates = markCandidates(frame, centre, points, candidate);
    Segmentation result;
    if (int(candidates) < min_cluster_) return lost(result, candidates, centre, "points above the table");
    std::vector<std::int32_t> label(K.pixelCount(), -1);
    const std::vector<std::int32_t> best = nearestComponent(K, points, candidate, label, centre);
    if (best.empty()) return lost(result, candidates, centre, "points above the table but no cluster");
    result.found = true;
    result.mask = {K.width, K.height, std::vector<std::uint8_t>(K.pixelCount(), 0)};
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    const std::int32_t id = label[std::size_t(best.front())];
    for (const std::int32_t pixel : best) {
      result.mask.data[std::size_t(pixel)] = 1;
      result.object_W.xyz.push_back(points[std::size_t(pixel)]);
      result.object_W.rgb.push_back({frame.rgb[3 * pixel], frame.rgb[3 * pixel + 1], frame.rgb[3 * pixel + 2]});
      result.object_W.pixel.push_back(pixel);
      sum += points[std::size_t(pixel)].cast<double>();
    }
    if (normal_k_ > 0) {  // each normal reads the grid and writes its own slot: any split gives the same normals
      result.object_W.normals.resize(best.size());
      parallelFor(best.size(), [&](std::size_t i) {
        result.object_W.normals[i] = windowNormal(K, points, label, id, best[i], frame.T_W_C.translation());
      });
    }
    result.centroid_W = sum / double(best.size());
    last_centre_ = result.centroid_W;
    return result;
  }

  std::size_t markCandidates(const RgbdFrame& frame, const Eigen::Vector3d& centre, std::vector<Eigen::Vector3f>& points,
                             std::vector<std::uint8_t>& candidate) const {
    const Intrinsics& K = frame.intrinsics;
    const Eigen::Matrix3f R = frame.T_W_C.linear().cast<float>();
    const Eigen::Vector3f t = frame.T_W_C.translation().cast<float>();
    std::size_t count = 0;
    for (int v = 0; v < K.height; ++v)
      for (int u = 0; u < K.width; ++u) {
        const std::size_t i = std::size_t(v) * K.width + u;
        const float z = frame.depth[i];
        if (!std::isfinite(z) || z <= 0.0f) continue;
        const Eigen::Vector3f p = R * K.backProject(u, v, z).cast<float>() + t;
        if (p.z() < min_height_ || p.z() > max_height_ || (p.head<2>().cast<double>() - centre.head<2>()).norm() > radius_)
          continue;
        points[i] = p;
        candidate[i] = 1;
        ++count;
      }
    return count;
  }

  /// 8-connected components of candidate pixels whose points lie within the
  /// tolerance; returns the pixels of the large-enough one nearest `centre`.
  std::vector<std::int32_t> nearestComponent(const Intrinsics& K, const std::vector<Eigen::Vector3f>& points,
                                             const std::vector<std::uint8_t>& candidate, std::vector<std::int32_t>& label,
                                             const Eigen::Vector3d& centre) const {
    std::vector<std::int32_t> best, members, stack;
    double best_distance = INFINITY;
    std::int32_t next_label = 0;
    const float tolerance2 = float(tolerance_ * tolerance_);
    for (std::int32_t seed = 0; seed < std::int32_t(K.pixelCount()); ++seed) {
      if (!candidate[std::size_t(seed)] || label[std::size_t(seed)] >= 0) continue;
      members.clear();
      label[std::size_t(seed)] = next_label;
      Eigen::Vector3d sum = Eigen::Vector3d::Zero();
      floodFill8(
          K.width, K.height, seed, stack,
          [&](std::int32_t i, std::int32_t j) {
            if (!candidate[std::size_t(j)] || label[std::size_t(j)] >= 0) return false;
            if ((points[std::size_t(j)] - points[std::size_t(i)]).squaredNorm() > tolerance2) return false;
            label[std::size_t(j)] = next_label;
            return true;
          },
          [&](std::int32_t i) {
            members.push_back(i);
            sum += points[std::size_t(i)].cast<double>();
          });
      ++next_label;
      if (int(members.size()) < min_cluster_) continue;
      const double distance = (sum / double(members.size()) - centre).head<2>().norm();
      if (distance < best_distance) best_distance = distance, best = members;
    }
    return best;
  }

  /// Plane fit over the pixel window (same component, within 2 cm), the
  /// eigenvector of the smallest eigenvalue, turned towards the camera.
  Eigen::Vector3f windowNormal(const Intrinsics& K, const std::vector<Eigen::Vector3f>& points,
                               const std::vector<std::int32_t>& label, std::int32_t id, std::int32_t pixel,
                               const Eigen::Vector3d& camera_W) const {
    const int u = pixel % K.width, v = pixel / K.width;
    const Eigen::Vector3f& p = points[std::size_t(pixel)];
    Eigen::Vector3f mean = Eigen::Vector3f::Zero();
    Eigen::Matrix3f second = Eigen::Matrix3f::Zero();
    int n = 0;
    for (int nv = std::max(0, v - window_); nv <= std::min(K.height - 1, v + window_); ++nv)
      for (int nu = std::max(0, u - window_); nu <= std::min(K.width - 1, u + window_); ++nu) {
        const std::size_t j = std::size_t(nv) * K.width + nu;
        if (label[j] != id || (points[j] - p).squaredNorm() > 4e-4f) continue;
        const Eigen::Vector3f d = points[j] - p;  // centred on p for numerical stability
        mean += d;
        second += d * d.transpose();
        ++n;
      }
    if (n < 3) return Eigen::Vector3f::UnitZ();
    mean /= float(n);
    const Eigen::Matrix3f covariance = second / float(n) - mean * mean.transpose();
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3f> solver;
    solver.computeDirect(covariance);
    Eigen::Vector3f normal = solver.eigenvectors().col(0);
    if (normal.dot(camera_W.cast<float>() - p) < 0.0f) normal = -normal;
    return normal;
  }

  double min_height_ = 0.005, max_height_ = 0.6, radius_ = 0.35, tolerance_ = 0.008;
  int min_cluster_ = 300, normal_k_ = 12, window_ = 3;
  bool organised_ = true;
  Eigen::Vector3d last_centre_ = Eigen::Vector3d::Zero();
};

}  // namespace

AOM_PLUGIN(segmenter, TableCluster, "table_cluster")

}  // namespace aom::table_cluster
