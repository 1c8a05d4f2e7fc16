// Mesh files as ObjectModels: OBJ (+ MTL + texture image) and PLY (vertex
// colours) for rendering, `*_coacd_*.stl` convex pieces beside them for
// collision. Units are taken as written (metres for the YCB models).
//
// Every problem is a ConfigError("object", ...) naming the file (and the line
// where there is one) and what to do about it: a config naming a broken mesh
// must fail with a message, never crash the run.
#include <aom/errors.hpp>

#include <algorithm>
#include <array>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

#include "object_model.hpp"
#include "objects_image.hpp"

namespace aom::sim {
namespace {

namespace fs = std::filesystem;
using Tokens = std::vector<std::string_view>;

[[noreturn]] void fail(const std::string& message) { throw ConfigError("object", message); }

std::string lower(std::string text) {
  for (char& c : text) c = char(std::tolower(static_cast<unsigned char>(c)));
  return text;
}

std::string quoted(const fs::path& path) { return "'" + path.string() + "'"; }

std::string location(const fs::path& path, int line) { return path.string() + ":" + std::to_string(line); }

std::string readWholeFile(const fs::path& path, const std::string& what) {
  std::ifstream in(path, std::ios::binary);
  if (!in) fail("cannot open " + what + " " + quoted(path) + " for reading; check its permissions");
  std::ostringstream content;
  content << in.rdbuf();
  if (in.bad()) fail("cannot read " + what + " " + quoted(path) + " (I/O error); copy the file again");
  return content.str();
}

/// Splits at spaces and tabs; a token starting with '#' ends the line (comment).
Tokens split(std::string_view line) {
  Tokens tokens;
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t' || line[i] == '\r')) ++i;
    const std::size_t start = i;
    while (i < line.size() && line[i] != ' ' && line[i] != '\t' && line[i] != '\r') ++i;
    if (i == start) break;
    if (line[start] == '#') break;
    tokens.push_back(line.substr(start, i - start));
  }
  return tokens;
}

/// Everything after the keyword, trimmed: file names may contain spaces.
std::string restOfLine(std::string_view line, std::string_view keyword) {
  std::size_t start = line.find(keyword) + keyword.size();
  std::size_t end = line.size();
  while (start < end && std::isspace(static_cast<unsigned char>(line[start]))) ++start;
  while (end > start && std::isspace(static_cast<unsigned char>(line[end - 1]))) --end;
  return std::string(line.substr(start, end - start));
}

/// Calls f(line, number) for every line of text (1-based numbers, '\r' kept for split() to drop).
template <class F>
void forEachLine(const std::string& text, F&& f) {
  std::size_t start = 0;
  for (int number = 1; start < text.size(); ++number) {
    std::size_t end = text.find('\n', start);
    if (end == std::string::npos) end = text.size();
    f(std::string_view(text).substr(start, end - start), number);
    start = end + 1;
  }
}

bool parseNumber(std::string_view token, double& value) {
  if (!token.empty() && token[0] == '+') token.remove_prefix(1);  // from_chars rejects a leading '+'
  const auto result = std::from_chars(token.data(), token.data() + token.size(), value);
  return result.ec == std::errc() && result.ptr == token.data() + token.size() && std::isfinite(value);
}

double numberAt(const Tokens& tokens, std::size_t i, const fs::path& file, int line) {
  double value = 0;
  if (i >= tokens.size()) {
    fail(location(file, line) + ": '" + std::string(tokens[0]) + "' line has too few numbers (needs at least " +
         std::to_string(i) + "); fix or remove the line");
  }
  if (!parseNumber(tokens[i], value)) {
    fail(location(file, line) + ": cannot read '" + std::string(tokens[i]) +
         "' as a finite number; fix the line (a decimal point, not a comma)");
  }
  return value;
}

/// Unique points in a fixed order, so that hull inputs stay small and deterministic.
std::vector<Eigen::Vector3f> uniquePoints(std::vector<Eigen::Vector3f> points) {
  auto less = [](const Eigen::Vector3f& a, const Eigen::Vector3f& b) {
    return std::lexicographical_compare(a.data(), a.data() + 3, b.data(), b.data() + 3);
  };
  std::sort(points.begin(), points.end(), less);
  points.erase(std::unique(points.begin(), points.end()), points.end());
  return points;
}

void requireFaces(const RenderMesh& mesh, const fs::path& path, const std::string& how) {
  if (mesh.faces.empty()) {
    fail("mesh file " + quoted(path) + " has no faces (" + how +
         "); a mesh for an object needs triangles: export the surface, not only its points");
  }
}

// ---------------------------------------------------------------- OBJ + MTL

struct Material {
  std::string map_kd;  ///< as written in the MTL
  fs::path mtl;        ///< the MTL that defined it
  int line = 0;        ///< of the map_Kd statement
};

struct ObjReader {
  fs::path path;
  std::vector<Eigen::Vector3f> positions;
  std::vector<Eigen::Vector2f> uvs;
  std::vector<std::string> mtllibs;
  std::vector<std::string> used_materials;  ///< in order of first use
  RenderMesh mesh;                          ///< un-welded: one vertex per (position, uv) pair
  std::unordered_map<std::uint64_t, std::int32_t> corner_vertex;
  bool any_uv = false;

