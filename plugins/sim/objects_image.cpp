// OpenCV keeps images in BGR order; Texture is RGB. Both directions convert here
// and nowhere else.
#include "objects_image.hpp"

#include <exception>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

namespace aom::sim {

Texture readTextureImage(const std::string& path) {
  cv::Mat bgr;
  try {
    bgr = cv::imread(path, cv::IMREAD_COLOR);  // always 8-bit, 3 channels
  } catch (const std::exception&) {
    return {};  // a corrupt file can make a decoder throw; report it as unreadable
  }
  if (bgr.empty() || bgr.type() != CV_8UC3) return {};
  Texture texture;
  texture.width = bgr.cols;
  texture.height = bgr.rows;
  texture.rgb.resize(std::size_t(bgr.cols) * bgr.rows * 3);
  cv::Mat rgb(bgr.rows, bgr.cols, CV_8UC3, texture.rgb.data());  // writes straight into the texture
  cv::cvtColor(bgr, rgb, cv::COLOR_BGR2RGB);
  return texture;
}

bool writeTextureImage(const Texture& texture, const std::string& path) {
  if (texture.empty() || texture.rgb.size() != std::size_t(texture.width) * texture.height * 3) return false;
  const cv::Mat rgb(texture.height, texture.width, CV_8UC3, const_cast<std::uint8_t*>(texture.rgb.data()));
  cv::Mat bgr;
  cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
  try {
    return cv::imwrite(path, bgr);
  } catch (const std::exception&) {
    return false;  // imwrite throws for an extension it has no encoder for
  }
}

}  // namespace aom::sim
