// Organised PCD clouds (PCL io) into frames, and the intrinsics their grid gives.
#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <iterator>
#include <sstream>

#include <pcl/PCLPointCloud2.h>
#include <pcl/conversions.h>
#include <pcl/io/pcd_io.h>
#include <pcl/point_types.h>

#include <aom/errors.hpp>

#include "aom/scene/frame_sources.hpp"

namespace aom::scene {
namespace {

bool hasField(const pcl::PCLPointCloud2& cloud, const std::string& name) {
  for (const auto& f : cloud.fields)
    if (f.name == name) return true;
  return false;
}

std::string fieldNames(const pcl::PCLPointCloud2& cloud) {
  std::string names;
  for (const auto& f : cloud.fields) names += (names.empty() ? "" : " ") + f.name;
  return names;
}

/// Slope and intercept of y = a x + b by least squares, with the RMS residual.
struct Line {
  double slope = 0, intercept = 0, rms = 0;
};
Line fitLine(const std::vector<double>& x, const std::vector<double>& y) {
  const double n = double(x.size());
  double mx = 0, my = 0;
  for (std::size_t i = 0; i < x.size(); ++i) mx += x[i], my += y[i];
  mx /= n, my /= n;
  double sxy = 0, sxx = 0;
  for (std::size_t i = 0; i < x.size(); ++i) sxy += (x[i] - mx) * (y[i] - my), sxx += (x[i] - mx) * (x[i] - mx);
  Line line;
  line.slope = sxx > 0 ? sxy / sxx : 0.0;
  line.intercept = my - line.slope * mx;
  double r2 = 0;
  for (std::size_t i = 0; i < x.size(); ++i) r2 += std::pow(y[i] - (line.slope * x[i] + line.intercept), 2);
  line.rms = std::sqrt(r2 / n);
  return line;
}

/// The PCD header checked before PCL reads the file: PCL 1.13's PCDReader
/// dereferences null on an empty file and trusts the sizes it is given, so
/// what it would crash on is refused here by name (found by tests/fuzz/fuzz_pcd).
void checkPcdHeader(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(path + ": cannot open the PCD file; check the path");
  const std::string bytes{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  const auto refuse = [&](const std::string& problem) {
    throw Error(path + ": not a readable PCD file (" + problem + "); give an organised cloud as PCL's grabbers write it "
                "(FIELDS x y z rgb(a), WIDTH 640, HEIGHT 480)");
  };
  std::size_t at = 0, fields = 0, point_bytes = 0;
  std::vector<std::uint64_t> sizes, counts;
  std::uint64_t width = 0, height = 0, points = 0;
  bool has_points = false;
  int last_entry = -1;
  std::vector<std::string> types;
  std::string data;
  while (data.empty()) {
    if (at >= bytes.size()) refuse("the header has no DATA line");
    const std::size_t eol = std::min(bytes.find('\n', at), bytes.size());
    const std::string text = bytes.substr(at, eol - at);
    std::istringstream line(text);
    at = eol + 1;
    std::string key;
    if (!(line >> key)) {
      // PCL skips an empty line but ends its header at a line of blanks (and then dereferenced null).
      if (!text.empty()) refuse("a header line of blanks only, where PCL would end the header");
      continue;
    }
    if (key[0] == '#') continue;
    // The entries in the order the PCD format fixes, each once (VERSION, COUNT, VIEWPOINT and POINTS
    // optional): PCL's reader crashed on a header with an unknown line and a second VERSION.
    static const char* const kOrder[] = {"VERSION", "FIELDS", "SIZE", "TYPE", "COUNT", "WIDTH", "HEIGHT", "VIEWPOINT", "POINTS", "DATA"};
    std::size_t position = 0;
    while (position < std::size(kOrder) && key != kOrder[position]) ++position;
    if (position == std::size(kOrder)) refuse("the header line '" + key + "' is not a PCD header entry");
    if (int(position) <= last_entry) refuse("the header entry " + key + " is repeated or out of order");
    last_entry = int(position);
    std::vector<std::string> words;
    for (std::string word; line >> word;) words.push_back(word);
    const auto number = [&](const std::string& word, std::uint64_t limit) {
      std::uint64_t value = 0;
      std::size_t used = 0;
      try {
        value = std::stoull(word, &used);
      } catch (const std::exception&) {
        used = 0;
      }
      if (used != word.size() || word[0] == '-' || value > limit)
        refuse(key + " '" + word + "' is not a whole number up to " + std::to_string(limit));
      return value;
    };
    if (key == "FIELDS") {
      fields = words.size();
      // Names as PCL writes them (C identifiers, each once): PCL's reader crashed on a field named '['.
      for (std::size_t i = 0; i < words.size(); ++i) {
        const std::string& w = words[i];
        const bool identifier = (std::isalpha(static_cast<unsigned char>(w[0])) || w[0] == '_') &&
                                std::all_of(w.begin(), w.end(), [](char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_'; });
        if (!identifier) refuse("the field name '" + w + "' is not a name of letters, digits and _");
        if (std::find(words.begin(), words.begin() + std::ptrdiff_t(i), w) != words.begin() + std::ptrdiff_t(i))
          refuse("the field '" + w + "' is given twice");
      }
    } else if (key == "SIZE" || key == "COUNT") {
      auto& list = key == "SIZE" ? sizes : counts;
      for (const auto& w : words) list.push_back(number(w, key == "SIZE" ? 8 : 1u << 20));
    } else if (key == "TYPE") {
      for (const auto& w : words)
        if (w != "I" && w != "U" && w != "F") refuse("TYPE '" + w + "' is not I, U or F");
      types = words;
    } else if (key == "WIDTH" || key == "HEIGHT" || key == "POINTS") {
      if (words.size() != 1) refuse(key + " needs one number");
      const std::uint64_t value = number(words[0], 1u << 28);
      (key == "WIDTH" ? width : key == "HEIGHT" ? height : points) = value;
      has_points = has_points || key == "POINTS";
    } else if (key == "DATA") {
      if (words.size() != 1 || (words[0] != "ascii" && words[0] != "binary" && words[0] != "binary_compressed"))
        refuse("DATA must be ascii, binary or binary_compressed");
      data = words[0];
    }
  }
  if (fields == 0) refuse("no FIELDS");
  if (sizes.size() != fields) refuse("SIZE gives " + std::to_string(sizes.size()) + " sizes for " + std::to_string(fields) + " fields");
  if (!counts.empty() && counts.size() != fields) refuse("COUNT does not give one count a field");
  if (types.size() != fields) refuse("TYPE gives " + std::to_string(types.size()) + " types for " + std::to_string(fields) + " fields");
  for (std::size_t i = 0; i < fields; ++i) {
    if (sizes[i] != 1 && sizes[i] != 2 && sizes[i] != 4 && sizes[i] != 8) refuse("a SIZE other than 1, 2, 4 or 8");
    if (types[i] == "F" && sizes[i] != 4 && sizes[i] != 8) refuse("a TYPE F of SIZE " + std::to_string(sizes[i]) + " (4 or 8)");
    if (!counts.empty() && counts[i] == 0) refuse("a COUNT of 0");
    point_bytes += sizes[i] * (counts.empty() ? 1 : counts[i]);
  }
  if (width == 0 || height == 0) refuse("WIDTH and HEIGHT must be given and above 0");
  if (width * height > (1u << 28)) refuse("WIDTH x HEIGHT above 2^28 points");
  if (has_points && points != width * height) refuse("POINTS is not WIDTH x HEIGHT");
  // PCL's reader goes on reading header entries after DATA: data whose first non-empty line starts
  // with an entry's name (binary bytes "FIELDS...", "COLUMNS...") was taken as header and crashed it.
  for (std::size_t next = at; next < bytes.size();) {
    const std::size_t eol = std::min(bytes.find('\n', next), bytes.size());
    std::istringstream first(bytes.substr(next, eol - next));
    std::string token;
    if (!(first >> token)) {
      next = eol + 1;
      continue;
    }
    for (const char* entry : {"#", "VERSION", "FIELDS", "COLUMNS", "SIZE", "TYPE", "COUNT", "WIDTH", "HEIGHT", "VIEWPOINT",
                              "POINTS", "DATA"})
      if (token.rfind(entry, 0) == 0) refuse("its data starts with '" + std::string(entry) + "', which PCL would read as a header entry");
    break;
  }
  const std::uint64_t left = bytes.size() - std::min(at, bytes.size());
  if (data == "binary" && left < width * height * point_bytes)
    refuse("its binary data holds " + std::to_string(left) + " bytes, WIDTH x HEIGHT points need " +
           std::to_string(width * height * point_bytes) + ": the file is cut short");
  if (data == "binary_compressed") {
    std::uint32_t compressed = 0, uncompressed = 0;
    if (left < 8) refuse("binary_compressed data without its sizes");
    std::memcpy(&compressed, bytes.data() + at, 4), std::memcpy(&uncompressed, bytes.data() + at + 4, 4);
    if (compressed > left - 8 || uncompressed != width * height * point_bytes)
      refuse("its binary_compressed sizes do not match the file and the header");
  }
}

}  // namespace

OrganisedCloud readOrganisedPcd(const std::string& path) {
  checkPcdHeader(path);
  pcl::PCLPointCloud2 blob;
  int loaded = -1;
  try {  // PCL 1.13 throws std::out_of_range from readHeader on some headers instead of returning an error
    loaded = pcl::io::loadPCDFile(path, blob);
  } catch (const std::exception& e) {
    throw Error(path + ": not a readable PCD file (PCL: " + e.what() + "); give an organised cloud as PCL's grabbers "
                "write it (FIELDS x y z rgb(a), WIDTH 640, HEIGHT 480)");
  }
  if (loaded != 0)
    throw Error(path + ": not a readable PCD file (PCL's loadPCDFile failed); give an organised cloud as PCL's grabbers "
                "write it (FIELDS x y z rgb(a), WIDTH 640, HEIGHT 480)");
  if (!hasField(blob, "x") || !hasField(blob, "y") || !hasField(blob, "z"))
    throw Error(path + ": FIELDS " + fieldNames(blob) + " lack x y z; aom import needs the points' coordinates");
  if (blob.height <= 1)
    throw Error(path + ": an unorganised point cloud (WIDTH " + std::to_string(blob.width) + ", HEIGHT " +
                std::to_string(blob.height) + "): aom import needs an organised cloud, one point per pixel of the "
                "depth image (HEIGHT > 1, NaN where there is no return); export organised clouds or import the depth "
                "images (TIFF pairs, TUM folder) instead");
  OrganisedCloud cloud;
  cloud.path = path;
  cloud.width = int(blob.width);
  cloud.height = int(blob.height);
  cloud.has_colour = hasField(blob, "rgb") || hasField(blob, "rgba");
  const std::size_t n = std::size_t(cloud.width) * std::size_t(cloud.height);
  cloud.xyz.resize(n);
  cloud.rgb.assign(3 * n, 128);
  if (cloud.has_colour) {
    pcl::PointCloud<pcl::PointXYZRGB> points;
    pcl::fromPCLPointCloud2(blob, points);
    for (std::size_t i = 0; i < n; ++i) {
      cloud.xyz[i] = points[i].getVector3fMap();
      cloud.rgb[3 * i] = points[i].r, cloud.rgb[3 * i + 1] = points[i].g, cloud.rgb[3 * i + 2] = points[i].b;
    }
  } else {
    pcl::PointCloud<pcl::PointXYZ> points;
    pcl::fromPCLPointCloud2(blob, points);
    for (std::size_t i = 0; i < n; ++i) cloud.xyz[i] = points[i].getVector3fMap();
  }
  return cloud;
}

IntrinsicsFit fitIntrinsics(const OrganisedCloud& cloud) {
  std::vector<double> a, u, b, v;
  for (int row = 0; row < cloud.height; ++row)
    for (int col = 0; col < cloud.width; ++col) {
      const Eigen::Vector3f& p = cloud.xyz[std::size_t(row) * cloud.width + col];
      if (!p.allFinite() || p.z() <= 0.0f) continue;
      a.push_back(double(p.x()) / p.z()), u.push_back(col);
      b.push_back(double(p.y()) / p.z()), v.push_back(row);
    }
  if (a.size() < 100)
    throw Error(cloud.path + ": " + std::to_string(a.size()) + " points with depth (z > 0); the intrinsics need at least "
                "100: give them (--fx --fy --cx --cy or --intrinsics FILE)");
  const Line horizontal = fitLine(a, u), vertical = fitLine(b, v);
  IntrinsicsFit fit;
  fit.K.width = cloud.width, fit.K.height = cloud.height;
  fit.K.fx = horizontal.slope, fit.K.cx = horizontal.intercept;
  fit.K.fy = vertical.slope, fit.K.cy = vertical.intercept;
  fit.rms_px = std::hypot(horizontal.rms, vertical.rms);
  fit.points = a.size();
  if (fit.rms_px > 0.5 || fit.K.fx <= 0 || fit.K.fy <= 0)
    throw Error(cloud.path + ": the points are not a pinhole projection of the grid (u = fx x/z + cx fits with RMS " +
                std::to_string(fit.rms_px) + " px, more than 0.5 px; fx " + std::to_string(fit.K.fx) +
                "); give the intrinsics (--fx --fy --cx --cy or --intrinsics FILE)");
  return fit;
}

RgbdFrame frameFromCloud(const OrganisedCloud& cloud, const Intrinsics& K) {
  RgbdFrame frame;
  frame.intrinsics = K;
  frame.rgb = cloud.rgb;
  frame.depth.resize(cloud.xyz.size());
  for (std::size_t i = 0; i < cloud.xyz.size(); ++i) {
    const float z = cloud.xyz[i].z();
    frame.depth[i] = std::isfinite(z) && z > 0.0f ? z : NAN;
  }
  return frame;
}

}  // namespace aom::scene