  /// OBJ indices start at 1; negative ones count back from the last element defined so far.
  std::size_t resolve(std::string_view token, std::size_t defined, const char* what, int line) const {
    long index = 0;
    const auto result = std::from_chars(token.data(), token.data() + token.size(), index);
    if (result.ec != std::errc() || result.ptr != token.data() + token.size()) {
      fail(location(path, line) + ": cannot read '" + std::string(token) + "' as a " + what +
           " index; a face corner is v, v/vt, v/vt/vn or v//vn");
    }
    const long resolved = index > 0 ? index - 1 : long(defined) + index;
    if (index == 0 || resolved < 0 || resolved >= long(defined)) {
      fail(location(path, line) + ": " + what + " index " + std::to_string(index) + " is out of range: " +
           std::to_string(defined) + " " + what + " entries are defined before this line (OBJ indices start at 1, " +
           "negative ones count back from the last); fix the face or re-export the mesh");
    }
    return std::size_t(resolved);
  }

  std::int32_t corner(std::string_view token, int line) {
    const std::size_t slash = token.find('/');
    const std::size_t p = resolve(token.substr(0, slash), positions.size(), "v", line);
    long t = -1;
    if (slash != std::string_view::npos) {
      const std::string_view rest = token.substr(slash + 1);
      const std::string_view uv = rest.substr(0, rest.find('/'));  // the normal index is ignored
      if (!uv.empty()) t = long(resolve(uv, uvs.size(), "vt", line));
    }
    const std::uint64_t key = (std::uint64_t(p) << 32) | std::uint64_t(std::uint32_t(t + 1));
    const auto [it, inserted] = corner_vertex.emplace(key, std::int32_t(mesh.positions.size()));
    if (inserted) {
      mesh.positions.push_back(positions[p]);
      mesh.uvs.push_back(t >= 0 ? uvs[std::size_t(t)] : Eigen::Vector2f::Zero());  // no vt: (0, 0)
      any_uv = any_uv || t >= 0;
    }
    return it->second;
  }

  void face(const Tokens& tokens, int line) {
    if (tokens.size() < 4) {
      fail(location(path, line) + ": a face needs at least 3 corners, this one has " +
           std::to_string(tokens.size() - 1) + "; fix or remove the line");
    }
    std::vector<std::int32_t> corners;
    for (std::size_t i = 1; i < tokens.size(); ++i) corners.push_back(corner(tokens[i], line));
    for (std::size_t i = 1; i + 1 < corners.size(); ++i) {  // a fan: exact for the convex polygons exporters write
      mesh.faces.push_back({corners[0], corners[i], corners[i + 1]});
    }
  }

