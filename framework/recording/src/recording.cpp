#include "aom/recording/recording.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <limits>
#include <map>
#include <set>
#include <sstream>

#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <yaml-cpp/yaml.h>

#include <aom/errors.hpp>
#include <aom/state.hpp>
#include <aom/whole_file.hpp>

namespace aom::recording {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

std::string number(double value, int precision = 12) {
  std::ostringstream out;
  out << std::setprecision(precision) << value;
  return out.str();
}

std::string stampText(double stamp) {
  char text[64];
  std::snprintf(text, sizeof text, "%.6f", stamp);
  return text;
}

std::string at(const std::string& file, int line) { return file + ":" + std::to_string(line) + ": "; }

/// Rotation close to orthonormal (hand-edited files carry few digits) made exact.
bool nearlyRigid(const Eigen::Matrix4d& m, double tolerance, Pose3& pose, std::string& problem) {
  if (!m.allFinite()) {
    problem = "has entries that are not finite numbers";
    return false;
  }
  if ((m.row(3) - Eigen::RowVector4d(0, 0, 0, 1)).cwiseAbs().maxCoeff() > 1e-9) {
    problem = "last row must be 0 0 0 1";
    return false;
  }
  const Eigen::Matrix3d R = m.topLeftCorner<3, 3>();
  const double off = (R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
  if (off > tolerance || R.determinant() < 0) {
    problem = "rotation part is not a rotation (max |R^T R - I| = " + number(off, 3) + ", det " +
              number(R.determinant(), 4) + "); write a rigid transform";
    return false;
  }
  pose = Pose3::Identity();
  pose.linear() = Eigen::Quaterniond(R).normalized().toRotationMatrix();
  pose.translation() = m.topRightCorner<3, 1>();
  return true;
}

std::vector<double> rowMajor(const Pose3& pose) {
  std::vector<double> values;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) values.push_back(pose.matrix()(r, c));
  return values;
}

Pose3 fromRowMajor(const std::vector<double>& v) {
  Eigen::Matrix4d m;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) m(r, c) = v[std::size_t(4 * r + c)];
  Pose3 pose;
  pose.matrix() = m;
  return pose;
}

std::string readText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error("cannot read '" + path + "'");
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

}  // namespace

// ------------------------------------------------------------ camera.yaml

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

// ------------------------------------------------------------ images

std::vector<std::uint16_t> encodeDepth(const std::vector<float>& depth_m, double factor, std::size_t* out_of_range) {
  std::vector<std::uint16_t> values(depth_m.size(), 0);
  std::size_t dropped = 0;
  for (std::size_t i = 0; i < depth_m.size(); ++i) {
    const float d = depth_m[i];
    if (!std::isfinite(d) || d <= 0.0f) continue;
    const double v = std::round(double(d) * factor);
    if (v < 1.0 || v > 65535.0) {
      ++dropped;
      continue;
    }
    values[i] = std::uint16_t(v);
  }
  if (out_of_range != nullptr) *out_of_range = dropped;
  return values;
}

std::vector<float> decodeDepth(const std::vector<std::uint16_t>& values, double factor) {
  std::vector<float> depth(values.size(), std::numeric_limits<float>::quiet_NaN());
  for (std::size_t i = 0; i < values.size(); ++i)
    if (values[i] != 0) depth[i] = float(double(values[i]) / factor);
  return depth;
}

void writeRgbPng(const std::string& path, const RgbdFrame& frame) {
  const Intrinsics& K = frame.intrinsics;
  cv::Mat rgb(K.height, K.width, CV_8UC3, const_cast<std::uint8_t*>(frame.rgb.data())), bgr;
  cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
  std::vector<uchar> png;
  if (!cv::imencode(".png", bgr, png, {cv::IMWRITE_PNG_COMPRESSION, 1})) throw Error("cannot encode '" + path + "' as PNG");
  writeFileWhole(path, {{reinterpret_cast<const char*>(png.data()), png.size()}});
}

