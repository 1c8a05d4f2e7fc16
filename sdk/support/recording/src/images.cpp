// Depth and colour images: TUM depth values and the PNG files that hold them.
#include "aom/recording/recording.hpp"

#include <cmath>
#include <limits>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <aom/errors.hpp>
#include <aom/whole_file.hpp>

#include "format_text.hpp"

namespace aom::recording {

std::vector<std::uint16_t> encodeDepth(const std::vector<float>& depth_m, double factor, std::size_t* out_of_range) {
  std::vector<std::uint16_t> values(depth_m.size(), 0);
  std::size_t dropped = 0;
  for (std::size_t i = 0; i < depth_m.size(); ++i) {
    const float d = depth_m[i];
    if (!std::isfinite(d) || d <= 0.0f) continue;
    const double v = std::round(double(d) * factor);
    if (v < 1.0 || v > 65535.0) {
      ++dropped;
      continue;
    }
    values[i] = std::uint16_t(v);
  }
  if (out_of_range != nullptr) *out_of_range = dropped;
  return values;
}

std::vector<float> decodeDepth(const std::vector<std::uint16_t>& values, double factor) {
  std::vector<float> depth(values.size(), std::numeric_limits<float>::quiet_NaN());
  for (std::size_t i = 0; i < values.size(); ++i)
    if (values[i] != 0) depth[i] = float(double(values[i]) / factor);
  return depth;
}

void writeRgbPng(const std::string& path, const RgbdFrame& frame) {
  const Intrinsics& K = frame.intrinsics;
  cv::Mat rgb(K.height, K.width, CV_8UC3, const_cast<std::uint8_t*>(frame.rgb.data())), bgr;
  cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
  std::vector<uchar> png;
  if (!cv::imencode(".png", bgr, png, {cv::IMWRITE_PNG_COMPRESSION, 1})) throw Error("cannot encode '" + path + "' as PNG");
  writeFileWhole(path, {{reinterpret_cast<const char*>(png.data()), png.size()}});
}

void writeDepthPng(const std::string& path, const RgbdFrame& frame, double factor, std::size_t* out_of_range) {
  std::vector<std::uint16_t> values = encodeDepth(frame.depth, factor, out_of_range);
  cv::Mat depth(frame.intrinsics.height, frame.intrinsics.width, CV_16UC1, values.data());
  std::vector<uchar> png;
  if (!cv::imencode(".png", depth, png, {cv::IMWRITE_PNG_COMPRESSION, 1})) throw Error("cannot encode '" + path + "' as PNG");
  writeFileWhole(path, {{reinterpret_cast<const char*>(png.data()), png.size()}});
}

namespace {
std::string describe(const cv::Mat& image) {
  const int depth = image.depth();
  const char* bits = depth == CV_8U ? "8-bit" : depth == CV_16U ? "16-bit" : depth == CV_32F ? "32-bit float" : "other";
  return std::to_string(image.cols) + " x " + std::to_string(image.rows) + ", " + bits + ", " +
         std::to_string(image.channels()) + " channel(s)";
}
}  // namespace

std::vector<std::uint8_t> readRgbPng(const std::string& path, int width, int height) {
  const cv::Mat image = cv::imread(path, cv::IMREAD_UNCHANGED);
  if (image.empty()) throw Error("cannot read the colour image '" + path + "' (missing or not an image)");
  if (image.type() != CV_8UC3 || image.cols != width || image.rows != height)
    throw Error("colour image '" + path + "' is " + describe(image) + "; camera.yaml says " + std::to_string(width) +
                " x " + std::to_string(height) + " and colour images are 8-bit, 3 channels");
  cv::Mat rgb;
  cv::cvtColor(image, rgb, cv::COLOR_BGR2RGB);
  return std::vector<std::uint8_t>(rgb.data, rgb.data + rgb.total() * 3);
}

std::vector<float> readDepthPng(const std::string& path, int width, int height, double factor) {
  const cv::Mat image = cv::imread(path, cv::IMREAD_UNCHANGED);
  if (image.empty()) throw Error("cannot read the depth image '" + path + "' (missing or not an image)");
  if (image.type() != CV_16UC1 || image.cols != width || image.rows != height)
    throw Error("depth image '" + path + "' is " + describe(image) + "; camera.yaml says " + std::to_string(width) +
                " x " + std::to_string(height) + " and depth images are 16-bit, 1 channel (value / " + number(factor) +
                " = metres)");
  const auto* data = reinterpret_cast<const std::uint16_t*>(image.data);
  return decodeDepth(std::vector<std::uint16_t>(data, data + image.total()), factor);
}

}  // namespace aom::recording