  void line(std::string_view text, int number) {
    const Tokens tokens = split(text);
    if (tokens.empty()) return;
    const std::string_view key = tokens[0];
    if (key == "v") {
      positions.emplace_back(float(numberAt(tokens, 1, path, number)), float(numberAt(tokens, 2, path, number)),
                             float(numberAt(tokens, 3, path, number)));
      if (!positions.back().allFinite()) fail(location(path, number) + ": the vertex is beyond float range; fix it");
    } else if (key == "vt") {
      const float v = tokens.size() > 2 ? float(numberAt(tokens, 2, path, number)) : 0.0f;
      uvs.emplace_back(float(numberAt(tokens, 1, path, number)), v);
      if (!uvs.back().allFinite()) fail(location(path, number) + ": the texture coordinate is beyond float range");
    } else if (key == "f") {
      face(tokens, number);
    } else if (key == "mtllib") {
      for (std::size_t i = 1; i < tokens.size(); ++i) mtllibs.emplace_back(tokens[i]);
    } else if (key == "usemtl" && tokens.size() > 1) {
      const std::string name = restOfLine(text, "usemtl");
      if (std::find(used_materials.begin(), used_materials.end(), name) == used_materials.end()) {
        used_materials.push_back(name);
      }
    }
    // vn, o, g, s, l, p and unknown statements do not matter for rendering.
  }
};

/// The map_Kd value without options such as "-s 1 1 1": the file name is last.
std::string textureFileOf(const std::string& map_kd) {
  if (map_kd.empty() || map_kd[0] != '-') return map_kd;
  const Tokens tokens = split(map_kd);
  return tokens.empty() ? std::string() : std::string(tokens.back());
}

void readMtl(const fs::path& mtl, std::map<std::string, Material>& materials, std::vector<std::string>& order) {
  const std::string text = readWholeFile(mtl, "material library");
  std::string current;
  forEachLine(text, [&](std::string_view line, int number) {
    const Tokens tokens = split(line);
    if (tokens.empty()) return;
    if (tokens[0] == "newmtl") {
      current = restOfLine(line, "newmtl");
      if (materials.emplace(current, Material{"", mtl, number}).second) order.push_back(current);
    } else if (lower(std::string(tokens[0])) == "map_kd" && !current.empty()) {  // some exporters write map_kd
      Material& m = materials[current];
      if (m.mtl == mtl && m.map_kd.empty()) m = Material{textureFileOf(restOfLine(line, tokens[0])), mtl, number};
    }
  });
}

/// Objects carry one texture. With several textured materials the first one
/// named by usemtl (or, without usemtl, the first defined) wins and the faces
/// of the others sample it too: a known limitation, fine for scanned models,
/// which have one texture each. Undefined or untextured materials are skipped,
/// as OBJ viewers do.
Texture loadObjTexture(const ObjReader& obj) {
  std::map<std::string, Material> materials;
  std::vector<std::string> order;
  for (const std::string& name : obj.mtllibs) {
    const fs::path mtl = obj.path.parent_path() / fs::path(name);
    if (!fs::is_regular_file(mtl)) {
      fail("material library " + quoted(mtl) + " named by 'mtllib " + name + "' in " + quoted(obj.path) +
           " not found; put the .mtl beside the .obj or fix the mtllib line");
    }
    readMtl(mtl, materials, order);
  }
  const std::vector<std::string>& candidates = obj.used_materials.empty() ? order : obj.used_materials;
  for (const std::string& name : candidates) {
    const auto it = materials.find(name);
    if (it == materials.end() || it->second.map_kd.empty()) continue;  // untextured or undefined material
    std::string file = it->second.map_kd;
    std::replace(file.begin(), file.end(), '\\', '/');  // MTLs written on Windows
    const fs::path image = it->second.mtl.parent_path() / fs::path(file);
    const std::string named_by = "named by map_Kd at " + location(it->second.mtl, it->second.line);
    if (!fs::is_regular_file(image)) {
      fail("texture image " + quoted(image) + " " + named_by + " not found; put the image there or fix map_Kd");
    }
    Texture texture = readTextureImage(image.string());
    if (texture.empty()) {
      fail("cannot decode texture image " + quoted(image) + " " + named_by +
           "; re-save it as PNG or JPG (8-bit RGB)");
    }
    return texture;
  }
  return {};
}

ObjectModel loadObj(const fs::path& path) {
  ObjReader obj;
  obj.path = path;
  const std::string text = readWholeFile(path, "mesh file");
  forEachLine(text, [&](std::string_view line, int number) { obj.line(line, number); });
  requireFaces(obj.mesh, path, "no 'f' lines");
  ObjectModel model;
  model.texture = loadObjTexture(obj);
  model.mesh = std::move(obj.mesh);
  // Without a texture the UVs would point into nothing; the renderer then uses its plain colour.
  if (!obj.any_uv || model.texture.empty()) model.mesh.uvs.clear();
  return model;
}

// ---------------------------------------------------------------- PLY

enum class PlyType { Int8, UInt8, Int16, UInt16, Int32, UInt32, Float32, Float64 };

std::size_t sizeOf(PlyType type) {
  static const std::size_t kSizes[] = {1, 1, 2, 2, 4, 4, 4, 8};
  return kSizes[int(type)];
}

struct PlyProperty {
  std::string name;
  PlyType type = PlyType::Float32;
  bool is_list = false;
  PlyType count_type = PlyType::UInt8;
};

struct PlyElement {
  std::string name;
  std::size_t count = 0;
  std::vector<PlyProperty> properties;
};

struct PlyHeader {
  bool ascii = true;
  std::vector<PlyElement> elements;
  std::size_t body_offset = 0;  ///< first byte after "end_header\n"
  int body_line = 0;            ///< line number of the first body line (ascii)
};

PlyType plyType(std::string_view name, const fs::path& path, int line) {
  static const std::pair<const char*, PlyType> kNames[] = {
      {"char", PlyType::Int8},     {"int8", PlyType::Int8},       {"uchar", PlyType::UInt8},
      {"uint8", PlyType::UInt8},   {"short", PlyType::Int16},     {"int16", PlyType::Int16},
      {"ushort", PlyType::UInt16}, {"uint16", PlyType::UInt16},   {"int", PlyType::Int32},
      {"int32", PlyType::Int32},   {"uint", PlyType::UInt32},     {"uint32", PlyType::UInt32},
      {"float", PlyType::Float32}, {"float32", PlyType::Float32}, {"double", PlyType::Float64},
      {"float64", PlyType::Float64}};
  for (const auto& [text, type] : kNames) {
    if (name == text) return type;
  }
  fail(location(path, line) + ": unknown PLY property type '" + std::string(name) +
       "'; use char, uchar, short, ushort, int, uint, float or double");
}

void headerLine(const Tokens& tokens, PlyHeader& header, const fs::path& path, int line, std::size_t file_size) {
  const std::string_view key = tokens[0];
  if (key == "format") {
    const std::string format = tokens.size() > 1 ? std::string(tokens[1]) : "";
    if (format != "ascii" && format != "binary_little_endian") {
      fail(location(path, line) + ": PLY format '" + format +
           "' is not supported; save the file as ascii or binary_little_endian (e.g. with MeshLab)");
    }
    header.ascii = format == "ascii";
  } else if (key == "element") {
    double count = 0;
    if (tokens.size() < 3) fail(location(path, line) + ": malformed element line; expected 'element NAME COUNT'");
    if (!parseNumber(tokens[2], count) || count < 0 || count != std::floor(count)) {
      fail(location(path, line) + ": element count '" + std::string(tokens[2]) + "' is not a whole number");
    }
    // Every row takes at least a byte: a larger count is damage, and converting 1e22 to size_t
    // would be undefined behaviour (found by tests/fuzz/fuzz_mesh_ply).
    if (count > double(file_size)) {
      fail(location(path, line) + ": element count '" + std::string(tokens[2]) + "' is more than the file's " +
           std::to_string(file_size) + " bytes can hold; the file is damaged");
    }
    header.elements.push_back({std::string(tokens[1]), std::size_t(count), {}});
  } else if (key == "property") {
    if (header.elements.empty() || tokens.size() < 3 || (tokens[1] == "list" && tokens.size() < 5)) {
      fail(location(path, line) + ": malformed property line; expected 'property TYPE NAME' or "
                                  "'property list COUNT_TYPE INDEX_TYPE NAME' after an element line");
    }
    PlyProperty property;
    property.is_list = tokens[1] == "list";
    if (property.is_list) property.count_type = plyType(tokens[2], path, line);
    property.type = plyType(tokens[property.is_list ? 3 : 1], path, line);
    property.name = std::string(tokens.back());
    header.elements.back().properties.push_back(property);
  } else if (key != "comment" && key != "obj_info") {
    fail(location(path, line) + ": unexpected PLY header line '" + std::string(key) +
         "'; the header allows format, element, property, comment, obj_info and end_header");
  }
}

PlyHeader readPlyHeader(const std::string& data, const fs::path& path) {
  PlyHeader header;
  std::size_t pos = 0;
  for (int line = 1;; ++line) {
    const std::size_t end = data.find('\n', pos);
    if (end == std::string::npos) fail("PLY file " + quoted(path) + " has no 'end_header' line; the file is cut off");
    const Tokens tokens = split(std::string_view(data).substr(pos, end - pos));
    pos = end + 1;
    if (line == 1) {
      if (tokens.size() != 1 || tokens[0] != "ply") {
        fail(quoted(path) + " does not start with 'ply'; it is not a PLY file (or not a mesh at all)");
      }
      continue;
    }
    if (tokens.empty()) continue;
    if (tokens[0] == "end_header") {
      header.body_offset = pos;
      header.body_line = line + 1;
      return header;
    }
    headerLine(tokens, header, path, line, data.size());
  }
}

/// Reads the values of a PLY body one by one: ascii (one element per line) or
/// binary little endian, always bounds-checked.
class PlyBody {
 public:
  PlyBody(const std::string& data, const PlyHeader& header, const fs::path& path)
      : data_(data), pos_(header.body_offset), ascii_(header.ascii), line_(header.body_line - 1), path_(path) {}