void writeDepthPng(const std::string& path, const RgbdFrame& frame, double factor, std::size_t* out_of_range) {
  std::vector<std::uint16_t> values = encodeDepth(frame.depth, factor, out_of_range);
  cv::Mat depth(frame.intrinsics.height, frame.intrinsics.width, CV_16UC1, values.data());
  std::vector<uchar> png;
  if (!cv::imencode(".png", depth, png, {cv::IMWRITE_PNG_COMPRESSION, 1})) throw Error("cannot encode '" + path + "' as PNG");
  writeFileWhole(path, {{reinterpret_cast<const char*>(png.data()), png.size()}});
}

namespace {
std::string describe(const cv::Mat& image) {
  const int depth = image.depth();
  const char* bits = depth == CV_8U ? "8-bit" : depth == CV_16U ? "16-bit" : depth == CV_32F ? "32-bit float" : "other";
  return std::to_string(image.cols) + " x " + std::to_string(image.rows) + ", " + bits + ", " +
         std::to_string(image.channels()) + " channel(s)";
}
}  // namespace

std::vector<std::uint8_t> readRgbPng(const std::string& path, int width, int height) {
  const cv::Mat image = cv::imread(path, cv::IMREAD_UNCHANGED);
  if (image.empty()) throw Error("cannot read the colour image '" + path + "' (missing or not an image)");
  if (image.type() != CV_8UC3 || image.cols != width || image.rows != height)
    throw Error("colour image '" + path + "' is " + describe(image) + "; camera.yaml says " + std::to_string(width) +
                " x " + std::to_string(height) + " and colour images are 8-bit, 3 channels");
  cv::Mat rgb;
  cv::cvtColor(image, rgb, cv::COLOR_BGR2RGB);
  return std::vector<std::uint8_t>(rgb.data, rgb.data + rgb.total() * 3);
}

std::vector<float> readDepthPng(const std::string& path, int width, int height, double factor) {
  const cv::Mat image = cv::imread(path, cv::IMREAD_UNCHANGED);
  if (image.empty()) throw Error("cannot read the depth image '" + path + "' (missing or not an image)");
  if (image.type() != CV_16UC1 || image.cols != width || image.rows != height)
    throw Error("depth image '" + path + "' is " + describe(image) + "; camera.yaml says " + std::to_string(width) +
                " x " + std::to_string(height) + " and depth images are 16-bit, 1 channel (value / " + number(factor) +
                " = metres)");
  const auto* data = reinterpret_cast<const std::uint16_t*>(image.data);
  return decodeDepth(std::vector<std::uint16_t>(data, data + image.total()), factor);
}

// ------------------------------------------------------------ TUM lists

namespace {

/// Non-comment lines split into fields, with their line numbers.
std::vector<std::pair<int, std::vector<std::string>>> dataLines(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw Error("cannot read '" + path + "'");
  std::vector<std::pair<int, std::vector<std::string>>> lines;
  std::string line;
  for (int number = 1; std::getline(in, line); ++number) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    const auto first = line.find_first_not_of(" \t");
    if (first == std::string::npos || line[first] == '#') continue;
    std::replace(line.begin(), line.end(), ',', ' ');
    std::istringstream fields(line);
    std::vector<std::string> items;
    for (std::string item; fields >> item;) items.push_back(item);
    lines.push_back({number, std::move(items)});
  }
  return lines;
}

double parseNumber(const std::string& text, const std::string& path, int line, const char* what) {
  try {
    std::size_t used = 0;
    const double value = std::stod(text, &used);
    if (used == text.size() && std::isfinite(value)) return value;
  } catch (const std::exception&) {
  }
  throw Error(at(path, line) + what + " '" + text + "' is not a number");
}

}  // namespace

std::vector<StampedFile> readFileList(const std::string& path) {
  std::vector<StampedFile> files;
  for (const auto& [line, fields] : dataLines(path)) {
    if (fields.size() != 2) throw Error(at(path, line) + "expected 'timestamp file'; got " + std::to_string(fields.size()) + " fields");
    files.push_back({parseNumber(fields[0], path, line, "timestamp"), fields[1]});
  }
  return files;
}

