#include "aom/depth_camera/depth_sensor.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

#include <aom/errors.hpp>

namespace aom::depth_camera {
namespace fs = std::filesystem;
namespace {
constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
}

float kinectRawToMetres(std::uint16_t raw) {
  if (raw >= kKinectRawNoReturn) return kNaN;
  const double inverse = 3.3309495161 - 0.0030711016 * double(raw);
  if (inverse <= 0.1) return kNaN;  // beyond 10 m: outside what the fit describes
  return float(1.0 / inverse);
}

std::vector<float> kinectRawToMetres(const std::uint16_t* raw, std::size_t count) {
  std::vector<float> depth(count);
  for (std::size_t i = 0; i < count; ++i) depth[i] = kinectRawToMetres(raw[i]);
  return depth;
}

std::vector<float> depthUnitsToMetres(const std::uint16_t* values, std::size_t count, double metres_per_unit,
                                      std::uint16_t max_valid) {
  std::vector<float> depth(count, kNaN);
  for (std::size_t i = 0; i < count; ++i)
    if (values[i] != 0 && values[i] <= max_valid) depth[i] = float(values[i] * metres_per_unit);
  return depth;
}

std::vector<float> registerDepth(const std::vector<float>& depth_A, const Intrinsics& K_A, const Intrinsics& K_B,
                                 const Pose3& T_B_A) {
  if (depth_A.size() != K_A.pixelCount())
    throw InvalidInputError("registerDepth: " + std::to_string(depth_A.size()) + " depth values for a " +
                            std::to_string(K_A.width) + " x " + std::to_string(K_A.height) + " image");
  std::vector<float> depth_B(K_B.pixelCount(), std::numeric_limits<float>::infinity());
  for (int v = 0; v < K_A.height; ++v)
    for (int u = 0; u < K_A.width; ++u) {
      const float z = depth_A[std::size_t(v) * K_A.width + u];
      if (!std::isfinite(z) || z <= 0) continue;
      const Eigen::Vector3d p_B = T_B_A * K_A.backProject(u, v, z);
      if (p_B.z() <= 1e-6) continue;
      const Eigen::Vector2d uv = K_B.project(p_B);
      const long ub = std::lround(uv.x()), vb = std::lround(uv.y());
      if (ub < 0 || vb < 0 || ub >= K_B.width || vb >= K_B.height) continue;
      float& target = depth_B[std::size_t(vb) * K_B.width + std::size_t(ub)];
      target = std::min(target, float(p_B.z()));
    }
  for (float& z : depth_B)
    if (!std::isfinite(z)) z = kNaN;
  return depth_B;
}

Intrinsics intrinsicsFromFov(int width, int height, double horizontal_rad, double vertical_rad) {
  if (width <= 0 || height <= 0 || !(horizontal_rad > 0 && horizontal_rad < M_PI) ||
      !(vertical_rad > 0 && vertical_rad < M_PI))
    throw InvalidInputError("intrinsicsFromFov: image " + std::to_string(width) + " x " + std::to_string(height) +
                            " and fields of view " + std::to_string(horizontal_rad) + ", " + std::to_string(vertical_rad) +
                            " rad; sizes must be > 0 and angles in (0, pi)");
  Intrinsics K;
  K.width = width;
  K.height = height;
  K.fx = width / (2.0 * std::tan(horizontal_rad / 2));
  K.fy = height / (2.0 * std::tan(vertical_rad / 2));
  K.cx = (width - 1) / 2.0;
  K.cy = (height - 1) / 2.0;
  return K;
}

std::vector<std::uint8_t> packRgb(const std::uint8_t* data, int width, int height, std::size_t stride, bool bgr) {
  std::vector<std::uint8_t> rgb(std::size_t(width) * height * 3);
  for (int v = 0; v < height; ++v) {
    const std::uint8_t* row = data + std::size_t(v) * stride;
    std::uint8_t* out = rgb.data() + std::size_t(v) * width * 3;
    for (int u = 0; u < width; ++u) {
      out[3 * u] = row[3 * u + (bgr ? 2 : 0)];
      out[3 * u + 1] = row[3 * u + 1];
      out[3 * u + 2] = row[3 * u + (bgr ? 0 : 2)];
    }
  }
  return rgb;
}

std::vector<std::uint16_t> packDepth(const std::uint16_t* data, int width, int height, std::size_t stride) {
  std::vector<std::uint16_t> depth(std::size_t(width) * height);
  for (int v = 0; v < height; ++v) {
    const auto* row = reinterpret_cast<const std::uint16_t*>(reinterpret_cast<const std::uint8_t*>(data) + std::size_t(v) * stride);
    std::copy(row, row + width, depth.begin() + std::ptrdiff_t(v) * width);
  }
  return depth;
}

// ------------------------------------------------------------ netpbm

NetpbmImage readNetpbm(const std::string& path, bool little_endian) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error("cannot read '" + path + "'");
  std::string magic;
  in >> magic;
  NetpbmImage image;
  if (magic == "P5") image.channels = 1;
  else if (magic == "P6") image.channels = 3;
  else throw Error("'" + path + "' is not a binary PGM or PPM (starts with '" + magic.substr(0, 2) + "', not P5 or P6)");
  const auto next = [&](int& value) {
    in >> std::ws;
    while (in.peek() == '#') {
      std::string comment;
      std::getline(in, comment);
      in >> std::ws;
    }
    in >> value;
  };
  next(image.width), next(image.height), next(image.max_value);
  if (!in || image.width <= 0 || image.height <= 0 || image.max_value <= 0 || image.max_value > 65535)
    throw Error("'" + path + "' has a damaged header (width, height, maximum value)");
  in.get();  // the single whitespace before the samples
  const std::size_t count = std::size_t(image.width) * image.height * image.channels;
  const bool wide = image.max_value > 255;
  std::vector<std::uint8_t> bytes(count * (wide ? 2 : 1));
  in.read(reinterpret_cast<char*>(bytes.data()), std::streamsize(bytes.size()));
  if (std::size_t(in.gcount()) != bytes.size())
    throw Error("'" + path + "' ends early: " + std::to_string(in.gcount()) + " of " + std::to_string(bytes.size()) +
                " sample bytes");
  image.samples.resize(count);
  for (std::size_t i = 0; i < count; ++i)
    image.samples[i] = !wide ? bytes[i]
                       : little_endian ? std::uint16_t(bytes[2 * i] | (bytes[2 * i + 1] << 8))
                                       : std::uint16_t((bytes[2 * i] << 8) | bytes[2 * i + 1]);
  return image;
}