  /// Starts the next element (ascii: the next non-empty line).
  void beginRow() {
    if (!ascii_) return;
    do {
      if (pos_ >= data_.size()) cutOff();
      std::size_t end = data_.find('\n', pos_);
      if (end == std::string::npos) end = data_.size();
      tokens_ = split(std::string_view(data_).substr(pos_, end - pos_));
      pos_ = end + 1;
      ++line_;
    } while (tokens_.empty());
    next_ = 0;
  }

  double read(PlyType type) { return ascii_ ? readAscii() : readBinary(type); }

  std::string where() const {
    return ascii_ ? location(path_, line_) : path_.string() + " (binary, byte " + std::to_string(pos_) + ")";
  }

 private:
  [[noreturn]] void cutOff() const {
    fail("PLY file " + quoted(path_) + " ends before all elements the header announces; the file is cut off: " +
         "export it again");
  }

  double readAscii() {
    double value = 0;
    if (next_ >= tokens_.size()) fail(where() + ": the line has fewer values than the header's properties");
    if (!parseNumber(tokens_[next_], value)) {
      fail(where() + ": cannot read '" + std::string(tokens_[next_]) + "' as a number");
    }
    ++next_;
    return value;
  }

  template <class T>
  double take() {
    T value;
    std::memcpy(&value, data_.data() + pos_, sizeof(T));  // little endian, as is the host (x86, arm64)
    pos_ += sizeof(T);
    return double(value);
  }