std::vector<FramePair> readAssociations(const std::string& path) {
  std::vector<FramePair> pairs;
  for (const auto& [line, fields] : dataLines(path)) {
    if (fields.size() != 4)
      throw Error(at(path, line) + "expected 'timestamp rgb_file timestamp depth_file'; got " +
                  std::to_string(fields.size()) + " fields");
    FramePair pair;
    pair.rgb = {parseNumber(fields[0], path, line, "timestamp"), fields[1]};
    pair.depth = {parseNumber(fields[2], path, line, "timestamp"), fields[3]};
    pairs.push_back(std::move(pair));
  }
  return pairs;
}

std::vector<FramePair> associate(const std::vector<StampedFile>& rgb, const std::vector<StampedFile>& depth,
                                 double max_difference) {
  // associate.py: every pair within max_difference, closest first, each file once.
  std::vector<std::tuple<double, std::size_t, std::size_t>> candidates;
  std::vector<std::size_t> order(depth.size());
  for (std::size_t j = 0; j < depth.size(); ++j) order[j] = j;
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return depth[a].stamp < depth[b].stamp; });
  for (std::size_t i = 0; i < rgb.size(); ++i) {
    auto lo = std::lower_bound(order.begin(), order.end(), rgb[i].stamp - max_difference,
                               [&](std::size_t j, double t) { return depth[j].stamp < t; });
    for (auto it = lo; it != order.end() && depth[*it].stamp <= rgb[i].stamp + max_difference; ++it)
      candidates.emplace_back(std::abs(depth[*it].stamp - rgb[i].stamp), i, *it);
  }
  std::sort(candidates.begin(), candidates.end());
  std::vector<bool> rgb_used(rgb.size(), false), depth_used(depth.size(), false);
  std::vector<std::pair<std::size_t, std::size_t>> matches;
  for (const auto& [difference, i, j] : candidates) {
    (void)difference;
    if (rgb_used[i] || depth_used[j]) continue;
    rgb_used[i] = depth_used[j] = true;
    matches.push_back({i, j});
  }
  std::sort(matches.begin(), matches.end());
  std::vector<FramePair> pairs;
  for (const auto& [i, j] : matches) pairs.push_back({rgb[i], depth[j]});
  return pairs;
}

std::vector<StampedPose> readTrajectory(const std::string& path) {
  std::vector<StampedPose> poses;
  for (const auto& [line, fields] : dataLines(path)) {
    if (fields.size() != 8)
      throw Error(at(path, line) + "expected 'timestamp tx ty tz qx qy qz qw'; got " + std::to_string(fields.size()) +
                  " fields");
    double v[8];
    for (int i = 0; i < 8; ++i) v[i] = parseNumber(fields[std::size_t(i)], path, line, "value");
    const Eigen::Quaterniond q(v[7], v[4], v[5], v[6]);
    if (std::abs(q.norm() - 1.0) > 1e-3)
      throw Error(at(path, line) + "the quaternion (qx qy qz qw) has norm " + number(q.norm(), 6) + "; it must be 1");
    StampedPose pose;
    pose.stamp = v[0];
    pose.pose.linear() = q.normalized().toRotationMatrix();
    pose.pose.translation() << v[1], v[2], v[3];
    poses.push_back(pose);
  }
  return poses;
}

std::string trajectoryLine(double stamp, const Pose3& pose) {
  const Eigen::Quaterniond q(pose.linear());
  const Eigen::Vector3d t = pose.translation();
  std::ostringstream out;
  out << stampText(stamp) << std::setprecision(9) << ' ' << t.x() << ' ' << t.y() << ' ' << t.z() << ' ' << q.x() << ' '
      << q.y() << ' ' << q.z() << ' ' << q.w();
  return out.str();
}

// ------------------------------------------------------------ actions

const char* toString(RecordedAction::Type type) {
  return type == RecordedAction::Type::Push ? "push" : "support_change";
}

