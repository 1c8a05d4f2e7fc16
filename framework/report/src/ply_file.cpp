#include "ply_file.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>
#include <sstream>

#include <aom/errors.hpp>

namespace aom::report {
namespace {

struct Property {
  std::string name, type, list_count_type;  ///< list_count_type empty: a scalar
};

struct Element {
  std::string name;
  std::size_t count = 0;
  std::vector<Property> properties;
};

std::size_t sizeOf(const std::string& type, const std::string& file) {
  if (type == "char" || type == "uchar" || type == "int8" || type == "uint8") return 1;
  if (type == "short" || type == "ushort" || type == "int16" || type == "uint16") return 2;
  if (type == "int" || type == "uint" || type == "float" || type == "int32" || type == "uint32" || type == "float32") return 4;
  if (type == "double" || type == "float64") return 8;
  throw Error(file + ": unknown PLY property type '" + type + "'");
}

template <typename T>
double as(const char* bytes) {
  T value;
  std::memcpy(&value, bytes, sizeof value);
  return double(value);
}

double readScalar(std::istream& in, const std::string& type, const std::string& file) {
  char bytes[8];
  const std::size_t size = sizeOf(type, file);
  if (!in.read(bytes, std::streamsize(size))) throw Error(file + ": the file ends inside its data; it is cut short, write it again");
  if (type == "char" || type == "int8") return as<std::int8_t>(bytes);
  if (type == "uchar" || type == "uint8") return as<std::uint8_t>(bytes);
  if (type == "short" || type == "int16") return as<std::int16_t>(bytes);
  if (type == "ushort" || type == "uint16") return as<std::uint16_t>(bytes);
  if (type == "int" || type == "int32") return as<std::int32_t>(bytes);
  if (type == "uint" || type == "uint32") return as<std::uint32_t>(bytes);
  if (type == "float" || type == "float32") return as<float>(bytes);
  return as<double>(bytes);
}

/// A count or vertex index read from the data: a whole number from 0 to `limit`, else the file is damaged.
std::size_t wholeNumber(double value, double limit, const char* what, const std::string& file) {
  if (!(value >= 0.0 && value <= limit) || value != std::floor(value))
    throw Error(file + ": a " + what + " in the PLY data is " + std::to_string(value) +
                ", not a whole number from 0 to " + std::to_string(std::uint64_t(limit)) + "; the file is damaged, write it again");
  return std::size_t(value);
}

/// A colour channel: 0-255 as written (values outside are clamped, NaN is 0).
std::uint8_t channel(double value) { return std::uint8_t(std::isnan(value) ? 0.0 : std::clamp(value, 0.0, 255.0)); }

std::vector<Element> readHeader(std::istream& in, const std::string& file) {
  std::string line;
  if (!std::getline(in, line) || line != "ply") throw Error(file + ": not a PLY file (the first line is not 'ply')");
  std::vector<Element> elements;
  while (std::getline(in, line) && line != "end_header") {
    std::istringstream words(line);
    std::string word;
    words >> word;
    if (word == "format") {
      words >> word;
      if (word != "binary_little_endian")
        throw Error(file + ": PLY format '" + word + "'; the report reads binary_little_endian, as aom writes it");
    } else if (word == "element") {
      Element e;
      if (!(words >> e.name >> e.count))
        throw Error(file + ": the PLY header line '" + line + "' is not 'element NAME COUNT'");
      elements.push_back(e);
    } else if (word == "property" && !elements.empty()) {
      Property p;
      words >> p.type;
      if (p.type == "list") words >> p.list_count_type >> p.type;
      words >> p.name;
      elements.back().properties.push_back(p);
    }
  }
  if (line != "end_header") throw Error(file + ": the PLY header has no end_header line");
  // Every element's rows take at least one byte each: a count beyond what the file holds is refused
  // before anything is allocated for it.
  const std::streamoff at = in.tellg();
  in.seekg(0, std::ios::end);
  const auto left = std::uint64_t(in.tellg() - at);
  in.seekg(at);
  std::uint64_t needed = 0;
  for (const Element& e : elements) {
    std::uint64_t row = 0;
    for (const Property& p : e.properties) row += sizeOf(p.list_count_type.empty() ? p.type : p.list_count_type, file);
    row = std::max<std::uint64_t>(row, 1);  // an element without properties is refused past the file's size too
    if (e.count > (left - std::min(left, needed)) / row)
      throw Error(file + ": the PLY header announces " + std::to_string(e.count) + " " + e.name + " rows, more than its " +
                  std::to_string(left) + " bytes of data hold; the file is cut short or damaged, write it again");
    needed += e.count * row;
  }
  return elements;
}

void readVertices(std::istream& in, const Element& e, const std::string& scalar_name, PlyContent& out, const std::string& file) {
  bool colours = false;
  // Any of the three channels makes the colours (a missing one stays 0): a file with green but no red
  // would otherwise write into colours never allocated.
  for (const auto& p : e.properties) colours = colours || p.name == "red" || p.name == "green" || p.name == "blue";
  out.xyz.resize(e.count);
  if (colours) out.rgb.resize(e.count);
  for (const auto& p : e.properties)
    if (!scalar_name.empty() && p.name == scalar_name) out.scalar.resize(e.count);
  for (std::size_t i = 0; i < e.count; ++i)
    for (const auto& p : e.properties) {
      if (!p.list_count_type.empty()) throw Error(file + ": a list property in the vertex element is not supported");
      const double v = readScalar(in, p.type, file);
      if (p.name == "x") out.xyz[i][0] = float(v);
      else if (p.name == "y") out.xyz[i][1] = float(v);
      else if (p.name == "z") out.xyz[i][2] = float(v);
      else if (p.name == "red") out.rgb[i][0] = channel(v);
      else if (p.name == "green") out.rgb[i][1] = channel(v);
      else if (p.name == "blue") out.rgb[i][2] = channel(v);
      else if (p.name == scalar_name) out.scalar[i] = float(v);
    }
}

void readFaces(std::istream& in, const Element& e, PlyContent& out, const std::string& file) {
  for (std::size_t i = 0; i < e.count; ++i)
    for (const auto& p : e.properties) {
      if (p.list_count_type.empty()) {
        readScalar(in, p.type, file);
        continue;
      }
      const std::size_t n = wholeNumber(readScalar(in, p.list_count_type, file), 65535.0, "face's corner count", file);
      std::vector<std::uint32_t> corners(n);
      for (auto& c : corners) c = std::uint32_t(wholeNumber(readScalar(in, p.type, file), 4294967295.0, "vertex index", file));
      for (std::size_t k = 2; k < n; ++k) out.triangles.push_back({corners[0], corners[k - 1], corners[k]});
    }
}

}  // namespace

PlyContent readPly(const std::filesystem::path& path, const std::string& scalar_property) {
  const std::string file = path.string();
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error("cannot read '" + file + "'; check that it exists and is readable");
  PlyContent out;
  for (const Element& e : readHeader(in, file)) {
    if (e.name == "vertex") readVertices(in, e, scalar_property, out, file);
    else if (e.name == "face") readFaces(in, e, out, file);
    else throw Error(file + ": PLY element '" + e.name + "' is not one the report reads (vertex, face)");
  }
  for (const auto& t : out.triangles)
    for (const auto v : t)
      if (v >= out.xyz.size()) throw Error(file + ": a face names vertex " + std::to_string(v) + " of " + std::to_string(out.xyz.size()));
  return out;
}

}  // namespace aom::report