  double readBinary(PlyType type) {
    if (pos_ + sizeOf(type) > data_.size()) cutOff();
    switch (type) {
      case PlyType::Int8: return take<std::int8_t>();
      case PlyType::UInt8: return take<std::uint8_t>();
      case PlyType::Int16: return take<std::int16_t>();
      case PlyType::UInt16: return take<std::uint16_t>();
      case PlyType::Int32: return take<std::int32_t>();
      case PlyType::UInt32: return take<std::uint32_t>();
      case PlyType::Float32: return take<float>();
      default: return take<double>();
    }
  }

  const std::string& data_;
  std::size_t pos_;
  bool ascii_;
  int line_;
  fs::path path_;
  Tokens tokens_;
  std::size_t next_ = 0;
};

std::uint8_t colourChannel(double value, PlyType type) {
  const bool unit_range = type == PlyType::Float32 || type == PlyType::Float64;  // float colours are 0..1
  const double scaled = unit_range ? value * 255.0 : value;
  return std::uint8_t(std::lround(std::clamp(scaled, 0.0, 255.0)));
}

void readPlyVertices(PlyBody& body, const PlyElement& element, RenderMesh& mesh, const fs::path& path) {
  auto find = [&](std::initializer_list<const char*> names) {
    for (std::size_t i = 0; i < element.properties.size(); ++i) {
      for (const char* name : names) {
        if (element.properties[i].name == name && !element.properties[i].is_list) return int(i);
      }
    }
    return -1;
  };
  const int x = find({"x"}), y = find({"y"}), z = find({"z"});
  const int r = find({"red", "diffuse_red"}), g = find({"green", "diffuse_green"}), b = find({"blue", "diffuse_blue"});
  if (x < 0 || y < 0 || z < 0) fail("PLY file " + quoted(path) + ": the vertex element has no x, y and z properties");
  const bool coloured = r >= 0 && g >= 0 && b >= 0;
  std::vector<double> values(element.properties.size());
  for (std::size_t v = 0; v < element.count; ++v) {
    body.beginRow();
    for (std::size_t i = 0; i < element.properties.size(); ++i) {
      const PlyProperty& property = element.properties[i];
      if (!property.is_list) {
        values[i] = body.read(property.type);
        continue;
      }
      for (double n = body.read(property.count_type); n > 0; --n) body.read(property.type);  // skipped
    }
    mesh.positions.emplace_back(float(values[x]), float(values[y]), float(values[z]));
    if (!mesh.positions.back().allFinite()) fail(body.where() + ": vertex " + std::to_string(v) + " is not finite");
    if (coloured) {
      const auto& p = element.properties;
      mesh.colors.push_back({colourChannel(values[r], p[r].type), colourChannel(values[g], p[g].type),
                             colourChannel(values[b], p[b].type)});
    }
  }
}

void readPlyFaces(PlyBody& body, const PlyElement& element, RenderMesh& mesh) {
  std::size_t list = element.properties.size();
  for (std::size_t i = 0; i < element.properties.size(); ++i) {
    const PlyProperty& p = element.properties[i];
    if (p.is_list && (p.name == "vertex_indices" || p.name == "vertex_index")) list = i;
  }
  if (list == element.properties.size()) {
    fail(body.where() + ": the face element has no 'property list ... vertex_indices' (or vertex_index)");
  }
  std::vector<std::int32_t> corners;
  for (std::size_t f = 0; f < element.count; ++f) {
    body.beginRow();
    for (std::size_t i = 0; i < element.properties.size(); ++i) {
      const PlyProperty& p = element.properties[i];
      if (!p.is_list) {
        body.read(p.type);
        continue;
      }
      const double n = body.read(p.count_type);
      corners.clear();
      for (double k = 0; k < n; ++k) {
        const double index = body.read(p.type);
        if (i != list) continue;
        if (index < 0 || index >= double(mesh.positions.size()) || index != std::floor(index)) {
          fail(body.where() + ": face " + std::to_string(f) + " uses vertex index " + std::to_string(long(index)) +
               ", out of range: the file has " + std::to_string(mesh.positions.size()) +
               " vertices (indices start at 0); fix the face or re-export the mesh");
        }
        corners.push_back(std::int32_t(index));
      }
      if (i != list) continue;
      if (corners.size() < 3) fail(body.where() + ": face " + std::to_string(f) + " has fewer than 3 corners");
      for (std::size_t k = 1; k + 1 < corners.size(); ++k) {
        mesh.faces.push_back({corners[0], corners[k], corners[k + 1]});
      }
    }
  }
}

/// Skips an element we do not use (edges, materials, ...), value by value.
void skipPlyElement(PlyBody& body, const PlyElement& element) {
  for (std::size_t e = 0; e < element.count; ++e) {
    body.beginRow();
    for (const PlyProperty& p : element.properties) {
      const double n = p.is_list ? body.read(p.count_type) : 1.0;
      for (double k = 0; k < n; ++k) body.read(p.type);
    }
  }
}

ObjectModel loadPly(const fs::path& path) {
  const std::string data = readWholeFile(path, "mesh file");
  const PlyHeader header = readPlyHeader(data, path);
  // A count beyond the file's size cannot be real; refusing it early keeps a
  // corrupt header from reserving gigabytes.
  for (const PlyElement& element : header.elements) {
    if (element.count > data.size()) {
      fail("PLY file " + quoted(path) + ": the header announces " + std::to_string(element.count) + " '" +
           element.name + "' elements but the file has only " + std::to_string(data.size()) + " bytes; it is corrupt");
    }
  }
  ObjectModel model;
  PlyBody body(data, header, path);
  for (const PlyElement& element : header.elements) {
    if (element.name == "vertex") {
      readPlyVertices(body, element, model.mesh, path);
    } else if (element.name == "face") {
      readPlyFaces(body, element, model.mesh);
    } else {
      skipPlyElement(body, element);
    }
  }
  requireFaces(model.mesh, path, "no 'face' elements");
  return model;
}

// ---------------------------------------------------------------- STL (collision)

std::vector<Eigen::Vector3f> readBinaryStl(const std::string& data, std::uint32_t triangles) {
  std::vector<Eigen::Vector3f> points;
  points.reserve(std::size_t(triangles) * 3);
  for (std::uint32_t t = 0; t < triangles; ++t) {
    const char* record = data.data() + 84 + std::size_t(t) * 50;  // normal, 3 vertices, attribute bytes
    for (int v = 0; v < 3; ++v) {
      float xyz[3];
      std::memcpy(xyz, record + 12 + v * 12, sizeof(xyz));
      points.emplace_back(xyz[0], xyz[1], xyz[2]);
    }
  }
  return points;
}

std::vector<Eigen::Vector3f> readAsciiStl(const std::string& data, const fs::path& path) {
  std::vector<Eigen::Vector3f> points;
  forEachLine(data, [&](std::string_view line, int number) {
    const Tokens tokens = split(line);
    if (tokens.empty() || tokens[0] != "vertex") return;
    points.emplace_back(float(numberAt(tokens, 1, path, number)), float(numberAt(tokens, 2, path, number)),
                        float(numberAt(tokens, 3, path, number)));
  });
  return points;
}

/// The distinct vertices of an STL file, binary or ASCII.
std::vector<Eigen::Vector3f> readStlPoints(const fs::path& path) {
  const std::string data = readWholeFile(path, "collision STL");
  std::vector<Eigen::Vector3f> points;
  std::uint32_t triangles = 0;
  if (data.size() >= 84) std::memcpy(&triangles, data.data() + 80, sizeof(triangles));
  // Size decides, not the first word: many binary STLs start their header with "solid" too.
  if (data.size() >= 84 && data.size() == 84 + std::size_t(triangles) * 50) {
    points = readBinaryStl(data, triangles);
  } else if (const Tokens first = split(std::string_view(data).substr(0, 80)); !first.empty() && first[0] == "solid") {
    points = readAsciiStl(data, path);
  } else {
    fail("collision STL " + quoted(path) + " is unreadable: neither a binary STL (84 + 50 x triangles bytes, it has " +
         std::to_string(data.size()) + ") nor an ASCII STL starting with 'solid'; re-export it or delete it");
  }
  for (const Eigen::Vector3f& p : points) {
    if (!p.allFinite()) fail("collision STL " + quoted(path) + " has a non-finite vertex; re-export it");
  }
  points = uniquePoints(std::move(points));
  if (points.size() < 4) {
    fail("collision STL " + quoted(path) + " has " + std::to_string(points.size()) +
         " distinct vertices; a convex part needs at least 4 around a volume: re-export it or delete it");
  }
  return points;
}

bool isCoacdPart(const fs::path& file) {
  return lower(file.extension().string()) == ".stl" && file.stem().string().find("_coacd_") != std::string::npos;
}

/// Facet planes (n, d: n.x <= d inside) of the convex hull of a few points, by
/// brute force over point triples; empty when there are too many points or
/// they span no volume.
std::vector<Eigen::Vector4d> hullPlanes(const std::vector<Eigen::Vector3f>& points_f) {
  std::vector<Eigen::Vector4d> planes;
  const std::size_t n = points_f.size();
  if (n < 4 || n > 128) return planes;
  std::vector<Eigen::Vector3d> p;
  for (const auto& q : points_f) p.push_back(q.cast<double>());
  constexpr double kEps = 1e-7;  // m; coplanar points on a facet
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = i + 1; j < n; ++j)
      for (std::size_t k = j + 1; k < n; ++k) {
        Eigen::Vector3d normal = (p[j] - p[i]).cross(p[k] - p[i]);
        if (normal.norm() < 1e-10) continue;
        normal.normalize();
        double above = 0, below = 0;
        for (const auto& q : p) {
          const double s = normal.dot(q - p[i]);
          above = std::max(above, s), below = std::min(below, s);
        }
        if (above > kEps && below < -kEps) continue;  // points on both sides: not a facet
        if (above > kEps) normal = -normal;
        const Eigen::Vector4d plane(normal.x(), normal.y(), normal.z(), normal.dot(p[i]));
        bool known = false;
        for (const auto& other : planes) known |= (other - plane).norm() < 1e-6;
        if (!known) planes.push_back(plane);
      }
  return planes;
}