std::string toJsonLine(const RecordedAction& a) {
  json j;
  j["index"] = a.index;
  j["type"] = toString(a.type);
  j["loop"] = a.loop + 1;
  j["attempt"] = a.attempt;
  j["frames_before"] = a.frames_before;
  j["stamp"] = a.stamp;
  if (a.type == RecordedAction::Type::Push) {
    const auto& p = a.push;
    j["contact_W"] = {p.contact_W.x(), p.contact_W.y(), p.contact_W.z()};
    j["direction_W"] = {p.direction_W.x(), p.direction_W.y(), p.direction_W.z()};
    j["distance"] = p.distance;
    j["object_top"] = p.object_top;
  } else {
    const auto& s = a.support_change;
    j["task"] = s.task.name();
    j["approach"] = toString(s.task.approach);
    j["support"] = toString(s.task.support);
    if (s.task.tip) j["tip"] = true;
    j["obb"] = {{"T_W_B", rowMajor(s.obb.T_W_B)}, {"extents", {s.obb.extents.x(), s.obb.extents.y(), s.obb.extents.z()}}};
  }
  j["success"] = a.result.success;
  j["outcome"] = kSensedOutcome;
  j["message"] = a.result.message;
  j["duration_s"] = a.result.duration_s;
  j["intended_motion_W"] = rowMajor(a.result.intended_motion_W);
  j["call_s"] = a.call_s;
  return j.dump();
}

namespace {

/// Recordings made before the arms reported only what they sensed (no
/// "outcome" key) hold verdicts the simulator read from the object's true
/// state. Those are ignored: the action counts as carried out, and the
/// pipeline judges it from the recorded frames, as it does a live action.
void rederiveTruthVerdict(ActionResult& result) {
  if (result.success) return;
  for (const char* truth_verdict : {"object left the table", "object fell or tipped"})
    if (result.message.rfind(truth_verdict, 0) == 0) {
      result.success = true;
      result.message = "carried out (the recorded verdict '" + result.message +
                       "' came from the simulator's truth, in a recording without \"outcome\"; ignored)";
      return;
    }
}

struct JsonReader {
  const json& j;
  const std::string& where;
  const json& need(const char* key) const {
    if (!j.contains(key)) throw Error(where + "key '" + key + "' missing");
    return j.at(key);
  }
  double real(const char* key) const {
    const json& v = need(key);
    if (!v.is_number()) throw Error(where + key + ": expected a number; got " + v.dump());
    return v.get<double>();
  }
  std::int64_t integer(const char* key, std::int64_t lo) const {
    const json& v = need(key);
    if (!v.is_number_integer() || v.get<std::int64_t>() < lo)
      throw Error(where + key + ": expected a whole number >= " + std::to_string(lo) + "; got " + v.dump());
    return v.get<std::int64_t>();
  }
  std::vector<double> reals(const json& v, const char* key, std::size_t n) const {
    if (!v.is_array() || v.size() != n) throw Error(where + key + ": expected " + std::to_string(n) + " numbers; got " + v.dump());
    std::vector<double> values;
    for (const auto& item : v) {
      if (!item.is_number()) throw Error(where + key + ": '" + item.dump() + "' is not a number");
      values.push_back(item.get<double>());
    }
    return values;
  }
  Eigen::Vector3d vector3(const char* key) const {
    const auto v = reals(need(key), key, 3);
    return {v[0], v[1], v[2]};
  }
  Pose3 pose(const json& v, const char* key) const {
    Pose3 pose;
    std::string problem;
    if (!nearlyRigid(fromRowMajor(reals(v, key, 16)).matrix(), 1e-4, pose, problem)) throw Error(where + key + ": " + problem);
    return pose;
  }
};

}  // namespace

/// Calls `line(where, object)` for each line of the JSON-lines file `path`
/// that is not blank; each must be a JSON object (`rule` says what one holds).
template <class Line>
void forEachJsonLine(const std::string& path, const std::string& rule, Line&& line) {
  std::ifstream in(path);
  if (!in) throw Error("cannot read '" + path + "'");
  std::string text;
  for (int number = 1; std::getline(in, text); ++number) {
    if (text.find_first_not_of(" \t\r") == std::string::npos) continue;
    const std::string where = at(path, number);
    json j;
    try {
      j = json::parse(text);
    } catch (const json::exception& e) {
      throw Error(where + "not a JSON object (" + e.what() + "); " + rule);
    }
    if (!j.is_object()) throw Error(where + "not a JSON object; " + rule);
    line(where, j);
  }
}

