// sim_kinect_v1: RGB-D frames of the simulated scene, ray cast with Embree,
// with the Kinect v1 sensor model.
#include <random>

#include <aom/camera.hpp>
#include <aom/world.hpp>

#include "decor.hpp"
#include "kinect_model.hpp"
#include "renderer.hpp"
#include "sim_world.hpp"

namespace aom::sim {

namespace {

Eigen::Vector3d vector3(const std::vector<double>& v) { return {v[0], v[1], v[2]}; }

/// acos on [0, 1] within 7e-5 rad (Abramowitz & Stegun 4.4.45); std::acos
/// was a fifth of the noise pass, and the angular noise term needs no more.
inline double fastAcos(double x) {
  return std::sqrt(1.0 - x) * (1.5707288 + x * (-0.2121144 + x * (0.0742610 - 0.0187293 * x)));
}

/// Round half up for values above -1e6; std::lround is a noticeable share of a frame.
inline int roundToInt(double x) { return int(x + 1e6 + 0.5) - 1000000; }

/// Camera pose looking at `target` from `distance`, `elevation` above the
/// table and `azimuth` around it (0 = from +x). OpenCV axes: z forward, y down.
Pose3 lookFrom(const Eigen::Vector3d& target, double distance, double elevation, double azimuth) {
  const Eigen::Vector3d eye =
      target + distance * Eigen::Vector3d(std::cos(elevation) * std::cos(azimuth), std::cos(elevation) * std::sin(azimuth),
                                          std::sin(elevation));
  return lookAt(eye, target);
}

class SimKinectV1 final : public Camera {
 public:
  static constexpr const char* kSummary = "Kinect v1 RGB-D by Embree ray casting, Nguyen 2012 noise, disparity quantisation";

  static ParamSchema parameters() {
    ParamSchema s;
    s.instance("world", "world", "world", "the mujoco_world to look at");
    s.integer("width", 640, "px", "image width").range(16, 4096);
    s.integer("height", 480, "px", "image height").range(16, 4096);
    s.real("fx", 525.0, "px", "focal length x").range(1, 20000);
    s.real("fy", 525.0, "px", "focal length y").range(1, 20000);
    s.real("cx", 319.5, "px", "principal point x").range(0, 4096);
    s.real("cy", 239.5, "px", "principal point y").range(0, 4096);
    s.reals("look_at", {0.0, 0.0, 0.06}, "m", "point the camera looks at, table frame").elements(3);
    s.real("distance", 0.8, "m", "from the camera to look_at").range(0.2, 5.0);
    s.real("elevation_deg", 35.0, "deg", "line of sight above the table plane").range(1.0, 90.0);
    s.real("azimuth_deg", 180.0, "deg", "direction from look_at to the camera, about the table normal (0 = +x)")
        .range(-360, 360);
    s.choice("noise", "kinect_v1", {"kinect_v1", "none"}, "sensor model; none gives exact depth and colour");
    s.real("lateral_sigma_px", 0.8, "px", "lateral noise (ray jitter)").range(0, 5);
    s.real("disparity_step_px", 0.125, "px", "disparity quantisation step").range(0.001, 1);
    s.real("baseline", 0.075, "m", "projector-to-camera baseline").range(0.01, 0.5);
    s.real("disparity_focal", 580.0, "px", "IR camera focal length used for disparity").range(10, 5000);
    s.reals("range", {0.5, 4.0}, "m", "no return outside [near, far]").range(0.05, 20).elements(2);
    s.real("max_incidence_deg", 78.0, "deg", "no return beyond this angle of incidence").range(1, 90);
    s.real("edge_jump", 0.03, "m", "depth jump that marks a discontinuity").range(0.001, 1);
    s.real("edge_dropout", 0.6, "", "probability of no return at a discontinuity").range(0, 1);
    s.real("rgb_sigma", 2.0, "levels", "RGB noise, 8-bit levels").range(0, 50);
    s.integers("rgb_offset", {1, 0}, "px", "RGB-to-depth misalignment (u, v)").range(-10, 10).elements(2);
    s.reals("light_direction", {-0.3, -0.2, 1.0}, "", "direction towards the light, table frame").elements(3);
    s.real("ambient", 0.35, "", "share of light that does not depend on the surface angle").range(0, 1);
    return s;
  }

 protected:
  void onConfigure(const Params& params, Context& context) override {
    world_ = &simWorldOf(context.instance<World>(params.text("world")), "world", params.text("world"));
    K_.width = int(params.integer("width"));
    K_.height = int(params.integer("height"));
    K_.fx = params.real("fx");
    K_.fy = params.real("fy");
    K_.cx = params.real("cx");
    K_.cy = params.real("cy");
    T_W_C_ = lookFrom(vector3(params.reals("look_at")), params.real("distance"), params.real("elevation_deg") * M_PI / 180,
                    params.real("azimuth_deg") * M_PI / 180);
    readNoise(params);
    light_ = vector3(params.reals("light_direction"));
    if (light_.norm() < 1e-9) throw ConfigError("light_direction", "must not be the zero vector");
    light_.normalize();
    ambient_ = params.real("ambient");
    normal_.reseed(context.seed());
    // The camera does not move: its pixel rays are computed once.
    for (int v = 0; v < K_.height; ++v)
      for (int u = 0; u < K_.width; ++u) {
        const Eigen::Vector3d ray_C = K_.backProject(u, v, 1.0).normalized();
        rays_W_.push_back((T_W_C_.linear() * ray_C).cast<float>());
        ray_z_.push_back(float(ray_C.z()));
      }
    buildScene();
    checkSeesTheTable();
  }

