// object_mesh.ply: the true mesh of a simulated object, binary PLY.
#include "aom/recording/recording.hpp"

#include <array>
#include <cstring>
#include <sstream>

#include <aom/errors.hpp>
#include <aom/whole_file.hpp>

#include "format_text.hpp"

namespace aom::recording {

void writeMeshPly(const std::string& path, const TriangleMesh& mesh) {
  std::ostringstream out;
  out << "ply\nformat binary_little_endian 1.0\ncomment aom: true object mesh, object frame O\nelement vertex "
      << mesh.vertices.size() << "\nproperty float x\nproperty float y\nproperty float z\nelement face "
      << mesh.faces.size() << "\nproperty list uchar int vertex_indices\nend_header\n";
  for (const auto& v : mesh.vertices) out.write(reinterpret_cast<const char*>(v.data()), 3 * sizeof(float));
  for (const auto& f : mesh.faces) {
    const std::uint8_t three = 3;
    out.write(reinterpret_cast<const char*>(&three), 1);
    out.write(reinterpret_cast<const char*>(f.data()), 3 * sizeof(std::int32_t));
  }
  writeFileWhole(path, {out.str()});
}

TriangleMesh readMeshPly(const std::string& path) {
  const std::string data = readText(path);
  const std::size_t end = data.find("end_header\n");
  if (data.rfind("ply\n", 0) != 0 || end == std::string::npos)
    throw Error("'" + path + "' is not a PLY file (no 'ply' ... 'end_header')");
  std::istringstream header(data.substr(0, end));
  std::string line, format;
  std::size_t vertices = 0, faces = 0;
  std::vector<std::string> vertex_properties;
  std::string current;
  while (std::getline(header, line)) {
    std::istringstream words(line);
    std::string word;
    words >> word;
    if (word == "format") words >> format;
    else if (word == "element") {
      std::size_t count = 0;
      words >> current >> count;
      if (current == "vertex") vertices = count;
      else if (current == "face") faces = count;
      else throw Error("'" + path + "': element '" + current + "' is not supported (vertex and face only)");
    } else if (word == "property" && current == "vertex") {
      std::string type, name;
      words >> type >> name;
      if (type != "float") throw Error("'" + path + "': vertex property '" + name + "' is " + type + "; only float x y z is read");
      vertex_properties.push_back(name);
    } else if (word == "property" && current == "face") {
      std::string list, count_type, index_type;
      words >> list >> count_type >> index_type;
      if (list != "list" || count_type != "uchar" || index_type != "int")
        throw Error("'" + path + "': faces must be 'property list uchar int vertex_indices'");
    }
  }
  if (vertex_properties != std::vector<std::string>{"x", "y", "z"})
    throw Error("'" + path + "': vertices must have exactly the float properties x y z");
  // The counts are checked against the bytes after the header before anything is allocated for
  // them (a count of 10^18 threw std::length_error: found by tests/fuzz/fuzz_ply_cloud). ASCII rows
  // take at least "0 0 0\n" and "3 0 0 0\n".
  const std::size_t left = data.size() - (end + 11);
  const bool binary = format == "binary_little_endian";
  const std::size_t vertex_bytes = binary ? 12 : 6, face_bytes = binary ? 13 : 8;
  if (vertices > left / vertex_bytes || faces > (left - vertices * vertex_bytes) / face_bytes)
    throw Error("'" + path + "' ends early: its header announces " + std::to_string(vertices) + " vertices and " +
                std::to_string(faces) + " faces, more than its " + std::to_string(left) +
                " bytes of data hold; it is cut off or damaged");
  TriangleMesh mesh;
  mesh.vertices.resize(vertices);
  mesh.faces.resize(faces);
  const auto badIndex = [&](const std::array<std::int32_t, 3>& f) {
    for (const int i : f)
      if (i < 0 || std::size_t(i) >= vertices) return true;
    return false;
  };
  if (format == "binary_little_endian") {
    const std::size_t needed = vertices * 12 + faces * 13;
    const char* p = data.data() + end + 11;
    if (data.size() - (end + 11) < needed) throw Error("'" + path + "' ends early: it is cut off or damaged");
    for (auto& v : mesh.vertices) std::memcpy(v.data(), p, 12), p += 12;
    for (auto& f : mesh.faces) {
      if (std::uint8_t(*p) != 3) throw Error("'" + path + "': only triangles are supported");
      std::memcpy(f.data(), p + 1, 12);
      p += 13;
      if (badIndex(f)) throw Error("'" + path + "': a face indexes a vertex that does not exist");
    }
  } else if (format == "ascii") {
    std::istringstream body(data.substr(end + 11));
    for (auto& v : mesh.vertices) body >> v.x() >> v.y() >> v.z();
    for (auto& f : mesh.faces) {
      int n = 0;
      body >> n >> f[0] >> f[1] >> f[2];
      if (n != 3) throw Error("'" + path + "': only triangles are supported");
      if (badIndex(f)) throw Error("'" + path + "': a face indexes a vertex that does not exist");
    }
    if (!body) throw Error("'" + path + "' ends early: it is cut off or damaged");
  } else {
    throw Error("'" + path + "': format '" + format + "' is not supported (binary_little_endian or ascii)");
  }
  return mesh;
}

}  // namespace aom::recording