std::vector<RecordedAction> readActions(const std::string& path) {
  std::vector<RecordedAction> actions;
  forEachJsonLine(path, "each line of actions.jsonl is one action", [&](const std::string& where, const json& j) {
    const JsonReader r{j, where};
    RecordedAction a;
    const std::string type = r.need("type").is_string() ? r.need("type").get<std::string>() : "";
    if (type == "push") a.type = RecordedAction::Type::Push;
    else if (type == "support_change") a.type = RecordedAction::Type::SupportChange;
    else throw Error(where + "type: expected \"push\" or \"support_change\"; got " + r.need("type").dump());
    a.index = std::size_t(r.integer("index", 0));
    if (a.index != actions.size())
      throw Error(where + "index: expected " + std::to_string(actions.size()) + " (actions are numbered 0, 1, ... in order); got " +
                  std::to_string(a.index));
    a.loop = int(r.integer("loop", 1)) - 1;
    a.attempt = int(r.integer("attempt", 0));
    a.frames_before = std::uint64_t(r.integer("frames_before", 0));
    if (!actions.empty() && a.frames_before < actions.back().frames_before)
      throw Error(where + "frames_before: " + std::to_string(a.frames_before) + " is below the previous action's " +
                  std::to_string(actions.back().frames_before) + "; actions are in capture order");
    a.stamp = r.real("stamp");
    if (a.type == RecordedAction::Type::Push) {
      a.push.contact_W = r.vector3("contact_W");
      a.push.direction_W = r.vector3("direction_W");
      a.push.distance = r.real("distance");
      a.push.object_top = j.contains("object_top") ? r.real("object_top") : 0.0;  // recordings before it: not known
    } else {
      const auto side = [&](const char* key) {
        const json& v = r.need(key);
        const auto parsed = v.is_string() ? parseObbSide(v.get<std::string>()) : std::nullopt;
        if (!parsed) throw Error(where + key + ": expected one of +X, -X, +Y, -Y, +Z, -Z; got " + v.dump());
        return *parsed;
      };
      a.support_change.task = {side("approach"), side("support"), j.contains("tip") && j.at("tip") == true};
      const json& obb = r.need("obb");
      if (!obb.is_object() || !obb.contains("T_W_B") || !obb.contains("extents"))
        throw Error(where + "obb: expected {\"T_W_B\": [16 numbers], \"extents\": [3 numbers]}");
      a.support_change.obb.T_W_B = r.pose(obb.at("T_W_B"), "obb.T_W_B");
      const auto e = r.reals(obb.at("extents"), "obb.extents", 3);
      a.support_change.obb.extents = {e[0], e[1], e[2]};
    }
    const json& success = r.need("success");
    if (!success.is_boolean()) throw Error(where + "success: expected true or false; got " + success.dump());
    a.result.success = success.get<bool>();
    const json& message = r.need("message");
    if (!message.is_string()) throw Error(where + "message: expected a string; got " + message.dump());
    a.result.message = message.get<std::string>();
    a.result.duration_s = r.real("duration_s");
    a.result.intended_motion_W = r.pose(r.need("intended_motion_W"), "intended_motion_W");
    a.call_s = j.contains("call_s") ? r.real("call_s") : 0.0;
    if (!j.contains("outcome")) rederiveTruthVerdict(a.result);
    actions.push_back(std::move(a));
  });
  return actions;
}

std::string toJsonLine(const RecordedEstimate& e) {
  json j;
  j["loop"] = e.loop + 1;
  j["task"] = e.task.name();
  j["reachable"] = e.estimate.reachable;
  j["path_cost"] = e.estimate.path_cost;
  j["reason"] = e.estimate.reason;
  return j.dump();
}