  Intrinsics doIntrinsics() const override { return K_; }
  // The scene's poses are read from the physics at every capture; the noise
  // stream is the camera's only own state.
  void onSaveState(StateWriter& out) const override { out.put(normal_.position()); }
  void onRestoreState(StateReader& in) override { normal_.seek(in.read<std::uint64_t>()); }

  RgbdFrame doCapture() override {
    updatePoses();
    RgbdFrame frame;
    frame.intrinsics = K_;
    frame.T_W_C = T_W_C_;
    frame.stamp = world_->physics().time();
    frame.rgb.assign(3 * K_.pixelCount(), 0);
    std::vector<float> exact(K_.pixelCount(), NAN), incidence(K_.pixelCount(), 1.0f);  // cos of the incidence
    renderExact(frame.rgb, exact, incidence);
    if (!noise_.enabled) {
      frame.depth = std::move(exact);
      return frame;
    }
    frame.depth.assign(K_.pixelCount(), NAN);
    // Lateral noise: each pixel reads the exact depth at a jittered position
    // (nearest pixel), which displaces depth edges as the sensor does.
    for (int v = 0; v < K_.height; ++v)
      for (int u = 0; u < K_.width; ++u) {
        const int su = std::clamp(roundToInt(u + noise_.lateral_sigma_px * normal_()), 0, K_.width - 1);
        const int sv = std::clamp(roundToInt(v + noise_.lateral_sigma_px * normal_()), 0, K_.height - 1);
        const std::size_t source = std::size_t(sv) * K_.width + su;
        if (std::isnan(exact[source])) continue;
        const double theta = fastAcos(incidence[source]);
        frame.depth[std::size_t(v) * K_.width + u] = measureDepth(exact[source], theta, noise_, normal_());
      }
    dropEdges(exact, frame.depth);
    perturbColour(frame.rgb);
    return frame;
  }

 private:
  void readNoise(const Params& params) {
    noise_.enabled = params.text("noise") == "kinect_v1";
    noise_.lateral_sigma_px = params.real("lateral_sigma_px");
    noise_.disparity_step_px = params.real("disparity_step_px");
    noise_.baseline_m = params.real("baseline");
    noise_.disparity_focal_px = params.real("disparity_focal");
    noise_.min_range_m = params.reals("range")[0];
    noise_.max_range_m = params.reals("range")[1];
    if (noise_.min_range_m >= noise_.max_range_m)
      throw ConfigError("range", "near must be below far; got [" + std::to_string(noise_.min_range_m) + ", " +
                                     std::to_string(noise_.max_range_m) + "]");
    noise_.max_incidence_rad = params.real("max_incidence_deg") * M_PI / 180;
    noise_.edge_jump_m = params.real("edge_jump");
    noise_.edge_dropout_probability = params.real("edge_dropout");
    noise_.rgb_sigma = params.real("rgb_sigma");
    noise_.rgb_offset_u_px = int(params.integers("rgb_offset")[0]);
    noise_.rgb_offset_v_px = int(params.integers("rgb_offset")[1]);
  }

  void buildScene() {
    for (const Decor& d : world_->decor()) renderer_.add(d.mesh, d.texture, d.color);
    object_handle_ = renderer_.add(world_->object().mesh, world_->objectTexture(), {180, 180, 180});
    for (const GripperPart& part : world_->physics().gripperParts())
      gripper_handles_.push_back(renderer_.add(boxMesh(part.half_extents), nullptr, {60, 60, 65}));
    updatePoses();
  }

  void updatePoses() {
    renderer_.setPose(object_handle_, world_->physics().objectPose());
    const auto parts = world_->physics().gripperParts();
    for (std::size_t i = 0; i < parts.size(); ++i) renderer_.setPose(gripper_handles_[i], parts[i].T_W_P);
    // Parts that left the scene (mjcf_arm replaced the floating gripper) go far below the floor.
    for (std::size_t i = parts.size(); i < gripper_handles_.size(); ++i)
      renderer_.setPose(gripper_handles_[i], Pose3(Eigen::Translation3d(0, 0, -1000.0)));
    renderer_.commit();
  }

