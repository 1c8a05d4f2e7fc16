// The camera pose from landmark sheets: the table plane in depth, the sheets
// in colour, matched to the layout and fitted.
#include "aom/calibration/sheets.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <optional>
#include <random>
#include <sstream>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <opencv2/imgproc.hpp>

#include <aom/errors.hpp>

#include "plane_fit.hpp"

namespace aom::calibration {
namespace {

constexpr double kPlaneBand = 0.02;      ///< m: pixels this close to the table plane are on it
constexpr double kMinRegionPx = 300;     ///< bright regions smaller than this are noise, not sheets
constexpr double kCentreTolerance = 0.03;  ///< m: a sheet found this close to a layout sheet is that sheet

std::string millimetres(double metres) {
  std::ostringstream text;
  text.precision(0);
  text << std::fixed << metres * 1e3;
  return text.str();
}

// ------------------------------------------------------------ images

/// The frames of a fixed camera averaged: colour per pixel, depth over the
/// frames with a return (NaN when fewer than half have one).
struct MeanFrame {
  Intrinsics K;
  cv::Mat whiteness;  ///< CV_32F: min(R, G, B); paper is bright in all three, wood or cloth is not
  cv::Mat depth;      ///< CV_32F, m
};

MeanFrame averageFrames(const std::vector<RgbdFrame>& frames) {
  MeanFrame mean;
  mean.K = frames.front().intrinsics;
  const int w = mean.K.width, h = mean.K.height;
  cv::Mat rgb = cv::Mat::zeros(h, w, CV_32FC3), depth = cv::Mat::zeros(h, w, CV_32F), count = cv::Mat::zeros(h, w, CV_32F);
  for (const RgbdFrame& frame : frames) {
    if (frame.intrinsics.width != w || frame.intrinsics.height != h || frame.rgb.size() != 3 * mean.K.pixelCount() ||
        frame.depth.size() != mean.K.pixelCount())
      throw Error("sheet calibration: every frame needs colour and depth of the first frame's size (" + std::to_string(w) +
                  " x " + std::to_string(h) + ")");
    for (int v = 0; v < h; ++v)
      for (int u = 0; u < w; ++u) {
        const std::uint8_t* c = &frame.rgb[3 * (std::size_t(v) * w + u)];
        rgb.at<cv::Vec3f>(v, u) += cv::Vec3f(c[0], c[1], c[2]);
        const float z = frame.depthAt(u, v);
        if (std::isfinite(z) && z > 0) depth.at<float>(v, u) += z, count.at<float>(v, u) += 1;
      }
  }
  mean.whiteness.create(h, w, CV_32F);
  mean.depth.create(h, w, CV_32F);
  const float n = float(frames.size());
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u) {
      const cv::Vec3f c = rgb.at<cv::Vec3f>(v, u) / n;
      mean.whiteness.at<float>(v, u) = std::min({c[0], c[1], c[2]});
      const float k = count.at<float>(v, u);
      mean.depth.at<float>(v, u) = 2 * k >= n ? depth.at<float>(v, u) / k : NAN;
    }
  return mean;
}

/// Bilinear sample; NaN outside the image.
float sample(const cv::Mat& image, double x, double y) {
  const int x0 = int(std::floor(x)), y0 = int(std::floor(y));
  if (x0 < 0 || y0 < 0 || x0 + 1 >= image.cols || y0 + 1 >= image.rows) return NAN;
  const float fx = float(x - x0), fy = float(y - y0);
  const float top = image.at<float>(y0, x0) * (1 - fx) + image.at<float>(y0, x0 + 1) * fx;
  const float bottom = image.at<float>(y0 + 1, x0) * (1 - fx) + image.at<float>(y0 + 1, x0 + 1) * fx;
  return top * (1 - fy) + bottom * fy;
}

// ------------------------------------------------------------ planes

std::vector<Eigen::Vector3d> depthPoints(const MeanFrame& frame, int step) {
  std::vector<Eigen::Vector3d> points;
  for (int v = 0; v < frame.depth.rows; v += step)
    for (int u = 0; u < frame.depth.cols; u += step) {
      const float z = frame.depth.at<float>(v, u);
      if (std::isfinite(z)) points.push_back(frame.K.backProject(u, v, z));
    }
  return points;
}

/// The table: the plane most depth pixels lie on (RANSAC on every 4th pixel,
/// a fixed seed so that a calibration repeats), refined by least squares.
Plane tablePlane(const MeanFrame& frame, int& inlier_count, double& rms) {
  const std::vector<Eigen::Vector3d> points = depthPoints(frame, 4);
  if (points.size() < 500)
    throw Error("sheet calibration: the depth image has " + std::to_string(points.size()) +
                " returns on a 4-pixel grid; at least 500 are needed to find the table plane (is the camera's depth "
                "stream on, and the table within its range?)");
  std::mt19937_64 rng(1);
  Plane best;
  std::size_t best_count = 0;
  for (int iteration = 0; iteration < 300; ++iteration) {
    const Eigen::Vector3d& a = points[rng() % points.size()];
    const Eigen::Vector3d& b = points[rng() % points.size()];
    const Eigen::Vector3d& c = points[rng() % points.size()];
    const Eigen::Vector3d normal = (b - a).cross(c - a);
    if (normal.norm() < 1e-9) continue;
    Plane candidate{normal.normalized(), -normal.normalized().dot(a)};
    const std::size_t count = std::count_if(points.begin(), points.end(),
                                            [&](const Eigen::Vector3d& p) { return std::abs(candidate.height(p)) < 0.01; });
    if (count > best_count) best = candidate, best_count = count;
  }
  std::vector<Eigen::Vector3d> inliers;
  for (const auto& p : points)
    if (std::abs(best.height(p)) < 0.01) inliers.push_back(p);
  inlier_count = int(inliers.size());
  if (inliers.size() < 300)
    throw Error("sheet calibration: no table plane in the depth image: the largest plane holds " +
                std::to_string(inliers.size()) + " of " + std::to_string(points.size()) +
                " sampled returns (within 1 cm); the table should fill a good part of the view");
  return fitPlane(inliers, rms);
}

// ------------------------------------------------------------ sheets in the image

struct Quad {
  std::array<Eigen::Vector2d, 4> pixels;  ///< corners, sub-pixel
  std::array<Eigen::Vector3d, 4> points;  ///< on the plane, camera frame, counter-clockwise seen from above
  Eigen::Vector2d sides;                  ///< mean length of sides 0 and 2, of sides 1 and 3
  Eigen::Vector3d centre() const { return (points[0] + points[1] + points[2] + points[3]) / 4; }
};

struct Search {
  double threshold = 0;       ///< whiteness above which a pixel is paper
  int plane_pixels = 0;       ///< pixels on the table plane the threshold was chosen over
  std::vector<int> region_corners;  ///< polygon corners of every bright region that was not a quadrilateral
  std::vector<Quad> quads;
};

/// Otsu's threshold of the whiteness over the pixels on the table plane.
double paperThreshold(const MeanFrame& frame, const Plane& table, int& plane_pixels) {
  std::vector<std::uint8_t> values;
  for (int v = 0; v < frame.depth.rows; ++v)
    for (int u = 0; u < frame.depth.cols; ++u) {
      const float z = frame.depth.at<float>(v, u);
      if (std::isfinite(z) && std::abs(table.height(frame.K.backProject(u, v, z))) < kPlaneBand)
        values.push_back(std::uint8_t(std::clamp(frame.whiteness.at<float>(v, u), 0.0f, 255.0f)));
    }
  plane_pixels = int(values.size());
  cv::Mat row(1, int(values.size()), CV_8U, values.data()), ignored;
  return cv::threshold(row, ignored, 0, 255, cv::THRESH_BINARY | cv::THRESH_OTSU);
}

/// A bright pixel counts unless its depth puts it off the table (a white object).
cv::Mat paperMask(const MeanFrame& frame, const Plane& table, double threshold) {
  cv::Mat mask = cv::Mat::zeros(frame.depth.size(), CV_8U);
  for (int v = 0; v < mask.rows; ++v)
    for (int u = 0; u < mask.cols; ++u) {
      const float z = frame.depth.at<float>(v, u);
      const bool off_table = std::isfinite(z) && std::abs(table.height(frame.K.backProject(u, v, z))) > kPlaneBand;
      if (frame.whiteness.at<float>(v, u) > threshold && !off_table) mask.at<std::uint8_t>(v, u) = 255;
    }
  cv::morphologyEx(mask, mask, cv::MORPH_OPEN, cv::getStructuringElement(cv::MORPH_RECT, cv::Size(3, 3)));
  return mask;
}

/// Where the whiteness crosses half-way between paper and table along the
/// side's outward normal, at every pixel along the side away from its ends.
std::vector<Eigen::Vector2d> edgePoints(const cv::Mat& whiteness, const Eigen::Vector2d& a, const Eigen::Vector2d& b,
                                        const Eigen::Vector2d& outward) {
  std::vector<Eigen::Vector2d> points;
  const double length = (b - a).norm();
  constexpr double kStep = 0.25, kReach = 5.0;
  for (double t = 0.1 * length; t <= 0.9 * length; t += 1.0) {
    const Eigen::Vector2d q = a + (b - a) * (t / length);
    std::vector<float> profile;
    for (double s = -kReach; s <= kReach + 1e-9; s += kStep) profile.push_back(sample(whiteness, q.x() + s * outward.x(), q.y() + s * outward.y()));
    if (std::any_of(profile.begin(), profile.end(), [](float x) { return std::isnan(x); })) continue;
    const int n = int(profile.size()), band = int(2.0 / kStep);
    const float inside = std::accumulate(profile.begin(), profile.begin() + band, 0.0f) / band;
    const float outside = std::accumulate(profile.end() - band, profile.end(), 0.0f) / band;
    if (inside - outside < 20) continue;  // no clear edge here (covered, or a shadow)
    const float mid = (inside + outside) / 2;
    for (int k = band; k + 1 < n - band; ++k)
      if (profile[k] >= mid && profile[k + 1] < mid) {
        const double s = -kReach + kStep * (k + (profile[k] - mid) / (profile[k] - profile[k + 1]));
        points.push_back(q + s * outward);
        break;
      }
  }
  return points;
}

/// The four sides fitted to sub-pixel edge points (total least squares) and
/// intersected; twice, so that the second pass follows the first's sides.
std::optional<std::array<Eigen::Vector2d, 4>> refineCorners(const cv::Mat& whiteness, std::array<Eigen::Vector2d, 4> corners) {
  for (int pass = 0; pass < 2; ++pass) {
    const Eigen::Vector2d centre = (corners[0] + corners[1] + corners[2] + corners[3]) / 4;
    std::array<Eigen::Vector3d, 4> lines;  // homogeneous a x + b y + c = 0
    for (int i = 0; i < 4; ++i) {
      const Eigen::Vector2d a = corners[i], b = corners[(i + 1) % 4];
      Eigen::Vector2d outward(-(b - a).y(), (b - a).x());
      outward.normalize();
      if (outward.dot(a - centre) < 0) outward = -outward;
      const auto points = edgePoints(whiteness, a, b, outward);
      if (points.size() < 8) return std::nullopt;
      Eigen::Vector2d mean = Eigen::Vector2d::Zero();
      for (const auto& p : points) mean += p;
      mean /= double(points.size());
      Eigen::Matrix2d scatter = Eigen::Matrix2d::Zero();
      for (const auto& p : points) scatter += (p - mean) * (p - mean).transpose();
      const Eigen::Vector2d normal = Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d>(scatter).eigenvectors().col(0);
      lines[i] = {normal.x(), normal.y(), -normal.dot(mean)};
    }
    for (int i = 0; i < 4; ++i) {
      const Eigen::Vector3d x = lines[(i + 3) % 4].cross(lines[i]);  // side i-1 meets side i at corner i
      if (std::abs(x.z()) < 1e-12) return std::nullopt;
      corners[i] = x.head<2>() / x.z();
    }
  }
  return corners;
}

/// Puts a quadrilateral's corners on the plane, counter-clockwise seen from
/// above; false when it is not close to a rectangle there.
bool placeOnPlane(Quad& quad, const Intrinsics& K, const Plane& plane, double lift) {
  for (int i = 0; i < 4; ++i) quad.points[i] = plane.intersect(K.backProject(quad.pixels[i].x(), quad.pixels[i].y(), 1.0), lift);
  if ((quad.points[1] - quad.points[0]).cross(quad.points[2] - quad.points[1]).dot(plane.normal) < 0) {
    std::swap(quad.points[1], quad.points[3]);
    std::swap(quad.pixels[1], quad.pixels[3]);
  }
  for (int i = 0; i < 4; ++i) {
    const Eigen::Vector3d in = (quad.points[i] - quad.points[(i + 3) % 4]).normalized();
    const Eigen::Vector3d out = (quad.points[(i + 1) % 4] - quad.points[i]).normalized();
    if (std::abs(in.dot(out)) > 0.1) return false;  // more than ~6 degrees off a right angle
  }
  quad.sides = {((quad.points[1] - quad.points[0]).norm() + (quad.points[3] - quad.points[2]).norm()) / 2,
                ((quad.points[2] - quad.points[1]).norm() + (quad.points[0] - quad.points[3]).norm()) / 2};
  return true;
}

Search findSheets(const MeanFrame& frame, const Plane& table, double lift) {
  Search search;
  search.threshold = paperThreshold(frame, table, search.plane_pixels);
  std::vector<std::vector<cv::Point>> contours;
  cv::findContours(paperMask(frame, table, search.threshold), contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_NONE);
  for (const auto& contour : contours) {
    if (cv::contourArea(contour) < kMinRegionPx) continue;
    std::vector<cv::Point> polygon;
    cv::approxPolyDP(contour, polygon, 0.02 * cv::arcLength(contour, true), true);
    if (polygon.size() != 4 || !cv::isContourConvex(polygon)) {
      search.region_corners.push_back(int(polygon.size()));
      continue;
    }
    std::array<Eigen::Vector2d, 4> rough;
    for (int i = 0; i < 4; ++i) rough[i] = {polygon[i].x, polygon[i].y};
    const auto refined = refineCorners(frame.whiteness, rough);
    Quad quad;
    if (refined) quad.pixels = *refined;
    if (!refined || !placeOnPlane(quad, frame.K, table, lift)) {
      search.region_corners.push_back(4);
      continue;
    }
    search.quads.push_back(quad);
  }
  return search;
}

// ------------------------------------------------------------ matching

/// A found quad taken for a layout sheet, its corner `shift` for the sheet's corner 0.
struct Match {
  int quad = 0, sheet = 0, shift = 0;
};

bool sizesAgree(const Quad& quad, const Sheet& sheet, int shift) {
  const Eigen::Vector2d found = shift % 2 == 0 ? quad.sides : Eigen::Vector2d(quad.sides.y(), quad.sides.x());
  const auto close = [](double a, double b) { return std::abs(a - b) < std::max(0.015, 0.1 * b); };
  return close(found.x(), sheet.size.x()) && close(found.y(), sheet.size.y());
}

Pose3 rigidFit(const std::vector<Match>& matches, const std::vector<Quad>& quads, const SheetLayout& layout) {
  Eigen::Matrix3Xd from(3, 4 * matches.size()), to(3, 4 * matches.size());
  for (std::size_t m = 0; m < matches.size(); ++m) {
    const auto corners = sheetCorners(layout.sheets[matches[m].sheet], layout.height);
    for (int j = 0; j < 4; ++j) {
      from.col(4 * m + j) = quads[matches[m].quad].points[(matches[m].shift + j) % 4];
      to.col(4 * m + j) = corners[j];
    }
  }
  return Pose3(Eigen::umeyama(from, to, false));
}

double cornerRms(const std::vector<Match>& matches, const std::vector<Quad>& quads, const SheetLayout& layout,
                 const Pose3& T_W_C) {
  double sum = 0;
  for (const Match& m : matches) {
    const auto corners = sheetCorners(layout.sheets[m.sheet], layout.height);
    for (int j = 0; j < 4; ++j) sum += (T_W_C * quads[m.quad].points[(m.shift + j) % 4] - corners[j]).squaredNorm();
  }
  return std::sqrt(sum / double(4 * matches.size()));
}

/// Every quad whose centre lands near a layout sheet under T_W_C, with the corner shift that fits best.
std::vector<Match> matchAll(const std::vector<Quad>& quads, const SheetLayout& layout, const Pose3& T_W_C) {
  std::vector<Match> matches;
  std::vector<bool> taken(layout.sheets.size(), false);
  for (std::size_t q = 0; q < quads.size(); ++q) {
    const Eigen::Vector2d centre = (T_W_C * quads[q].centre()).head<2>();
    for (std::size_t s = 0; s < layout.sheets.size(); ++s) {
      if (taken[s] || (centre - layout.sheets[s].centre).norm() > kCentreTolerance) continue;
      const auto corners = sheetCorners(layout.sheets[s], layout.height);
      int best_shift = -1;
      double best = 1e9;
      for (int shift = 0; shift < 4; ++shift) {
        if (!sizesAgree(quads[q], layout.sheets[s], shift)) continue;
        double sum = 0;
        for (int j = 0; j < 4; ++j) sum += (T_W_C * quads[q].points[(shift + j) % 4] - corners[j]).norm();
        if (sum < best) best = sum, best_shift = shift;
      }
      if (best_shift < 0 || best > 4 * kCentreTolerance) continue;
      matches.push_back({int(q), int(s), best_shift});
      taken[s] = true;
      break;
    }
  }
  return matches;
}

struct Hypothesis {
  Pose3 T_W_C;
  std::vector<Match> matches;
  double rms = 0;
};

/// Every (found quad, layout sheet, corner shift) of agreeing size proposes a
/// pose; the pose under which most quads land on layout sheets wins.
std::vector<Hypothesis> hypotheses(const std::vector<Quad>& quads, const SheetLayout& layout) {
  std::vector<Hypothesis> out;
  for (std::size_t q = 0; q < quads.size(); ++q)
    for (std::size_t s = 0; s < layout.sheets.size(); ++s)
      for (int shift = 0; shift < 4; ++shift) {
        if (!sizesAgree(quads[q], layout.sheets[s], shift)) continue;
        Hypothesis h;
        h.T_W_C = rigidFit({{int(q), int(s), shift}}, quads, layout);
        h.matches = matchAll(quads, layout, h.T_W_C);
        if (h.matches.empty()) continue;
        h.T_W_C = rigidFit(h.matches, quads, layout);
        h.rms = cornerRms(h.matches, quads, layout, h.T_W_C);
        out.push_back(std::move(h));
      }
  std::sort(out.begin(), out.end(), [](const Hypothesis& a, const Hypothesis& b) {
    return a.matches.size() != b.matches.size() ? a.matches.size() > b.matches.size() : a.rms < b.rms;
  });
  return out;
}

bool samePose(const Pose3& a, const Pose3& b) {
  const Pose3 gap = a.inverse() * b;
  return gap.translation().norm() < 0.02 && Eigen::AngleAxisd(gap.linear()).angle() < 2 * M_PI / 180;
}

std::string describeLayout(const SheetLayout& layout) {
  std::ostringstream text;
  for (std::size_t i = 0; i < layout.sheets.size(); ++i) {
    const Sheet& s = layout.sheets[i];
    text << (i ? "; " : "") << millimetres(s.size.x()) << " x " << millimetres(s.size.y()) << " mm at ("
         << millimetres(s.centre.x()) << ", " << millimetres(s.centre.y()) << ") mm, yaw " << s.yaw_deg << " deg";
  }
  return text.str();
}

std::string describeQuads(const std::vector<Quad>& quads) {
  std::ostringstream text;
  for (std::size_t i = 0; i < quads.size(); ++i)
    text << (i ? ", " : "") << millimetres(quads[i].sides.x()) << " x " << millimetres(quads[i].sides.y()) << " mm";
  return text.str();
}

[[noreturn]] void noSheetFound(const Search& search, const SheetLayout& layout) {
  std::ostringstream regions;
  for (std::size_t i = 0; i < search.region_corners.size() && i < 8; ++i) regions << (i ? ", " : "") << search.region_corners[i];
  throw Error("no landmark sheet found: searched the colour image for bright, unsaturated quadrilaterals on the table "
              "plane (min(R, G, B) above " + std::to_string(int(search.threshold)) + ", Otsu's threshold over the " +
              std::to_string(search.plane_pixels) + " pixels within 2 cm of the plane; regions of at least " +
              std::to_string(int(kMinRegionPx)) + " px) for the sheets of " + layout.source + " (" +
              describeLayout(layout) + "); found " + std::to_string(search.region_corners.size()) + " bright regions" +
              (search.region_corners.empty() ? "" : ", none a rectangle with clear edges (polygon corners: " + regions.str() + ")") +
              ". Check that the sheets are white, flat, in view and uncovered, and that the table is darker than paper");
}

std::vector<Eigen::Vector3d> pointsInside(const MeanFrame& frame, const std::vector<Quad>& quads, const std::vector<Match>& matches) {
  std::vector<Eigen::Vector3d> points;
  for (const Match& m : matches) {
    const Quad& quad = quads[m.quad];
    const Eigen::Vector2d centre = (quad.pixels[0] + quad.pixels[1] + quad.pixels[2] + quad.pixels[3]) / 4;
    std::vector<cv::Point2f> shrunk;  // 80 %: no mixed pixels at the edges
    for (const auto& p : quad.pixels) shrunk.emplace_back(float(centre.x() + 0.8 * (p - centre).x()), float(centre.y() + 0.8 * (p - centre).y()));
    const cv::Rect box = cv::boundingRect(shrunk) & cv::Rect(0, 0, frame.depth.cols, frame.depth.rows);
    for (int v = box.y; v < box.y + box.height; ++v)
      for (int u = box.x; u < box.x + box.width; ++u) {
        const float z = frame.depth.at<float>(v, u);
        if (std::isfinite(z) && cv::pointPolygonTest(shrunk, cv::Point2f(float(u), float(v)), false) > 0)
          points.push_back(frame.K.backProject(u, v, z));
      }
  }
  return points;
}

double reprojectionRms(const std::vector<Match>& matches, const std::vector<Quad>& quads, const SheetLayout& layout,
                       const Pose3& T_W_C, const Intrinsics& K) {
  const Pose3 T_C_W = T_W_C.inverse();
  double sum = 0;
  for (const Match& m : matches) {
    const auto corners = sheetCorners(layout.sheets[m.sheet], layout.height);
    for (int j = 0; j < 4; ++j) {
      const Eigen::Vector3d p = T_C_W * corners[j];
      const Eigen::Vector2d projected(K.fx * p.x() / p.z() + K.cx, K.fy * p.y() / p.z() + K.cy);
      sum += (projected - quads[m.quad].pixels[(m.shift + j) % 4]).squaredNorm();
    }
  }
  return std::sqrt(sum / double(4 * matches.size()));
}

}  // namespace