std::vector<RecordedEstimate> readEstimates(const std::string& path) {
  std::vector<RecordedEstimate> estimates;
  forEachJsonLine(path, "each line is one motion estimate", [&](const std::string& where, const json& j) {
    const JsonReader r{j, where};
    RecordedEstimate e;
    e.loop = int(r.integer("loop", 1)) - 1;
    const json& task = r.need("task");
    std::string name = task.is_string() ? task.get<std::string>() : "";
    const bool tip = name.rfind("tip", 0) == 0;
    if (tip) name = name.substr(3);
    const auto approach = parseObbSide(name.substr(0, 2)), support = parseObbSide(name.size() == 4 ? name.substr(2) : "");
    if (!approach || !support)
      throw Error(where + "task: expected a support change like \"+Y+Z\" or a tip like \"tip+X-X\"; got " + task.dump());
    e.task = {*approach, *support, tip};
    const json& reachable = r.need("reachable");
    if (!reachable.is_boolean()) throw Error(where + "reachable: expected true or false; got " + reachable.dump());
    e.estimate.reachable = reachable.get<bool>();
    e.estimate.path_cost = r.real("path_cost");
    if (j.contains("reason") && j.at("reason").is_string()) e.estimate.reason = j.at("reason").get<std::string>();
    estimates.push_back(std::move(e));
  });
  return estimates;
}

// ------------------------------------------------------------ meshes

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

// ------------------------------------------------------------ writer

Writer::Writer(std::string folder, std::string camera_source)
    : folder_(std::move(folder)), camera_source_(std::move(camera_source)) {
  const fs::path root(folder_);
  fs::create_directories(root / "rgb");
  fs::create_directories(root / "depth");
  const auto header = [&](const char* file, const std::string& text) {
    if (fs::exists(root / file)) return;
    std::ofstream out(root / file);
    if (!out) throw Error("cannot write '" + (root / file).string() + "'; check that the run folder is writable");
    out << text;
  };
  const std::string name = fs::path(folder_).lexically_normal().filename().string();
  header("rgb.txt", "# color images\n# file: '" + name + "' (aom run --record)\n# timestamp filename\n");
  header("depth.txt", "# depth maps\n# file: '" + name + "' (aom run --record)\n# timestamp filename\n");
  header("associations.txt", "");
  header(kActionsFile, "");
  header(kMotionFile, "");
}

void Writer::append(const char* file, const std::string& line) const {
  const fs::path path = fs::path(folder_) / file;
  std::ofstream out(path, std::ios::app);
  out << line << '\n';
  out.flush();
  if (!out) throw Error("cannot append to '" + path.string() + "': " + std::strerror(errno) + "; free space on the disk that holds it, or make its folder writable");
}

void Writer::addFrame(const RgbdFrame& frame, const Pose3* T_W_O) {
  const Intrinsics& K = frame.intrinsics;
  if (!camera_written_) {
    camera_.intrinsics = K;
    camera_.T_W_C = frame.T_W_C;
    camera_.source = camera_source_;
    writeCameraFile((fs::path(folder_) / kCameraFile).string(), camera_);
    camera_written_ = true;
  } else {
    const Intrinsics& R = *camera_.intrinsics;
    const bool same_intrinsics = K.width == R.width && K.height == R.height && std::abs(K.fx - R.fx) < 1e-9 &&
                                 std::abs(K.fy - R.fy) < 1e-9 && std::abs(K.cx - R.cx) < 1e-9 && std::abs(K.cy - R.cy) < 1e-9;
    const double moved = (frame.T_W_C.matrix() - camera_.T_W_C.matrix()).cwiseAbs().maxCoeff();
    if (!same_intrinsics || moved > 1e-9)
      throw Error("recording: frame " + std::to_string(frame.index) + " has other " +
                  (same_intrinsics ? "camera pose" : "intrinsics") + " than the first frame (camera.yaml); recordings hold "
                  "one fixed camera: run without --record, or keep the camera still");
  }
  char name[32];
  std::snprintf(name, sizeof name, "%06llu.png", static_cast<unsigned long long>(frame.index));
  double stamp = frame.stamp;
  if (stamp <= last_stamp_) stamp = last_stamp_ + 1e-6;
  // The text has microseconds: make the stamp what a reader will parse.
  stamp = std::stod(stampText(stamp));
  if (stamp <= last_stamp_) stamp = std::stod(stampText(last_stamp_ + 1e-6));
  const std::string rgb = std::string("rgb/") + name, depth = std::string("depth/") + name;
  writeRgbPng((fs::path(folder_) / rgb).string(), frame);
  std::size_t dropped = 0;
  writeDepthPng((fs::path(folder_) / depth).string(), frame, kDepthFactor, &dropped);
  out_of_range_ += dropped;
  const std::string t = stampText(stamp);
  append("rgb.txt", t + " " + rgb);
  append("depth.txt", t + " " + depth);
  append("associations.txt", t + " " + rgb + " " + t + " " + depth);
  if (T_W_O != nullptr) append(kTruthFile, trajectoryLine(stamp, *T_W_O));
  last_stamp_ = stamp;
  ++frames_;
}

