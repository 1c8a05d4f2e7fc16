// Binary little-endian PLY for clouds and meshes: the format every viewer
// (MeshLab, CloudCompare, Open3D) reads, written without PCL's IO module.
#include <cerrno>
#include <cstring>
#include <fstream>
#include <iterator>
#include <sstream>

#include <aom/errors.hpp>

#include "aom/evaluation/metrics.hpp"

static_assert(__BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__, "the PLY writer copies memory as little-endian");

namespace aom::evaluation {

namespace {

std::ofstream openForWriting(const std::string& path) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out)
    throw Error("writePly: cannot open '" + path + "' for writing (" + std::strerror(errno) +
                "); check that the folder exists and is writable");
  return out;
}

void finish(std::ofstream& out, const std::string& path) {
  out.flush();
  if (!out) throw Error("writePly: writing '" + path + "' failed (disk full?); free space and write again");
}

template <class T>
void put(std::ostream& out, const T& value) {
  out.write(reinterpret_cast<const char*>(&value), sizeof(T));
}

void putVertex(std::ostream& out, const Eigen::Vector3f& p) { put(out, p.x()), put(out, p.y()), put(out, p.z()); }
void putColor(std::ostream& out, const Rgb& c) { put(out, c.r), put(out, c.g), put(out, c.b); }

std::string vertexHeader(std::size_t count, bool colors, bool normals) {
  std::ostringstream h;
  h << "element vertex " << count << "\nproperty float x\nproperty float y\nproperty float z\n";
  if (colors) h << "property uchar red\nproperty uchar green\nproperty uchar blue\n";
  if (normals) h << "property float nx\nproperty float ny\nproperty float nz\n";
  return h.str();
}

}  // namespace

void writePly(const std::string& path, const PointCloud& cloud) {
  if (!cloud.consistent())
    throw InvalidInputError("writePly '" + path + "': the cloud's rgb/normals must be empty or one per point");
  std::ofstream out = openForWriting(path);
  out << "ply\nformat binary_little_endian 1.0\ncomment aom point cloud\n"
      << vertexHeader(cloud.size(), cloud.hasColors(), cloud.hasNormals()) << "end_header\n";
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    putVertex(out, cloud.xyz[i]);
    if (cloud.hasColors()) putColor(out, cloud.rgb[i]);
    if (cloud.hasNormals()) putVertex(out, cloud.normals[i]);
  }
  finish(out, path);
}

void writePly(const std::string& path, const TriangleMesh& mesh) {
  const bool colors = !mesh.colors.empty();
  if (colors && mesh.colors.size() != mesh.vertices.size())
    throw InvalidInputError("writePly '" + path + "': the mesh's colors must be empty or one per vertex");
  std::ofstream out = openForWriting(path);
  out << "ply\nformat binary_little_endian 1.0\ncomment aom triangle mesh\n"
      << vertexHeader(mesh.vertices.size(), colors, false) << "element face " << mesh.faces.size()
      << "\nproperty list uchar int vertex_indices\nend_header\n";
  for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
    putVertex(out, mesh.vertices[i]);
    if (colors) putColor(out, mesh.colors[i]);
  }
  for (const auto& f : mesh.faces) {
    put(out, std::uint8_t(3));
    for (const std::int32_t index : f) put(out, index);
  }
  finish(out, path);
}

}  // namespace aom::evaluation