  /// Colour, exact depth and incidence angle of every pixel, ray cast in 4 x 4 tiles.
  void renderExact(std::vector<std::uint8_t>& rgb, std::vector<float>& depth, std::vector<float>& incidence) const {
    const Eigen::Vector3d origin = T_W_C_.translation();
    Eigen::Vector3f directions[Renderer::kPacket];
    std::size_t index[Renderer::kPacket];
    Renderer::Hit hits[Renderer::kPacket];
    for (int v0 = 0; v0 < K_.height; v0 += 4)
      for (int u0 = 0; u0 < K_.width; u0 += 4) {
        int count = 0;
        for (int v = v0; v < std::min(v0 + 4, K_.height); ++v)
          for (int u = u0; u < std::min(u0 + 4, K_.width); ++u) {
            index[count] = std::size_t(v) * K_.width + u;
            directions[count] = rays_W_[index[count]];
            ++count;
          }
        renderer_.castPacket(origin, directions, count, hits);
        for (int i = 0; i < count; ++i) {
          if (!hits[i].valid()) continue;
          depth[index[i]] = float(hits[i].t) * ray_z_[index[i]];
          // The cosine of the incidence angle; the noise pass takes the acos where it needs it.
          incidence[index[i]] = std::clamp(-hits[i].normal_W.cast<float>().dot(directions[i]), 0.0f, 1.0f);
          shade(hits[i], rgb.data() + 3 * index[i]);
        }
      }
  }

  Renderer::Hit castPixel(double u, double v) const {
    return renderer_.cast(T_W_C_.translation(), T_W_C_.linear() * K_.backProject(u, v, 1.0).normalized());
  }

  void checkSeesTheTable() const {
    const Renderer::Hit hit = castPixel(K_.cx, K_.cy);
    const double z = hit.valid() ? hit.t : INFINITY;
    if (!hit.valid() || z > noise_.max_range_m)
      throw ConfigError("look_at", "the camera's line of sight hits nothing within " + std::to_string(noise_.max_range_m) +
                                       " m: it does not see the table; check look_at, distance, elevation_deg and azimuth_deg");
  }

  void shade(const Renderer::Hit& hit, std::uint8_t* rgb) const {
    if (!hit.valid()) return;  // black beyond the scene
    const double lambert = ambient_ + (1.0 - ambient_) * std::max(0.0, hit.normal_W.dot(light_));
    rgb[0] = std::uint8_t(std::min(255.0, hit.albedo.r * lambert));
    rgb[1] = std::uint8_t(std::min(255.0, hit.albedo.g * lambert));
    rgb[2] = std::uint8_t(std::min(255.0, hit.albedo.b * lambert));
  }

  // A return is lost with some probability where the true depth jumps
  // between 4-neighbours (the projector pattern breaks up at edges).
  void dropEdges(const std::vector<float>& exact, std::vector<float>& depth) {
    const auto jump = [&](std::size_t a, std::size_t b) {
      return std::isnan(exact[a]) != std::isnan(exact[b]) || std::abs(exact[a] - exact[b]) > noise_.edge_jump_m;
    };
    for (int v = 1; v + 1 < K_.height; ++v)
      for (int u = 1; u + 1 < K_.width; ++u) {
        const std::size_t i = std::size_t(v) * K_.width + u;
        if (std::isnan(depth[i])) continue;
        const bool edge = jump(i, i - 1) || jump(i, i + 1) || jump(i, i - K_.width) || jump(i, i + K_.width);
        if (edge && normal_.uniform() < noise_.edge_dropout_probability) depth[i] = NAN;
      }
  }

  void perturbColour(std::vector<std::uint8_t>& rgb) {
    std::vector<std::uint8_t> shifted(rgb.size(), 0);
    for (int v = 0; v < K_.height; ++v)
      for (int u = 0; u < K_.width; ++u) {
        const int su = std::clamp(u + noise_.rgb_offset_u_px, 0, K_.width - 1);
        const int sv = std::clamp(v + noise_.rgb_offset_v_px, 0, K_.height - 1);
        for (int c = 0; c < 3; ++c) {
          const double value = rgb[3 * (std::size_t(sv) * K_.width + su) + c] + noise_.rgb_sigma * normal_();
          shifted[3 * (std::size_t(v) * K_.width + u) + c] = std::uint8_t(std::clamp(roundToInt(value), 0, 255));
        }
      }
    rgb.swap(shifted);
  }

  SimWorld* world_ = nullptr;
  Intrinsics K_;
  Pose3 T_W_C_ = Pose3::Identity();
  KinectNoise noise_;
  Eigen::Vector3d light_ = Eigen::Vector3d::UnitZ();
  double ambient_ = 0.35;
  FastNormal normal_;
  std::vector<Eigen::Vector3f> rays_W_;  ///< unit ray of every pixel, table frame
  std::vector<float> ray_z_;             ///< its z in the camera frame: depth = t * z
  Renderer renderer_;
  int object_handle_ = -1;
  std::vector<int> gripper_handles_;
};

}  // namespace

AOM_PLUGIN(camera, SimKinectV1, "sim_kinect_v1")

}  // namespace aom::sim