void Writer::addAction(RecordedAction action) {
  action.index = actions_++;
  action.frames_before = frames_;
  action.stamp = std::max(0.0, last_stamp_);
  append(kActionsFile, toJsonLine(action));
}

void Writer::addEstimates(const std::vector<RecordedEstimate>& estimates) {
  for (const auto& e : estimates) append(kMotionFile, toJsonLine(e));
}

void Writer::writeObject(const std::string& name, const TriangleMesh& mesh_O) {
  writeMeshPly((fs::path(folder_) / kMeshFile).string(), mesh_O);
  const fs::path truth = fs::path(folder_) / kTruthFile;
  if (fs::exists(truth)) return;
  std::ofstream out(truth);
  if (!out) throw Error("cannot write '" + truth.string() + "'");
  out << "# ground truth trajectory of the object: T_W_O (object frame O in the table frame W) at every capture\n"
      << "# object: " << name << "\n# mesh: " << kMeshFile << "\n# timestamp tx ty tz qx qy qz qw\n";
}

std::vector<std::string> Writer::appendedFiles() {
  return {"rgb.txt", "depth.txt", "associations.txt", kActionsFile, kTruthFile, kMotionFile};
}

std::string Writer::saveState() const {
  StateWriter out;
  out.put(frames_), out.put(actions_), out.put(last_stamp_), out.put(out_of_range_), out.put(camera_written_);
  return out.take();
}

void Writer::restoreState(const std::string& bytes) {
  StateReader in(bytes, "the recorder");
  in.get(frames_), in.get(actions_), in.get(last_stamp_), in.get(out_of_range_), in.get(camera_written_);
  in.expectEnd();
  if (camera_written_) camera_ = readCameraFile((fs::path(folder_) / kCameraFile).string());
}

// ------------------------------------------------------------ reader

std::string Reader::path(const std::string& file) const { return (fs::path(folder_) / file).string(); }

