// TIFF colour + depth pairs (OpenCV) and intrinsics from files.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <aom/errors.hpp>

#include "aom/recording/recording.hpp"
#include "aom/scene/frame_sources.hpp"

namespace aom::scene {
namespace {
namespace fs = std::filesystem;

std::string sizeText(const cv::Mat& image) { return std::to_string(image.cols) + " x " + std::to_string(image.rows); }

cv::Mat readImage(const std::string& path, const char* what) {
  if (!fs::is_regular_file(path))
    throw Error(path + ": the " + std::string(what) + " image is missing; every frame needs FRAME_rgb.tiff and "
                "FRAME_depth.tiff side by side (PCL's ImageGrabber layout)");
  cv::Mat image = cv::imread(path, cv::IMREAD_UNCHANGED);
  if (image.empty()) throw Error(path + ": OpenCV cannot read it as an image (not a TIFF, or damaged)");
  return image;
}

std::vector<float> depthMetres(const cv::Mat& depth, const std::string& path) {
  std::vector<float> metres(depth.total());
  if (depth.type() == CV_16UC1) {  // millimetres, 0 = no return (PCL's grabbers, OpenNI)
    for (std::size_t i = 0; i < metres.size(); ++i) {
      const std::uint16_t mm = depth.ptr<std::uint16_t>()[i];
      metres[i] = mm == 0 ? NAN : float(mm) * 1e-3f;
    }
  } else if (depth.type() == CV_32FC1) {  // metres
    for (std::size_t i = 0; i < metres.size(); ++i) {
      const float z = depth.ptr<float>()[i];
      metres[i] = std::isfinite(z) && z > 0.0f ? z : NAN;
    }
  } else {
    throw Error(path + ": depth must be one channel of 16-bit millimetres or 32-bit float metres; this image has " +
                std::to_string(depth.channels()) + " channel(s) of OpenCV depth " + std::to_string(depth.depth()));
  }
  return metres;
}

/// <tag>number</tag> inside the first <rgb> section of a PCL grabber XML file.
double xmlNumber(const std::string& text, const std::string& tag, const std::string& path) {
  const std::regex pattern("<" + tag + ">\\s*([-+0-9.eE]+)\\s*</" + tag + ">");
  std::smatch match;
  if (!std::regex_search(text, match, pattern))
    throw Error(path + ": no <" + tag + "> in the <rgb> section; a PCL grabber XML file gives focal_length_x, "
                "focal_length_y, principal_point_x, principal_point_y");
  return std::stod(match[1].str());
}

}  // namespace

RgbdFrame readTiffPair(const std::string& rgb_path, const std::string& depth_path, const Intrinsics& K) {
  const cv::Mat colour = readImage(rgb_path, "colour"), depth = readImage(depth_path, "depth");
  if (colour.size() != depth.size())
    throw Error(depth_path + ": depth is " + sizeText(depth) + " but its colour image " + rgb_path + " is " +
                sizeText(colour) + "; a pair must be registered images of one size");
  if (colour.cols != K.width || colour.rows != K.height)
    throw Error(rgb_path + ": " + sizeText(colour) + " but the intrinsics are for " + std::to_string(K.width) + " x " +
                std::to_string(K.height) + "; give intrinsics of this camera");
  cv::Mat rgb;
  if (colour.type() == CV_8UC3)
    cv::cvtColor(colour, rgb, cv::COLOR_BGR2RGB);
  else if (colour.type() == CV_8UC4)
    cv::cvtColor(colour, rgb, cv::COLOR_BGRA2RGB);
  else if (colour.type() == CV_8UC1)
    cv::cvtColor(colour, rgb, cv::COLOR_GRAY2RGB);
  else
    throw Error(rgb_path + ": the colour image must be 8-bit (grey, RGB or RGBA)");
  RgbdFrame frame;
  frame.intrinsics = K;
  frame.rgb.assign(rgb.data, rgb.data + rgb.total() * 3);
  frame.depth = depthMetres(depth, depth_path);
  return frame;
}

std::pair<int, int> imageSize(const std::string& path) {
  const cv::Mat image = readImage(path, "colour");
  return {image.cols, image.rows};
}

Intrinsics intrinsicsFromFile(const std::string& path, int width, int height, std::string* how) {
  const std::string extension = fs::path(path).extension().string();
  if (!fs::is_regular_file(path)) throw Error(path + ": the intrinsics file does not exist");
  Intrinsics K;
  if (extension == ".pcd") {
    const IntrinsicsFit fit = fitIntrinsics(readOrganisedPcd(path));
    if (how) *how = "fitted to the grid of " + path + " (RMS " + std::to_string(fit.rms_px) + " px)";
    K = fit.K;
  } else if (extension == ".xml") {
    std::ifstream in(path);
    std::stringstream buffer;
    buffer << in.rdbuf();
    std::string text = buffer.str();
    const auto rgb = text.find("<rgb>");
    if (rgb != std::string::npos) text = text.substr(rgb, text.find("</rgb>", rgb) - rgb);
    K.fx = xmlNumber(text, "focal_length_x", path), K.fy = xmlNumber(text, "focal_length_y", path);
    K.cx = xmlNumber(text, "principal_point_x", path), K.cy = xmlNumber(text, "principal_point_y", path);
    K.width = width, K.height = height;
    if (how) *how = "from " + path + " (PCL grabber XML, colour camera)";
  } else {
    const recording::CameraFile camera = recording::readCameraFile(path);
    if (!camera.intrinsics)
      throw Error(path + ": the camera file has no intrinsics (width, height, fx, fy, cx, cy); add them or give "
                  "--fx --fy --cx --cy");
    K = *camera.intrinsics;
    if (how) *how = "from " + path;
  }
  if (width > 0 && (K.width != width || K.height != height))
    throw Error(path + ": intrinsics for " + std::to_string(K.width) + " x " + std::to_string(K.height) +
                " but the frames are " + std::to_string(width) + " x " + std::to_string(height));
  return K;
}

}  // namespace aom::scene