/// How far a point lies outside a hull (negative: inside), the largest facet
/// distance: exact inside and across a facet, a lower bound near edges.
double outside(const std::vector<Eigen::Vector4d>& planes, const Eigen::Vector3d& x) {
  double worst = -std::numeric_limits<double>::infinity();
  for (const auto& plane : planes) worst = std::max(worst, plane.head<3>().dot(x) - plane.w());
  return worst;
}

/// The points of `points` that lie furthest along 256 directions spread over
/// the sphere (a Fibonacci lattice): the hull's shape in a few hundred points.
/// MuJoCo 2.2 lets a hull of thousands of scanned vertices sink into the table
/// (the cracker box rests tilted) and then blows up.
std::vector<Eigen::Vector3f> supportPoints(const std::vector<Eigen::Vector3f>& points) {
  constexpr int kDirections = 256;
  std::vector<Eigen::Vector3f> extreme;
  for (int i = 0; i < kDirections; ++i) {
    const double z = 1.0 - (2.0 * i + 1.0) / kDirections, r = std::sqrt(1.0 - z * z);
    const double phi = i * M_PI * (3.0 - std::sqrt(5.0));
    const Eigen::Vector3f d(float(r * std::cos(phi)), float(r * std::sin(phi)), float(z));
    std::size_t best = 0;
    for (std::size_t k = 1; k < points.size(); ++k)
      if (points[k].dot(d) > points[best].dot(d)) best = k;
    extreme.push_back(points[best]);
  }
  return uniquePoints(std::move(extreme));
}