Reader::Reader(std::string folder, const std::string& camera_file) : folder_(std::move(folder)) {
  if (!fs::is_directory(folder_))
    throw Error("recording '" + folder_ + "' is not a folder; give the run folder of `aom run --record` "
                "(or another TUM RGB-D layout folder)");
  // The recording's own camera.yaml; `camera_file` (a later calibration) replaces its pose and,
  // when it has them, its intrinsics.
  const bool own = fs::exists(path(kCameraFile));
  if (!own && camera_file.empty())
    throw Error("recording '" + folder_ + "' has no " + kCameraFile + " (intrinsics and T_W_C); recordings of "
                "`aom run --record` have one; for another TUM-layout dataset write one (README, \"Recording and replay\")");
  if (own) camera_ = readCameraFile(path(kCameraFile));
  if (!camera_file.empty()) {
    const CameraFile other = readCameraFile(camera_file);
    camera_.T_W_C = other.T_W_C;
    if (other.intrinsics) camera_.intrinsics = other.intrinsics;
    if (!own) camera_.depth_factor = other.depth_factor;
  }
  if (!camera_.intrinsics)
    throw Error((own ? path(kCameraFile) : camera_file) +
                ": a recording's camera file needs the intrinsics (width, height, fx, fy, cx, cy)");

  if (fs::exists(path("associations.txt")) && !readAssociations(path("associations.txt")).empty()) {
    pairs_ = readAssociations(path("associations.txt"));
  } else if (fs::exists(path("rgb.txt")) && fs::exists(path("depth.txt"))) {
    pairs_ = associate(readFileList(path("rgb.txt")), readFileList(path("depth.txt")), 0.02);
  } else {
    throw Error("recording '" + folder_ + "' has neither associations.txt nor rgb.txt and depth.txt: not a TUM RGB-D "
                "layout (aom run --record writes one)");
  }
  if (pairs_.empty()) throw Error("recording '" + folder_ + "' holds no frames (associations.txt / rgb.txt are empty)");
  for (std::size_t i = 1; i < pairs_.size(); ++i)
    if (pairs_[i].rgb.stamp <= pairs_[i - 1].rgb.stamp)
      throw Error("recording '" + folder_ + "': frame " + std::to_string(i) + " (" + pairs_[i].rgb.file +
                  ") is not later than the one before; the lists must be in time order");

  if (fs::exists(path(kActionsFile))) actions_ = readActions(path(kActionsFile));
  if (fs::exists(path(kMotionFile))) estimates_ = readEstimates(path(kMotionFile));
  for (const auto& a : actions_)
    if (a.frames_before > pairs_.size())
      throw Error(path(kActionsFile) + ": action " + std::to_string(a.index) + " comes after frame " +
                  std::to_string(a.frames_before) + " but the recording holds " + std::to_string(pairs_.size()) +
                  " frames: the lists were cut short");

  if (fs::exists(path(kTruthFile))) {
    // Only aom's object trajectory counts: a TUM benchmark groundtruth.txt is the camera's.
    std::ifstream in(path(kTruthFile));
    std::string line;
    bool object_trajectory = false;
    while (std::getline(in, line) && !line.empty() && line[0] == '#')
      if (line.rfind("# object: ", 0) == 0) object_trajectory = true, object_name_ = line.substr(10);
    if (object_trajectory) {
      const std::vector<StampedPose> poses = readTrajectory(path(kTruthFile));
      std::map<long long, Pose3> by_stamp;
      for (const auto& p : poses) by_stamp[std::llround(p.stamp * 1e6)] = p.pose;
      for (std::size_t i = 0; i < pairs_.size(); ++i) {
        const auto found = by_stamp.find(std::llround(pairs_[i].rgb.stamp * 1e6));
        if (found == by_stamp.end())
          throw Error(path(kTruthFile) + ": no pose at " + stampText(pairs_[i].rgb.stamp) + ", the stamp of frame " +
                      std::to_string(i) + " (" + pairs_[i].rgb.file + "); the object trajectory needs one line per capture");
        truth_.push_back(found->second);
      }
      if (fs::exists(path(kMeshFile))) mesh_ = readMeshPly(path(kMeshFile));
    }
  }
}

const MotionEstimate* Reader::estimate(int loop, const SupportTask& task) const {
  for (const auto& e : estimates_)
    if (e.loop == loop && e.task == task) return &e.estimate;
  return nullptr;
}

RgbdFrame Reader::frame(std::size_t i) const {
  if (i >= pairs_.size())
    throw Error("recording '" + folder_ + "' holds " + std::to_string(pairs_.size()) + " frames; frame " +
                std::to_string(i) + " does not exist");
  RgbdFrame frame;
  frame.intrinsics = *camera_.intrinsics;
  frame.T_W_C = camera_.T_W_C;
  frame.stamp = pairs_[i].rgb.stamp;
  frame.rgb = readRgbPng(path(pairs_[i].rgb.file), frame.intrinsics.width, frame.intrinsics.height);
  frame.depth = readDepthPng(path(pairs_[i].depth.file), frame.intrinsics.width, frame.intrinsics.height,
                             camera_.depth_factor);
  return frame;
}

}  // namespace aom::recording
