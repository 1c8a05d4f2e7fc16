// camera.yaml: the camera's pose in the table frame and its intrinsics.
#include "aom/recording/recording.hpp"

#include <filesystem>
#include <set>
#include <sstream>

#include <nlohmann/json.hpp>
#include <yaml-cpp/yaml.h>

#include <aom/errors.hpp>
#include <aom/whole_file.hpp>

#include "format_text.hpp"

namespace aom::recording {
namespace fs = std::filesystem;
using nlohmann::json;

void writeCameraFile(const std::string& path, const CameraFile& camera) {
  std::ostringstream out;
  out << "# Camera for aom: the pose of the camera in the table frame W (z up, table top at z = 0) and,\n"
         "# when known, the intrinsics of its depth-registered RGB image. T_W_C maps camera coordinates\n"
         "# (x right, y down, z forward, metres) to table coordinates; 4 x 4, row-major.\n";
  if (!camera.source.empty()) out << "source: " << json(camera.source).dump() << "\n";
  if (camera.intrinsics) {
    const Intrinsics& K = *camera.intrinsics;
    out << "width: " << K.width << "\nheight: " << K.height << "\nfx: " << number(K.fx) << "\nfy: " << number(K.fy)
        << "\ncx: " << number(K.cx) << "\ncy: " << number(K.cy) << "\n";
  }
  out << "depth_factor: " << number(camera.depth_factor) << "\n";
  const std::vector<double> m = rowMajor(camera.T_W_C);
  out << "T_W_C: [";
  for (int i = 0; i < 16; ++i) out << (i == 0 ? "" : i % 4 == 0 ? ",\n        " : ", ") << number(m[std::size_t(i)], 15);
  out << "]\n";
  const Eigen::Quaterniond q(camera.T_W_C.linear());
  const Eigen::Vector3d t = camera.T_W_C.translation();
  out << "# the same pose: position " << number(t.x(), 6) << ", " << number(t.y(), 6) << ", " << number(t.z(), 6)
      << " m; quaternion (x, y, z, w) " << number(q.x(), 6) << ", " << number(q.y(), 6) << ", " << number(q.z(), 6)
      << ", " << number(q.w(), 6) << "\n";
  const fs::path target(path);
  if (target.has_parent_path()) fs::create_directories(target.parent_path());
  writeFileWhole(path, {out.str()});
}

CameraFile readCameraFile(const std::string& path) {
  if (!fs::is_regular_file(path))
    throw Error("camera file '" + path + "' does not exist; `aom calibrate CONFIG` writes one, `aom run --record` "
                "writes camera.yaml into every recording");
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::Exception& e) {
    throw Error(at(path, e.mark.line + 1) + "not valid YAML: " + e.msg);
  }
  if (!root.IsMap()) throw Error(path + ": expected a map of keys (width, height, fx, fy, cx, cy, T_W_C)");
  static const std::set<std::string> known{"source", "width", "height", "fx", "fy", "cx", "cy", "depth_factor", "T_W_C"};
  for (const auto& entry : root) {
    const std::string key = entry.first.as<std::string>();
    if (!known.count(key))
      throw Error(at(path, entry.first.Mark().line + 1) + key +
                  ": unknown key (camera files hold source, width, height, fx, fy, cx, cy, depth_factor, T_W_C)");
  }
  const auto real = [&](const char* key, double lo, double hi) {
    const YAML::Node node = root[key];
    double value = 0;
    try {
      value = node.as<double>();
    } catch (const YAML::Exception&) {
      throw Error(at(path, node.Mark().line + 1) + key + ": expected a number; got '" + node.Scalar() + "'");
    }
    if (!(value >= lo && value <= hi))
      throw Error(at(path, node.Mark().line + 1) + key + ": must be in [" + number(lo) + ", " + number(hi) + "]; got " +
                  number(value));
    return value;
  };
  CameraFile camera;
  if (root["source"]) camera.source = root["source"].as<std::string>();
  const char* intrinsic_keys[] = {"width", "height", "fx", "fy", "cx", "cy"};
  int present = 0;
  for (const char* key : intrinsic_keys) present += root[key] ? 1 : 0;
  if (present != 0 && present != 6) {
    std::string missing;
    for (const char* key : intrinsic_keys)
      if (!root[key]) missing += (missing.empty() ? "" : ", ") + std::string(key);
    throw Error(path + ": intrinsics are all of width, height, fx, fy, cx, cy or none; missing " + missing);
  }
  if (present == 6) {
    Intrinsics K;
    K.width = int(real("width", 1, 16384));
    K.height = int(real("height", 1, 16384));
    K.fx = real("fx", 1e-3, 1e6);
    K.fy = real("fy", 1e-3, 1e6);
    K.cx = real("cx", -1e5, 1e5);
    K.cy = real("cy", -1e5, 1e5);
    if (double(K.width) != root["width"].as<double>() || double(K.height) != root["height"].as<double>())
      throw Error(path + ": width and height are whole numbers of pixels");
    camera.intrinsics = K;
  }
  if (root["depth_factor"]) camera.depth_factor = real("depth_factor", 1e-6, 1e9);
  const YAML::Node pose = root["T_W_C"];
  if (!pose)
    throw Error(path + ": T_W_C missing: the camera's pose in the table frame, 16 numbers (4 x 4 row-major); "
                "`aom calibrate CONFIG` measures it");
  const int line = pose.Mark().line + 1;
  if (!pose.IsSequence() || pose.size() != 16)
    throw Error(at(path, line) + "T_W_C: expected 16 numbers (4 x 4, row-major); got " +
                (pose.IsSequence() ? std::to_string(pose.size()) + " items" : "'" + pose.Scalar() + "'"));
  std::vector<double> values;
  for (const auto& item : pose) {
    try {
      values.push_back(item.as<double>());
    } catch (const YAML::Exception&) {
      throw Error(at(path, item.Mark().line + 1) + "T_W_C: '" + item.Scalar() + "' is not a number");
    }
  }
  std::string problem;
  if (!nearlyRigid(fromRowMajor(values).matrix(), 1e-4, camera.T_W_C, problem))
    throw Error(at(path, line) + "T_W_C: " + problem);
  return camera;
}

}  // namespace aom::recording
