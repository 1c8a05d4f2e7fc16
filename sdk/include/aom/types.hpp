#pragma once
// Plain data types that cross the plugin boundary. Standard library and Eigen
// only: conversions to PCL and OpenCV types live in framework-side adapters.
//
// Frames: W is the table frame (z up, table top at z = 0); C a camera frame
// (x right, y down, z forward, as in OpenCV); M the model frame. A pose named
// T_A_B maps coordinates in B to coordinates in A.
#include <array>
#include <cmath>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Geometry>

namespace aom {

using Pose3 = Eigen::Isometry3d;
using Matrix6d = Eigen::Matrix<double, 6, 6>;

/// True when the pose's rotation is orthonormal with determinant +1 and every
/// entry is finite.
inline bool isRigid(const Pose3& pose, double tolerance = 1e-6) {
  const Eigen::Matrix3d R = pose.linear();
  return pose.matrix().allFinite() &&
         (R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() < tolerance &&
         std::abs(R.determinant() - 1.0) < tolerance;
}

/// The pose T_W_C of a camera at `eye` looking at `target`, in OpenCV axes: z
/// along the view, x to the right, y down, so that the world's +z is up in the
/// image (looking straight down or up, x is the world's +x).
inline Pose3 lookAt(const Eigen::Vector3d& eye, const Eigen::Vector3d& target) {
  const Eigen::Vector3d z = (target - eye).normalized();
  Eigen::Vector3d x = z.cross(Eigen::Vector3d::UnitZ());
  if (x.norm() < 1e-9) x = Eigen::Vector3d::UnitX();
  x.normalize();
  Pose3 pose = Pose3::Identity();
  pose.linear() << x, z.cross(x), z;
  pose.translation() = eye;
  return pose;
}

/// Pinhole intrinsics of a depth-registered RGB-D camera.
struct Intrinsics {
  int width = 640;
  int height = 480;
  double fx = 525.0;
  double fy = 525.0;
  double cx = 319.5;
  double cy = 239.5;

  /// Camera-frame point seen at pixel (u, v) at the given depth (metres).
  Eigen::Vector3d backProject(double u, double v, double depth) const {
    return {(u - cx) * depth / fx, (v - cy) * depth / fy, depth};
  }
  /// Pixel coordinates of a camera-frame point (z > 0).
  Eigen::Vector2d project(const Eigen::Vector3d& p_C) const {
    return {fx * p_C.x() / p_C.z() + cx, fy * p_C.y() / p_C.z() + cy};
  }
  std::size_t pixelCount() const { return std::size_t(width) * std::size_t(height); }
};

/// One RGB-D capture. Depth is registered to RGB.
struct RgbdFrame {
  Intrinsics intrinsics;
  std::vector<std::uint8_t> rgb;  ///< row-major, 3 bytes per pixel (R, G, B)
  std::vector<float> depth;       ///< row-major metres along the optical axis; NaN = no return
  Pose3 T_W_C = Pose3::Identity();  ///< camera pose in the table frame
  double stamp = 0.0;               ///< seconds since the start of the run
  std::uint64_t index = 0;          ///< running frame number

  float depthAt(int u, int v) const { return depth[std::size_t(v) * intrinsics.width + u]; }
};

/// Per-pixel object mask (1 = object), row-major, same size as the frame.
struct ImageMask {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> data;
};

struct Rgb {
  std::uint8_t r = 0, g = 0, b = 0;
  friend bool operator==(const Rgb& a, const Rgb& b) { return a.r == b.r && a.g == b.g && a.b == b.b; }
};

/// Points with optional colours, normals and the pixel each came from.
/// Optional channels are either empty or exactly as long as xyz.
struct PointCloud {
  std::vector<Eigen::Vector3f> xyz;
  std::vector<Rgb> rgb;
  std::vector<Eigen::Vector3f> normals;
  std::vector<std::int32_t> pixel;  ///< v * width + u in the source frame

  std::size_t size() const { return xyz.size(); }
  bool empty() const { return xyz.empty(); }
  bool hasColors() const { return !rgb.empty(); }
  bool hasNormals() const { return !normals.empty(); }
  bool hasPixels() const { return !pixel.empty(); }
  /// True when every optional channel is empty or matches xyz in length.
  bool consistent() const {
    const auto ok = [&](std::size_t n) { return n == 0 || n == xyz.size(); };
    return ok(rgb.size()) && ok(normals.size()) && ok(pixel.size());
  }
};

struct TriangleMesh {
  std::vector<Eigen::Vector3f> vertices;
  std::vector<Rgb> colors;  ///< per vertex, optional
  std::vector<std::array<std::int32_t, 3>> faces;
};

/// The six sides of an object-aligned bounding box, in the box frame.
/// -Z is the side on the table.
enum class ObbSide : std::uint8_t { PosX, NegX, PosY, NegY, PosZ, NegZ };

inline const char* toString(ObbSide side) {
  static const char* const names[] = {"+X", "-X", "+Y", "-Y", "+Z", "-Z"};
  return names[static_cast<int>(side)];
}
inline std::optional<ObbSide> parseObbSide(const std::string& text) {
  for (int i = 0; i < 6; ++i)
    if (text == toString(static_cast<ObbSide>(i))) return static_cast<ObbSide>(i);
  return std::nullopt;
}
/// Outward unit normal of a side in the box frame.
inline Eigen::Vector3d sideNormal(ObbSide side) {
  const int axis = static_cast<int>(side) / 2;
  const double sign = static_cast<int>(side) % 2 == 0 ? 1.0 : -1.0;
  return sign * Eigen::Vector3d::Unit(axis);
}

/// Oriented bounding box: pose of the box frame in W (centre at the origin)
/// and full edge lengths along its x, y, z axes.
struct Obb {
  Pose3 T_W_B = Pose3::Identity();
  Eigen::Vector3d extents = Eigen::Vector3d::Zero();
};

/// A support change S1S2: grasp the object through side S1 (approach) and
/// put it down so that side S2 faces the table. A tip (`tip`) grasps
/// nothing: the arm pushes side S1 near its top, away from itself, until the
/// object tips over its bottom edge onto S2, the side opposite S1.
struct SupportTask {
  /// A tip pushes S1 at this share of the object's height above its bottom.
  static constexpr double kTipPushHeight = 0.85;
  ObbSide approach = ObbSide::PosX;
  ObbSide support = ObbSide::NegZ;
  bool tip = false;
  std::string name() const { return std::string(tip ? "tip" : "") + toString(approach) + toString(support); }
  friend bool operator==(const SupportTask& a, const SupportTask& b) {
    return a.approach == b.approach && a.support == b.support && a.tip == b.tip;
  }
};

/// A straight push of the gripper tip through a point on the object surface.
struct PushAction {
  Eigen::Vector3d contact_W = Eigen::Vector3d::Zero();    ///< contact point on the object
  Eigen::Vector3d direction_W = Eigen::Vector3d::UnitX();  ///< unit, parallel to the table
  double distance = 0.02;                                  ///< metres travelled after contact
  /// The highest point of the object the camera saw, m above the table (0:
  /// not known): the arm's free-space moves to and from the push pass above it.
  double object_top = 0.0;
};

/// Turn the object over so that another side faces the table.
struct SupportChangeAction {
  SupportTask task;
  Obb obb;  ///< the object's current OBB (estimated, not ground truth)
};

/// Whether a grasp or a stance is possible, and how good it is.
struct Feasibility {
  bool feasible = false;
  double score = 0.0;  ///< in [0, 1]; 0 when not feasible
  std::string reason;  ///< why not feasible, or a short note
};

/// What an arm reports after an action.
struct ActionResult {
  bool success = false;
  std::string message;  ///< why it failed, or a short note
  double duration_s = 0.0;
  /// The rigid motion of the object the arm intended (W frame); the pipeline's
  /// initial guess for registering what it sees next.
  Pose3 intended_motion_W = Pose3::Identity();
};

/// Whether an action can be carried out and what it costs.
struct MotionEstimate {
  bool reachable = false;
  double path_cost = 0.0;  ///< joint-space path length (weighted), plugin units
  std::string reason;      ///< why unreachable
};

}  // namespace aom
