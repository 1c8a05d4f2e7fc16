// Reading PLY vertices back (binary little-endian), for round trips and for
// clouds other tools wrote in that format.
#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>
#include <iterator>
#include <map>
#include <sstream>

#include <aom/errors.hpp>

#include "aom/evaluation/metrics.hpp"

namespace aom::evaluation {

namespace {

struct Property {
  std::string name;
  int size = 0;        // bytes of a scalar, or of a list's items
  char type = 'f';     // 'i' signed, 'u' unsigned, 'f' floating
  int count_size = 0;  // > 0: a list whose count has this many bytes
};

struct Element {
  std::string name;
  std::size_t count = 0;
  std::vector<Property> properties;
};

[[noreturn]] void fail(const std::string& path, const std::string& what) {
  throw Error("readPlyCloud '" + path + "': " + what);
}

// Bytes and class of a PLY scalar type name, or size 0 when unknown.
std::pair<int, char> scalarType(const std::string& t) {
  static const std::map<std::string, std::pair<int, char>> types = {
      {"char", {1, 'i'}},  {"int8", {1, 'i'}},   {"uchar", {1, 'u'}},  {"uint8", {1, 'u'}},
      {"short", {2, 'i'}}, {"int16", {2, 'i'}},  {"ushort", {2, 'u'}}, {"uint16", {2, 'u'}},
      {"int", {4, 'i'}},   {"int32", {4, 'i'}},  {"uint", {4, 'u'}},   {"uint32", {4, 'u'}},
      {"float", {4, 'f'}}, {"float32", {4, 'f'}}, {"double", {8, 'f'}}, {"float64", {8, 'f'}}};
  const auto it = types.find(t);
  return it == types.end() ? std::pair<int, char>{0, 'f'} : it->second;
}

Property parseProperty(std::istringstream& line, const std::string& path) {
  Property p;
  std::string type;
  line >> type;
  if (type == "list") {
    std::string count_type;
    line >> count_type >> type;
    p.count_size = scalarType(count_type).first;
    if (p.count_size == 0) fail(path, "unknown list count type '" + count_type + "'");
  }
  std::tie(p.size, p.type) = scalarType(type);
  if (p.size == 0) fail(path, "unknown property type '" + type + "'");
  line >> p.name;
  return p;
}

// Parses the header; leaves `in` at the first data byte.
std::vector<Element> parseHeader(std::istream& in, const std::string& path) {
  std::string text;
  if (!std::getline(in, text) || text != "ply") fail(path, "not a PLY file (first line is not 'ply')");
  std::vector<Element> elements;
  while (std::getline(in, text)) {
    std::istringstream line(text);
    std::string word;
    line >> word;
    if (word == "end_header") return elements;
    if (word == "format") {
      line >> word;
      if (word != "binary_little_endian")
        fail(path, "format '" + word + "' is not supported; only binary_little_endian (as writePly writes)");
    } else if (word == "element") {
      elements.emplace_back();
      line >> elements.back().name >> elements.back().count;
    } else if (word == "property") {
      if (elements.empty()) fail(path, "a property before any element");
      elements.back().properties.push_back(parseProperty(line, path));
    }
  }
  fail(path, "the header has no end_header line");
}

double scalarAt(const char* data, int size, char type) {
  switch (type == 'f' ? size : (type == 'i' ? -size : 16 + size)) {
    case 4: { float v; std::memcpy(&v, data, 4); return v; }
    case 8: { double v; std::memcpy(&v, data, 8); return v; }
    case -1: return double(std::int8_t(*data));
    case -2: { std::int16_t v; std::memcpy(&v, data, 2); return v; }
    case -4: { std::int32_t v; std::memcpy(&v, data, 4); return v; }
    case 17: return double(std::uint8_t(*data));
    case 18: { std::uint16_t v; std::memcpy(&v, data, 2); return v; }
    case 20: { std::uint32_t v; std::memcpy(&v, data, 4); return v; }
  }
  return 0.0;
}

// Reads one record of `element` at `data` into `values` (scalars by name);
// returns the bytes it spans (lists included).
std::size_t readRecord(const Element& element, const char* data, const char* end, const std::string& path,
                       std::map<std::string, double>& values) {
  std::size_t offset = 0;
  for (const auto& p : element.properties) {
    const std::size_t head = std::size_t(p.count_size > 0 ? p.count_size : p.size);
    if (data + offset + head > end) fail(path, "the file ends inside element '" + element.name + "'");
    if (p.count_size > 0) {
      const auto n = std::size_t(scalarAt(data + offset, p.count_size, 'u'));
      offset += head + n * std::size_t(p.size);
    } else {
      values[p.name] = scalarAt(data + offset, p.size, p.type);
      offset += head;
    }
  }
  if (data + offset > end) fail(path, "the file ends inside element '" + element.name + "'");
  return offset;
}

/// A colour channel as written (float colours outside 0-255 are clamped, NaN is 0): converting
/// an out-of-range value to uint8 directly would be undefined behaviour.
std::uint8_t channel(double value) { return std::uint8_t(std::isnan(value) ? 0.0 : std::clamp(value, 0.0, 255.0)); }

bool hasAll(const Element& e, std::initializer_list<const char*> names) {
  for (const char* name : names) {
    bool found = false;
    for (const auto& p : e.properties) found |= p.name == name && p.count_size == 0;
    if (!found) return false;
  }
  return true;
}

}  // namespace

PointCloud readPlyCloud(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) fail(path, "cannot open it for reading; check the path");
  const std::vector<Element> elements = parseHeader(in, path);
  const std::string body((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const char* data = body.data();
  const char* const end = body.data() + body.size();
  std::map<std::string, double> v;
  for (const auto& e : elements) {
    if (e.name != "vertex") {  // skip elements before the vertices
      if (e.properties.empty()) continue;  // rows of no bytes: nothing to skip (a count of 10^18 would never end)
      for (std::size_t i = 0; i < e.count; ++i) data += readRecord(e, data, end, path, v);
      continue;
    }
    if (!hasAll(e, {"x", "y", "z"})) fail(path, "the vertex element lacks x, y or z");
    const bool colors = hasAll(e, {"red", "green", "blue"}), normals = hasAll(e, {"nx", "ny", "nz"});
    PointCloud cloud;
    for (std::size_t i = 0; i < e.count; ++i) {
      data += readRecord(e, data, end, path, v);
      cloud.xyz.emplace_back(float(v["x"]), float(v["y"]), float(v["z"]));
      if (colors) cloud.rgb.push_back({channel(v["red"]), channel(v["green"]), channel(v["blue"])});
      if (normals) cloud.normals.emplace_back(float(v["nx"]), float(v["ny"]), float(v["nz"]));
    }
    return cloud;
  }
  fail(path, "no vertex element");
}

}  // namespace aom::evaluation
