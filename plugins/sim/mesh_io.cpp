// Mesh files as ObjectModels: OBJ (+ MTL + texture image) and PLY (vertex
// colours) for rendering, `*_coacd_*.stl` convex pieces beside them for
// collision. Units are taken as written (metres for the YCB models).
//
// Every problem is a ConfigError("object", ...) naming the file (and the line
// where there is one) and what to do about it: a config naming a broken mesh
// must fail with a message, never crash the run.
#include "mesh_files.hpp"

namespace aom::sim {
namespace {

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