void writeNetpbm(const std::string& path, const NetpbmImage& image, bool little_endian) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) throw Error("cannot write '" + path + "'");
  out << (image.channels == 3 ? "P6" : "P5") << ' ' << image.width << ' ' << image.height << ' ' << image.max_value << '\n';
  const bool wide = image.max_value > 255;
  for (const std::uint16_t s : image.samples) {
    if (!wide) out.put(char(s));
    else if (little_endian) out.put(char(s & 0xff)), out.put(char(s >> 8));
    else out.put(char(s >> 8)), out.put(char(s & 0xff));
  }
}

// ------------------------------------------------------------ fakenect dumps

RawDump::RawDump(std::string folder) : folder_(std::move(folder)) {
  const fs::path index = fs::path(folder_) / "INDEX.txt";
  std::ifstream in(index);
  if (!in)
    throw Error("raw dump '" + folder_ + "' has no INDEX.txt: not a dump in libfreenect's fakenect layout "
                "(fakenect-record writes one)");
  std::vector<Entry> depth, rgb;
  std::string line;
  for (int number = 1; std::getline(in, line); ++number) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty()) continue;
    const auto first = line.find('-'), second = line.find('-', first + 1);
    double stamp = 0;
    try {
      stamp = std::stod(line.substr(first + 1, second - first - 1));
    } catch (const std::exception&) {
      throw Error(index.string() + ":" + std::to_string(number) + ": '" + line +
                  "' is not a fakenect file name (TYPE-SECONDS-TIMESTAMP.EXT)");
    }
    if (first != 1 || second == std::string::npos)
      throw Error(index.string() + ":" + std::to_string(number) + ": '" + line +
                  "' is not a fakenect file name (TYPE-SECONDS-TIMESTAMP.EXT)");
    if (line[0] == 'd') depth.push_back({stamp, line});
    else if (line[0] == 'r') rgb.push_back({stamp, line});
  }
  if (depth.empty() || rgb.empty())
    throw Error("raw dump '" + folder_ + "' lists " + std::to_string(depth.size()) + " depth and " +
                std::to_string(rgb.size()) + " colour frames in INDEX.txt; it needs at least one of each");
  for (const Entry& d : depth) {
    const Entry* nearest = &rgb.front();
    for (const Entry& r : rgb)
      if (std::abs(r.stamp - d.stamp) < std::abs(nearest->stamp - d.stamp)) nearest = &r;
    pairs_.push_back({d, *nearest});
  }
}

RawDump::Frame RawDump::frame(std::size_t i, bool little_endian) const {
  const auto& [depth, rgb] = pairs_[i % pairs_.size()];
  Frame frame;
  frame.depth = readNetpbm((fs::path(folder_) / depth.file).string(), little_endian);
  frame.rgb = readNetpbm((fs::path(folder_) / rgb.file).string(), little_endian);
  frame.stamp = depth.stamp;
  if (frame.depth.channels != 1 || frame.rgb.channels != 3)
    throw Error("raw dump '" + folder_ + "': " + depth.file + " must be a PGM (depth) and " + rgb.file + " a PPM (colour)");
  if (frame.depth.width != frame.rgb.width || frame.depth.height != frame.rgb.height)
    throw Error("raw dump '" + folder_ + "': " + depth.file + " is " + std::to_string(frame.depth.width) + " x " +
                std::to_string(frame.depth.height) + " but " + rgb.file + " is " + std::to_string(frame.rgb.width) + " x " +
                std::to_string(frame.rgb.height));
  return frame;
}

}  // namespace aom::depth_camera
