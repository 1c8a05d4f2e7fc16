// The overlay PNG: colour frame, table inliers tinted blue, the chosen object
// tinted green and outlined, the others outlined in orange, a caption band.
#include "aom/scene/overlay.hpp"

#include <filesystem>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <aom/errors.hpp>
#include <aom/whole_file.hpp>

namespace aom::scene {
namespace {

const cv::Scalar kTable(255, 140, 0);    // BGR: blue
const cv::Scalar kChosen(0, 220, 0);     // green
const cv::Scalar kOther(0, 150, 255);    // orange
constexpr int kLineHeight = 18;

cv::Mat colourImage(const RgbdFrame& frame) {
  const Intrinsics& K = frame.intrinsics;
  cv::Mat rgb(K.height, K.width, CV_8UC3, const_cast<std::uint8_t*>(frame.rgb.data()));
  cv::Mat bgr;
  cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
  return bgr;
}

cv::Mat maskOf(const Intrinsics& K, const std::vector<std::int32_t>& pixels) {
  cv::Mat mask = cv::Mat::zeros(K.height, K.width, CV_8U);
  for (const auto i : pixels) mask.data[i] = 255;
  return mask;
}

void tint(cv::Mat& image, const cv::Mat& mask, const cv::Scalar& colour, double alpha) {
  cv::Mat solid(image.size(), image.type(), colour), blended;
  cv::addWeighted(image, 1.0 - alpha, solid, alpha, 0.0, blended);
  blended.copyTo(image, mask);
}

/// Outline of the mask; returns the top-left of its bounding box for a label.
cv::Point outline(cv::Mat& image, const cv::Mat& mask, const cv::Scalar& colour) {
  std::vector<std::vector<cv::Point>> contours;
  cv::findContours(mask.clone(), contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_SIMPLE);
  cv::drawContours(image, contours, -1, colour, 2, cv::LINE_8);
  const cv::Rect box = cv::boundingRect(mask);
  return {box.x, std::max(box.y - 4, 12)};
}

void label(cv::Mat& image, const std::string& text, cv::Point at, const cv::Scalar& colour) {
  cv::putText(image, text, at, cv::FONT_HERSHEY_SIMPLEX, 0.45, cv::Scalar(0, 0, 0), 3, cv::LINE_8);
  cv::putText(image, text, at, cv::FONT_HERSHEY_SIMPLEX, 0.45, colour, 1, cv::LINE_8);
}

/// The caption's lines broken at spaces so that each fits the image's width.
std::vector<std::string> wrapped(const std::vector<std::string>& lines, int width) {
  std::vector<std::string> out;
  for (const auto& line : lines) {
    std::string current;
    std::size_t start = 0;
    while (start <= line.size()) {
      const std::size_t end = std::min(line.find(' ', start), line.size());
      const std::string word = line.substr(start, end - start);
      const std::string candidate = current.empty() ? word : current + " " + word;
      int baseline = 0;
      if (!current.empty() && cv::getTextSize(candidate, cv::FONT_HERSHEY_SIMPLEX, 0.42, 1, &baseline).width > width - 12) {
        out.push_back(current);
        current = "  " + word;
      } else {
        current = candidate;
      }
      start = end + 1;
    }
    out.push_back(current);
  }
  return out;
}

}  // namespace

void writeMaskPng(const std::string& path, const ImageMask& mask) {
  cv::Mat image = cv::Mat::zeros(mask.height, mask.width, CV_8U);
  for (std::size_t i = 0; i < mask.data.size(); ++i) image.data[i] = mask.data[i] ? 255 : 0;
  std::vector<uchar> png;
  if (!cv::imencode(".png", image, png)) throw Error("cannot encode '" + path + "' as PNG");
  writeFileWhole(path, {{reinterpret_cast<const char*>(png.data()), png.size()}});
}

void writeOverlayPng(const std::string& path, const RgbdFrame& frame, const OverlayContent& content) {
  const Intrinsics& K = frame.intrinsics;
  cv::Mat image = colourImage(frame);
  tint(image, maskOf(K, content.table_pixels), kTable, 0.35);
  for (const auto& other : content.others) {
    const cv::Point at = outline(image, maskOf(K, other.pixels), kOther);
    label(image, other.label, at, kOther);
  }
  if (!content.chosen_pixels.empty()) {
    const cv::Mat mask = maskOf(K, content.chosen_pixels);
    tint(image, mask, kChosen, 0.45);
    label(image, content.chosen_label, outline(image, mask, kChosen), kChosen);
  }
  const std::vector<std::string> caption = wrapped(content.caption, image.cols);
  cv::Mat canvas(image.rows + kLineHeight * int(caption.size()) + 6, image.cols, CV_8UC3, cv::Scalar(32, 32, 32));
  image.copyTo(canvas(cv::Rect(0, canvas.rows - image.rows, image.cols, image.rows)));
  for (std::size_t i = 0; i < caption.size(); ++i)
    cv::putText(canvas, caption[i], cv::Point(6, kLineHeight * int(i + 1)), cv::FONT_HERSHEY_SIMPLEX, 0.42,
                cv::Scalar(235, 235, 235), 1, cv::LINE_8);
  const std::filesystem::path target(path);
  if (target.has_parent_path()) std::filesystem::create_directories(target.parent_path());
  std::vector<uchar> png;
  if (!cv::imencode(".png", canvas, png)) throw Error("cannot encode '" + path + "' as PNG");
  writeFileWhole(path, {{reinterpret_cast<const char*>(png.data()), png.size()}});
}

}  // namespace aom::scene
