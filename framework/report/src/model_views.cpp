#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <aom/errors.hpp>
#include <aom/whole_file.hpp>

#include "aom/report/report.hpp"

namespace aom::report {
namespace {

struct ViewAxes {
  const char* name;
  Eigen::Vector3d toward;  ///< from the box centre to the viewer, box frame
  Eigen::Vector3d up;      ///< image up, box frame
};

const std::array<ViewAxes, 6> kViews = {{{"+x", {1, 0, 0}, {0, 0, 1}},
                                         {"-x", {-1, 0, 0}, {0, 0, 1}},
                                         {"+y", {0, 1, 0}, {0, 0, 1}},
                                         {"-y", {0, -1, 0}, {0, 0, 1}},
                                         {"+z", {0, 0, 1}, {0, 1, 0}},
                                         {"-z", {0, 0, -1}, {0, 1, 0}}}};

/// Image coordinates and depth of a box-frame point for one view.
struct Projection {
  Eigen::Vector3d right, up, toward;
  double scale, half;
  cv::Point2d pixel(const Eigen::Vector3d& p_B) const {
    return {half + scale * p_B.dot(right), half - scale * p_B.dot(up)};
  }
};

void drawBoxEdges(cv::Mat& image, const Projection& view, const Eigen::Vector3d& extents) {
  const Eigen::Vector3d h = extents / 2;
  for (int a = 0; a < 3; ++a)
    for (const double s1 : {-1.0, 1.0})
      for (const double s2 : {-1.0, 1.0}) {
        Eigen::Vector3d p = Eigen::Vector3d::Zero(), q;
        p[(a + 1) % 3] = s1 * h[(a + 1) % 3];
        p[(a + 2) % 3] = s2 * h[(a + 2) % 3];
        q = p;
        p[a] = -h[a];
        q[a] = h[a];
        cv::line(image, view.pixel(p), view.pixel(q), cv::Scalar(0, 140, 255), 1, cv::LINE_AA);
      }
}

}  // namespace

void writeModelViews(const std::string& folder, const PointCloud& model, const Obb& obb, int size_px) {
  const Pose3 T_B_W = obb.T_W_B.inverse();
  for (const ViewAxes& axes : kViews) {
    const Eigen::Vector3d right = axes.up.cross(axes.toward);
    const double span = std::max({1e-3, std::abs(right.dot(obb.extents)), std::abs(axes.up.dot(obb.extents))});
    Projection view{right, axes.up, axes.toward, 0.8 * size_px / span, size_px / 2.0};
    cv::Mat image(size_px, size_px, CV_8UC3, cv::Scalar(255, 255, 255));
    cv::Mat depth(size_px, size_px, CV_32F, cv::Scalar(-1e9f));
    const int radius = std::max(1, int(std::lround(0.002 * view.scale)));  // 2 mm splats
    for (std::size_t i = 0; i < model.size(); ++i) {
      const Eigen::Vector3d p = T_B_W * model.xyz[i].cast<double>();
      if (!p.allFinite()) continue;
      const cv::Point2d c = view.pixel(p);
      const float d = float(p.dot(view.toward));
      const Rgb colour = model.hasColors() ? model.rgb[i] : Rgb{90, 90, 90};
      for (int dv = -radius; dv <= radius; ++dv)
        for (int du = -radius; du <= radius; ++du) {
          const int u = int(c.x) + du, v = int(c.y) + dv;
          if (u < 0 || v < 0 || u >= size_px || v >= size_px || depth.at<float>(v, u) >= d) continue;
          depth.at<float>(v, u) = d;
          image.at<cv::Vec3b>(v, u) = cv::Vec3b(colour.b, colour.g, colour.r);
        }
    }
    drawBoxEdges(image, view, obb.extents);
    cv::putText(image, std::string("view from ") + axes.name, {8, 20}, cv::FONT_HERSHEY_SIMPLEX, 0.5,
                cv::Scalar(40, 40, 40), 1, cv::LINE_AA);
    const std::string path = (std::filesystem::path(folder) / ("model_view_" + std::string(axes.name) + ".png")).string();
    std::vector<uchar> png;
    if (!cv::imencode(".png", image, png)) throw Error("cannot encode '" + path + "' as PNG");
    writeFileWhole(path, {{reinterpret_cast<const char*>(png.data()), png.size()}});
  }
}

}  // namespace aom::report
