#include "aom/calibration/charuco.hpp"

#include <algorithm>
#include <cmath>
#include <set>
#include <sstream>

#include <Eigen/Eigenvalues>
#include <opencv2/aruco/charuco.hpp>
#include <opencv2/calib3d.hpp>
#include <opencv2/core/eigen.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <yaml-cpp/yaml.h>

#include <aom/errors.hpp>

#include "plane_fit.hpp"
#include "yaml_file.hpp"

namespace aom::calibration {
namespace {

cv::Ptr<cv::aruco::Dictionary> dictionaryOf(const Board& board) {
  const auto& names = arucoDictionaries();
  const auto found = std::find(names.begin(), names.end(), board.dictionary);
  if (found == names.end()) throw Error("unknown ArUco dictionary '" + board.dictionary + "' in " + board.source);
  return cv::aruco::getPredefinedDictionary(cv::aruco::PREDEFINED_DICTIONARY_NAME(int(found - names.begin())));
}

cv::Ptr<cv::aruco::CharucoBoard> charucoOf(const Board& board) {
  return cv::aruco::CharucoBoard::create(board.squares_x, board.squares_y, float(board.square), float(board.marker),
                                         dictionaryOf(board));
}

}  // namespace

Board readBoard(const std::string& path) {
  YAML::Node root = loadYamlFile(path, "board file", "configs/boards/charuco_board.yaml");
  if (!root.IsMap()) throw Error(path + ": expected a map (squares, square, marker, dictionary, centre, yaw_deg, height)");
  static const std::set<std::string> known{"squares", "square", "marker", "dictionary", "centre", "yaw_deg", "height"};
  for (const auto& entry : root) {
    const std::string key = entry.first.as<std::string>();
    if (!known.count(key))
      throw Error(at(path, entry.first.Mark()) + key +
                  ": unknown key (a board file holds squares, square, marker, dictionary, centre, yaw_deg, height)");
  }
  Board board;
  board.source = "board file " + path;
  const auto real = [&](const char* key, double lo, double hi, double& value) {
    const YAML::Node node = root[key];
    if (!node) return;
    try {
      value = node.as<double>();
    } catch (const YAML::Exception&) {
      throw Error(at(path, node.Mark()) + key + ": expected a number; got '" + node.Scalar() + "'");
    }
    if (!(value >= lo && value <= hi))
      throw Error(at(path, node.Mark()) + key + ": must be in [" + std::to_string(lo) + ", " + std::to_string(hi) +
                  "]; got " + node.Scalar());
  };
  const auto pair = [&](const char* key, double& a, double& b) {
    const YAML::Node node = root[key];
    if (!node) return;
    if (!node.IsSequence() || node.size() != 2)
      throw Error(at(path, node.Mark()) + key + ": expected two numbers like [6, 4]");
    try {
      a = node[0].as<double>(), b = node[1].as<double>();
    } catch (const YAML::Exception&) {
      throw Error(at(path, node.Mark()) + key + ": expected two numbers like [6, 4]");
    }
  };
  double sx = board.squares_x, sy = board.squares_y;
  pair("squares", sx, sy);
  if (sx != std::floor(sx) || sy != std::floor(sy) || sx < 3 || sy < 3 || sx > 30 || sy > 30)
    throw Error(at(path, root["squares"].Mark()) + "squares: two whole numbers in [3, 30]; got [" + std::to_string(sx) +
                ", " + std::to_string(sy) + "]");
  board.squares_x = int(sx), board.squares_y = int(sy);
  real("square", 0.003, 1.0, board.square);
  real("marker", 0.002, 1.0, board.marker);
  if (board.marker >= board.square)
    throw Error(path + ": marker (" + std::to_string(board.marker) + " m) must be smaller than square (" +
                std::to_string(board.square) + " m): the marker sits inside a white square");
  if (root["dictionary"]) {
    board.dictionary = root["dictionary"].as<std::string>();
    const auto& names = arucoDictionaries();
    if (std::find(names.begin(), names.end(), board.dictionary) == names.end())
      throw Error(at(path, root["dictionary"].Mark()) + "dictionary: unknown '" + board.dictionary +
                  "'; OpenCV's predefined ones are DICT_4X4_50 ... DICT_7X7_1000 and DICT_ARUCO_ORIGINAL");
  }
  pair("centre", board.centre.x(), board.centre.y());
  real("yaw_deg", -360, 360, board.yaw_deg);
  real("height", 0.0, 0.2, board.height);
  return board;
}

void writeBoardImage(const Board& board, const std::string& path, double pixels_per_mm) {
  const int square_px = int(std::lround(board.square * 1000 * pixels_per_mm));
  const cv::Size size((board.squares_x + 1) * square_px, (board.squares_y + 1) * square_px);
  cv::Mat image;
  charucoOf(board)->draw(size, image, square_px / 2, 1);
  if (!cv::imwrite(path, image)) throw Error("cannot write the board image '" + path + "'");
}

/// A planar board seen at an angle leaves the colour fit's tilt and distance
/// coupled (a small pitch error trades against a translation along the view),
/// on the simulated board even with exact images. The depth
/// image measures exactly those three degrees of freedom: the plane of the
/// board, from thousands of pixels. The tilt and height come from the plane,
/// the yaw from the colour fit, and the board's centre stays on the pixel
/// where the colour image saw it.
static void refineWithDepth(const std::vector<RgbdFrame>& frames, const Board& board, Fit& fit) {
  const Pose3 T_W_C0 = fit.T_W_C_colour, T_C_W0 = T_W_C0.inverse();
  const Pose3 T_B_W = boardPose(board).inverse();
  const double w = board.squares_x * board.square, h = board.squares_y * board.square;
  std::vector<Eigen::Vector3d> points;
  for (const RgbdFrame& frame : frames) {
    const Intrinsics& K = frame.intrinsics;
    if (frame.depth.size() != K.pixelCount()) continue;
    for (int v = 0; v < K.height; ++v)
      for (int u = 0; u < K.width; ++u) {
        const float z = frame.depthAt(u, v);
        if (!std::isfinite(z) || z <= 0) continue;
        const Eigen::Vector3d p_C = K.backProject(u, v, z);
        const Eigen::Vector3d p_B = T_B_W * (T_W_C0 * p_C);
        // On the board, a square in from its edges (no mixed pixels), and near its plane.
        if (p_B.x() > board.square && p_B.x() < w - board.square && p_B.y() > board.square &&
            p_B.y() < h - board.square && std::abs(p_B.z()) < 0.01)
          points.push_back(p_C);
      }
  }
  fit.depth_points = int(points.size());
  if (points.size() < 500) return;  // no depth (or not on the board): the colour fit stands
  double rms = 0;
  const Plane plane = fitPlane(points, rms);
  const Eigen::Vector3d normal = plane.normal;  // towards the camera: the table's up
  const double distance = plane.distance;      // camera centre to the plane
  fit.plane_rms_mm = rms * 1e3;
  const Eigen::Matrix3d R = Eigen::Quaterniond::FromTwoVectors(T_W_C0.linear() * normal, Eigen::Vector3d::UnitZ())
                                .toRotationMatrix() *
                            T_W_C0.linear();
  const Eigen::Vector3d centre_W = boardPose(board) * Eigen::Vector3d(w / 2, h / 2, 0);
  const Eigen::Vector3d ray = (T_C_W0 * centre_W).normalized();
  const Eigen::Vector3d centre_C = ray * (distance / -normal.dot(ray));
  fit.T_W_C.linear() = R;
  fit.T_W_C.translation() = centre_W - R * centre_C;
}

Fit fitCameraPose(const std::vector<RgbdFrame>& frames, const Board& board) {
  if (frames.empty()) throw Error("calibration needs at least one frame");
  const auto charuco = charucoOf(board);
  const auto dictionary = dictionaryOf(board);
  auto parameters = cv::aruco::DetectorParameters::create();
  std::vector<cv::Point3f> object;
  std::vector<cv::Point2f> image;
  Fit fit;
  cv::Mat K, distortion = cv::Mat::zeros(1, 5, CV_64F);
  for (const RgbdFrame& frame : frames) {
    const Intrinsics& in = frame.intrinsics;
    K = (cv::Mat_<double>(3, 3) << in.fx, 0, in.cx, 0, in.fy, in.cy, 0, 0, 1);
    const cv::Mat rgb(in.height, in.width, CV_8UC3, const_cast<std::uint8_t*>(frame.rgb.data()));
    cv::Mat gray;
    cv::cvtColor(rgb, gray, cv::COLOR_RGB2GRAY);
    std::vector<std::vector<cv::Point2f>> markers, rejected;
    std::vector<int> ids;
    cv::aruco::detectMarkers(gray, dictionary, markers, ids, parameters, rejected);
    if (!ids.empty()) cv::aruco::refineDetectedMarkers(gray, charuco, markers, ids, rejected, K, distortion);
    fit.markers_seen.push_back(int(ids.size()));
    std::vector<cv::Point2f> corners;
    std::vector<int> corner_ids;
    if (!ids.empty()) cv::aruco::interpolateCornersCharuco(markers, ids, gray, charuco, corners, corner_ids, K, distortion);
    // OpenCV 4.6's interpolation leaves the corners up to half a pixel off on sharp images (measured
    // on a synthetic board: +0.5 px); a last cornerSubPix with a window a tenth of the corner
    // spacing (it must not reach the markers) takes them to the saddle point.
    if (!corners.empty()) {
      double spacing = 1e9;
      for (std::size_t i = 0; i < corners.size(); ++i)
        for (std::size_t j = i + 1; j < corners.size(); ++j) spacing = std::min(spacing, double(cv::norm(corners[i] - corners[j])));
      const int window = std::clamp(int(spacing / 10), 2, 10);
      cv::cornerSubPix(gray, corners, cv::Size(window, window), cv::Size(-1, -1),
                       cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 100, 1e-4));
    }
    fit.corners_seen.push_back(int(corner_ids.size()));
    for (std::size_t i = 0; i < corner_ids.size(); ++i) {
      object.push_back(charuco->chessboardCorners[std::size_t(corner_ids[i])]);
      image.push_back(corners[i]);
    }
  }
  fit.corners = int(object.size());
  if (fit.corners < 6) {
    std::ostringstream seen;
    for (std::size_t i = 0; i < frames.size(); ++i)
      seen << (i ? ", " : "") << "frame " << i << ": " << fit.markers_seen[i] << " markers, " << fit.corners_seen[i]
           << " corners";
    throw Error("the ChArUco board (" + std::to_string(board.squares_x) + " x " + std::to_string(board.squares_y) +
                " squares of " + std::to_string(board.square * 1e3) + " mm, " + board.dictionary + ", " + board.source +
                ") was not found well enough: " + seen.str() + "; at least 6 corners are needed. Check that the whole "
                "board is in view, lit evenly, and printed with the dictionary and sizes of the board file");
  }
  cv::Mat rvec, tvec;
  cv::solvePnP(object, image, K, distortion, rvec, tvec, false, cv::SOLVEPNP_ITERATIVE);
  cv::solvePnPRefineLM(object, image, K, distortion, rvec, tvec);
  std::vector<cv::Point2f> projected;
  cv::projectPoints(object, rvec, tvec, K, distortion, projected);
  double sum = 0;
  for (std::size_t i = 0; i < image.size(); ++i) sum += std::pow(cv::norm(projected[i] - image[i]), 2);
  fit.rms_px = std::sqrt(sum / double(image.size()));
  cv::Mat R;
  cv::Rodrigues(rvec, R);
  Eigen::Matrix3d R_C_B;
  cv::cv2eigen(R, R_C_B);
  Pose3 T_C_B = Pose3::Identity();
  T_C_B.linear() = R_C_B;
  T_C_B.translation() << tvec.at<double>(0), tvec.at<double>(1), tvec.at<double>(2);
  fit.T_W_C_colour = boardPose(board) * T_C_B.inverse();
  fit.T_W_C = fit.T_W_C_colour;
  refineWithDepth(frames, board, fit);
  return fit;
}

}  // namespace aom::calibration