/// Convex decompositions are approximations: the YCB `*_coacd_*` parts have
/// 18 vertices each and stand up to 1.5 mm below the scanned bottom of the
/// cracker box, so unrefitted its bottom is a bulge that it rocks on and
/// topples from after a few pushes. Each part's points become the mesh
/// vertices that belong to it: the vertices within `kShare` of the part's hull
/// (so parts cut by a plane still touch), and each other vertex with the part
/// it lies nearest. The hulls then follow the scanned surface; a part that
/// would get too few vertices keeps its own points.
void fitPartsToMesh(std::vector<CollisionPart>& parts, const RenderMesh& mesh) {
  constexpr double kShare = 0.002;  // m
  std::vector<std::vector<Eigen::Vector4d>> planes;
  for (const CollisionPart& part : parts) planes.push_back(hullPlanes(part.points));
  for (const auto& p : planes)
    if (p.empty()) return;  // a part too large or flat for the brute-force hull: keep the decomposition as it is
  std::vector<std::vector<Eigen::Vector3f>> members(parts.size());
  for (const Eigen::Vector3f& v : uniquePoints(mesh.positions)) {
    std::size_t nearest = 0;
    double best = std::numeric_limits<double>::infinity();
    bool shared = false;
    for (std::size_t k = 0; k < parts.size(); ++k) {
      const double d = outside(planes[k], v.cast<double>());
      if (d <= kShare) members[k].push_back(v), shared = true;
      if (d < best) best = d, nearest = k;
    }
    if (!shared) members[nearest].push_back(v);
  }
  for (std::size_t k = 0; k < parts.size(); ++k)
    if (members[k].size() >= 10) parts[k].points = supportPoints(members[k]);
}

