// OBJ meshes with their MTL material and texture image.
#include "mesh_files.hpp"

#include <map>
#include <unordered_map>

#include "objects_image.hpp"

namespace aom::sim {
namespace {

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
/// Why a file could not be looked at, when it is more than that it is absent.
std::string why(const std::error_code& unreadable) {
  if (!unreadable || unreadable == std::errc::no_such_file_or_directory) return "";
  return " (" + unreadable.message() + ")";
}

Texture loadObjTexture(const ObjReader& obj) {
  std::map<std::string, Material> materials;
  std::vector<std::string> order;
  for (const std::string& name : obj.mtllibs) {
    const fs::path mtl = obj.path.parent_path() / fs::path(name);
    std::error_code unreadable;  // a name too long for the file system, a folder without access
    if (!fs::is_regular_file(mtl, unreadable)) {
      fail("material library " + quoted(mtl) + " named by 'mtllib " + name + "' in " + quoted(obj.path) +
           " not found" + why(unreadable) + "; put the .mtl beside the .obj or fix the mtllib line");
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
    std::error_code unreadable;  // a name too long for the file system, a folder without access
    if (!fs::is_regular_file(image, unreadable)) {
      fail("texture image " + quoted(image) + " " + named_by + " not found" + why(unreadable) +
           "; put the image there or fix map_Kd");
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

}  // namespace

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

}  // namespace aom::sim
