// PLY meshes (ASCII or binary, either byte order) with vertex colours.
#include "mesh_files.hpp"

#include <array>
#include <cstdio>
#include <cstring>
#include <limits>

namespace aom::sim {
namespace {

/// A vertex index as the file gave it (2, 2.5, 1.1e+68): a double far beyond
/// any integer type cannot be converted to one (undefined behaviour).
std::string indexText(double index) {
  char text[32];
  std::snprintf(text, sizeof text, "%.17g", index);
  return text;
}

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
          fail(body.where() + ": face " + std::to_string(f) + " uses vertex index " + indexText(index) +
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

}  // namespace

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

}  // namespace aom::sim