/// One ConvexHull part per `*_coacd_*.stl` beside the mesh, in name order,
/// fitted to the mesh's vertices (fitPartsToMesh); without any, the hull of
/// all mesh vertices. All STLs of the folder count, so keep one object per
/// folder (as the YCB layout does).
std::vector<CollisionPart> collisionParts(const fs::path& mesh_path, const RenderMesh& mesh) {
  std::vector<fs::path> files;
  std::error_code error;
  const fs::path folder = mesh_path.parent_path().empty() ? fs::path(".") : mesh_path.parent_path();
  for (const fs::directory_entry& entry : fs::directory_iterator(folder, error)) {
    if (entry.is_regular_file(error) && isCoacdPart(entry.path())) files.push_back(entry.path());
  }
  std::sort(files.begin(), files.end());
  std::vector<CollisionPart> parts;
  for (const fs::path& file : files) {
    CollisionPart part;
    part.points = readStlPoints(file);
    parts.push_back(std::move(part));
  }
  if (parts.empty()) {
    CollisionPart hull;
    hull.points = uniquePoints(mesh.positions);
    parts.push_back(std::move(hull));
  } else {
    fitPartsToMesh(parts, mesh);
  }
  return parts;
}

/// The file's stem; YCB meshes are all called textured.obj, so their folder names them.
std::string objectName(const fs::path& path) {
  const std::string stem = path.stem().string();
  if (stem != "textured") return stem;
  const std::string folder = fs::absolute(path).parent_path().filename().string();
  return folder.empty() ? stem : folder;
}

void checkMeshPath(const fs::path& path) {
  if (path.empty()) fail("the mesh path is empty; give a .obj or .ply file, e.g. object: mesh:models/box.obj");
  std::error_code error;
  if (fs::is_directory(path, error)) {
    fail("mesh path " + quoted(path) + " is a folder; name the .obj or .ply file inside it");
  }
  if (!fs::exists(path, error)) {
    fail("mesh file " + quoted(path) + " not found (looked at " + quoted(fs::absolute(path, error)) +
         "); check the path or use a generated object");
  }
}

}  // namespace

ObjectModel loadMeshObject(const std::string& path_text) {
  const fs::path path(path_text);
  checkMeshPath(path);
  const std::string extension = lower(path.extension().string());
  ObjectModel model;
  if (extension == ".obj") {
    model = loadObj(path);
  } else if (extension == ".ply") {
    model = loadPly(path);
  } else {
    fail("mesh file " + quoted(path) + " has the extension '" + path.extension().string() +
         "'; supported are .obj (with its .mtl and texture image) and .ply (vertex colours); convert it, e.g. "
         "with MeshLab");
  }
  model.name = objectName(path);
  model.source = path_text;
  model.collision = collisionParts(path, model.mesh);
  model.default_mass_kg = 0.3;  // an assumption for any household object; configs override it
  return model;
}

}  // namespace aom::sim