SheetFit fitCameraPoseToSheets(const std::vector<RgbdFrame>& frames, const SheetLayout& layout) {
  if (frames.empty()) throw Error("calibration needs at least one frame");
  const MeanFrame frame = averageFrames(frames);
  SheetFit fit;
  double table_rms = 0;
  const Plane table = tablePlane(frame, fit.plane_points, table_rms);
  Search search = findSheets(frame, table, layout.height);
  fit.quadrilaterals = int(search.quads.size());
  if (search.quads.empty()) noSheetFound(search, layout);
  const std::vector<Hypothesis> candidates = hypotheses(search.quads, layout);
  if (candidates.empty() || candidates.front().matches.size() < 2)
    throw Error("landmark sheets: " + std::to_string(search.quads.size()) + " quadrilaterals found (" +
                describeQuads(search.quads) + ") but " +
                (candidates.empty() ? std::string("none") : "only " + std::to_string(candidates.front().matches.size())) +
                " can be matched to the sheets of " + layout.source + " (" + describeLayout(layout) +
                ") at once (sizes within 10 %, centres within 3 cm); at least two are needed. Check the layout file "
                "against the sheets on the table and that two or more of them are in view");
  for (const Hypothesis& other : candidates)
    if (other.matches.size() == candidates.front().matches.size() && !samePose(other.T_W_C, candidates.front().T_W_C))
      throw Error("landmark sheets: the layout of " + layout.source + " fits the " +
                  std::to_string(other.matches.size()) + " sheets found in more than one camera pose (it is symmetric, "
                  "e.g. a half turn maps it onto itself); move or turn one sheet and update the layout file");
  std::vector<Match> matches = candidates.front().matches;
  // The plane the corners are put on: the matched sheets' own depth pixels
  // (the sheets define the table frame; a table need not be flat), else the table's.
  Plane plane = table;
  double lift = layout.height;
  const std::vector<Eigen::Vector3d> on_sheets = pointsInside(frame, search.quads, matches);
  if (on_sheets.size() >= 500) {
    plane = fitPlane(on_sheets, fit.plane_rms_mm);
    fit.plane_points = int(on_sheets.size());
    lift = 0.0;
  } else {
    fit.plane_rms_mm = table_rms;
  }
  fit.plane_rms_mm *= 1e3;
  for (const Match& m : matches) placeOnPlane(search.quads[m.quad], frame.K, plane, lift);
  fit.T_W_C = rigidFit(matches, search.quads, layout);
  fit.sheets_matched = int(matches.size());
  fit.corner_rms_mm = cornerRms(matches, search.quads, layout, fit.T_W_C) * 1e3;
  fit.rms_px = reprojectionRms(matches, search.quads, layout, fit.T_W_C, frame.K);
  return fit;
}

}  // namespace aom::calibration
