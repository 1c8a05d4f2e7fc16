// kinect_v1: a Microsoft Kinect v1 (Xbox 360, 045e:02ae) through libfreenect,
// the method's sensor: 640 x 480 RGB with depth registered to it.
//
// depth: registered (default) — libfreenect registers depth to the RGB image
//   with the device's factory calibration (FREENECT_DEPTH_REGISTERED, mm);
// depth: raw — the 11-bit disparity (FREENECT_DEPTH_11BIT) is converted to
//   metres and registered to RGB here, with ir_intrinsics and ir_to_rgb (for a
//   Kinect whose IR/RGB pair was calibrated by hand).
// raw_dump replaces the device by a folder in libfreenect's fakenect layout
// (fakenect-record): the same conversions, no hardware.
#include <libfreenect.h>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <memory>
#include <mutex>
#include <optional>
#include <thread>

#include <aom/depth_camera/depth_camera.hpp>

namespace aom::kinect {
namespace {

/// The device side: libfreenect's event loop on its own thread, the latest
/// depth and video buffers copied out of its callbacks.
class FreenectDevice {
 public:
  FreenectDevice(const std::string& serial, bool registered) : registered_(registered) {
    if (freenect_init(&context_, nullptr) < 0 || context_ == nullptr)
      throw DeviceError("kinect_v1: libfreenect could not start (freenect_init failed): is libusb usable here (USB "
                        "access in a container: --device /dev/bus/usb)?");
    freenect_set_log_level(context_, FREENECT_LOG_FATAL);
    freenect_select_subdevices(context_, FREENECT_DEVICE_CAMERA);
    std::vector<std::string> serials;
    freenect_device_attributes* list = nullptr;
    if (freenect_list_device_attributes(context_, &list) >= 0) {
      for (freenect_device_attributes* item = list; item != nullptr; item = item->next)
        serials.push_back(item->camera_serial != nullptr ? item->camera_serial : "(no serial)");
      freenect_free_device_attributes(list);
    }
    const int count = freenect_num_devices(context_);
    std::string found;
    for (const auto& s : serials) found += (found.empty() ? "" : ", ") + s;
    if (count <= 0) {
      freenect_shutdown(context_);
      throw DeviceError("kinect_v1: no Kinect v1 found: libfreenect sees 0 devices (camera 045e:02ae). Connect the "
                        "Kinect to a USB 2 port with its own mains adapter, check `lsusb | grep 045e`, and give this "
                        "user access to it (a udev rule, or run as root); without hardware, set raw_dump");
    }
    const int opened = serial.empty() ? freenect_open_device(context_, &device_, 0)
                                      : freenect_open_device_by_camera_serial(context_, &device_, serial.c_str());
    if (opened < 0 || device_ == nullptr) {
      freenect_shutdown(context_);
      throw DeviceError(serial.empty() ? "kinect_v1: the Kinect v1 (" + found + ") would not open; is another program using it?"
                                       : "kinect_v1: no Kinect v1 with serial '" + serial + "'; found: " + found);
    }
    freenect_set_user(device_, this);
    const freenect_frame_mode depth_mode = freenect_find_depth_mode(
        FREENECT_RESOLUTION_MEDIUM, registered ? FREENECT_DEPTH_REGISTERED : FREENECT_DEPTH_11BIT);
    const freenect_frame_mode video_mode = freenect_find_video_mode(FREENECT_RESOLUTION_MEDIUM, FREENECT_VIDEO_RGB);
    if (!depth_mode.is_valid || !video_mode.is_valid || freenect_set_depth_mode(device_, depth_mode) < 0 ||
        freenect_set_video_mode(device_, video_mode) < 0) {
      close();
      throw DeviceError("kinect_v1: the Kinect does not accept 640 x 480 RGB with " +
                        std::string(registered ? "registered" : "11-bit") + " depth");
    }
    freenect_set_depth_callback(device_, [](freenect_device* d, void* data, std::uint32_t) {
      static_cast<FreenectDevice*>(freenect_get_user(d))->store(data, true);
    });
    freenect_set_video_callback(device_, [](freenect_device* d, void* data, std::uint32_t) {
      static_cast<FreenectDevice*>(freenect_get_user(d))->store(data, false);
    });
    if (freenect_start_depth(device_) < 0 || freenect_start_video(device_) < 0) {
      close();
      throw DeviceError("kinect_v1: the Kinect's streams would not start");
    }
    running_ = true;
    loop_ = std::thread([this] {
      timeval wait{0, 100000};
      while (running_)
        if (freenect_process_events_timeout(context_, &wait) < 0) {
          failed_ = true;
          cv_.notify_all();
          return;
        }
    });
  }
  ~FreenectDevice() { close(); }

  /// The first depth and video pair that arrives after the call.
  void next(std::vector<std::uint16_t>& depth, std::vector<std::uint8_t>& rgb, double timeout_s) {
    std::unique_lock<std::mutex> lock(mutex_);
    const std::uint64_t depth_seen = depth_count_, video_seen = video_count_;
    const bool arrived = cv_.wait_for(lock, std::chrono::duration<double>(timeout_s), [&] {
      return failed_ || (depth_count_ > depth_seen && video_count_ > video_seen);
    });
    if (failed_) throw DeviceError("kinect_v1: libfreenect's event loop failed (the Kinect was unplugged?)");
    if (!arrived)
      throw DeviceError("kinect_v1: no depth and colour frame within " + std::to_string(timeout_s) +
                        " s (depth frames so far " + std::to_string(depth_count_) + ", colour " +
                        std::to_string(video_count_) + "); check the USB connection and the power supply");
    depth = depth_;
    rgb = video_;
  }

 private:
  void store(void* data, bool is_depth) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (is_depth) {
      const auto* p = static_cast<const std::uint16_t*>(data);
      depth_.assign(p, p + 640 * 480);
      ++depth_count_;
    } else {
      const auto* p = static_cast<const std::uint8_t*>(data);
      video_.assign(p, p + 640 * 480 * 3);
      ++video_count_;
    }
    cv_.notify_all();
  }
  void close() {
    running_ = false;
    if (loop_.joinable()) loop_.join();
    if (device_ != nullptr) {
      freenect_stop_depth(device_);
      freenect_stop_video(device_);
      freenect_close_device(device_);
      device_ = nullptr;
    }
    if (context_ != nullptr) {
      freenect_shutdown(context_);
      context_ = nullptr;
    }
  }

  bool registered_;
  freenect_context* context_ = nullptr;
  freenect_device* device_ = nullptr;
  std::thread loop_;
  std::atomic<bool> running_{false}, failed_{false};
  std::mutex mutex_;
  std::condition_variable cv_;
  std::vector<std::uint16_t> depth_;
  std::vector<std::uint8_t> video_;
  std::uint64_t depth_count_ = 0, video_count_ = 0;
};

Pose3 poseFrom(const std::vector<double>& v) {
  Pose3 pose(Eigen::AngleAxisd(v[5] * M_PI / 180, Eigen::Vector3d::UnitZ()) *
             Eigen::AngleAxisd(v[4] * M_PI / 180, Eigen::Vector3d::UnitY()) *
             Eigen::AngleAxisd(v[3] * M_PI / 180, Eigen::Vector3d::UnitX()));
  pose.translation() << v[0], v[1], v[2];
  return pose;
}

class KinectV1 final : public depth_camera::DepthCamera {
 public:
  static constexpr const char* kSummary = "Microsoft Kinect v1 through libfreenect: 640 x 480 RGB, depth registered to it";

  static ParamSchema parameters() {
    ParamSchema s;
    s.text("serial", "", "camera serial of the Kinect to open; empty: the first one found");
    s.choice("depth", "registered", {"registered", "raw"},
             "registered: libfreenect registers depth to RGB with the device's factory calibration; raw: 11-bit "
             "disparity converted and registered here with ir_intrinsics and ir_to_rgb");
    s.real("fx", 525.0, "px", "RGB focal length x (Kinect v1 default as in ROS openni_camera)").range(1, 5000);
    s.real("fy", 525.0, "px", "RGB focal length y").range(1, 5000);
    s.real("cx", 319.5, "px", "RGB principal point x").range(0, 4096);
    s.real("cy", 239.5, "px", "RGB principal point y").range(0, 4096);
    s.reals("ir_intrinsics", {594.21, 591.04, 339.31, 242.74}, "px",
            "depth: raw only: IR camera fx, fy, cx, cy (N. Burrus' Kinect v1 calibration)")
        .elements(4);
    s.reals("ir_to_rgb", {0.019985, -0.000744, -0.010917, 0.0, 0.0, 0.0}, "m, m, m, deg, deg, deg",
            "depth: raw only: the IR camera's pose in the RGB camera's frame (p_rgb = R p_ir + t), x y z roll pitch yaw")
        .elements(6);
    declareSharedParams(
        s, {"a folder in libfreenect's fakenect layout (INDEX.txt, d-*.pgm, r-*.ppm) read instead of a device; frames "
            "repeat after the last",
            "16-bit PGM samples of raw_dump: little-endian as fakenect-record writes them, or big as the PGM standard",
            "longest wait for a depth and colour frame from the device"});
    return s;
  }

 protected:
  Intrinsics onConfigureDevice(const Params& params, const depth_camera::RawDump::Frame* first_dump_frame) override {
    registered_ = params.text("depth") == "registered";
    Intrinsics K;
    K.width = 640;
    K.height = 480;
    K.fx = params.real("fx"), K.fy = params.real("fy"), K.cx = params.real("cx"), K.cy = params.real("cy");
    const auto& ir = params.reals("ir_intrinsics");
    K_ir_ = K;
    K_ir_.fx = ir[0], K_ir_.fy = ir[1], K_ir_.cx = ir[2], K_ir_.cy = ir[3];
    T_rgb_ir_ = poseFrom(params.reals("ir_to_rgb"));
    if (first_dump_frame != nullptr) {
      K.width = K_ir_.width = first_dump_frame->depth.width;
      K.height = K_ir_.height = first_dump_frame->depth.height;
      if (K.cx >= K.width || K.cy >= K.height)
        throw ConfigError("cx", "the principal point (" + std::to_string(K.cx) + ", " + std::to_string(K.cy) +
                                    ") lies outside the dump's " + std::to_string(K.width) + " x " +
                                    std::to_string(K.height) + " images; give its intrinsics (fx, fy, cx, cy)");
      log().info("kinect_v1: replaying the raw dump " + rawDump()->folder() + " (" + std::to_string(rawDump()->size()) +
                 " frames) instead of a device");
      return K;
    }
    device_ = std::make_unique<FreenectDevice>(params.text("serial"), registered_);
    log().info(std::string("kinect_v1: streaming 640 x 480 RGB and ") + (registered_ ? "registered" : "11-bit") + " depth");
    return K;
  }

  void captureFromDevice(RgbdFrame& frame) override {
    std::vector<std::uint16_t> depth;
    device_->next(depth, frame.rgb, timeoutSeconds());
    frame.stamp = secondsSinceStart();
    frame.depth = toMetres(depth);
  }

  std::vector<float> dumpDepthToMetres(const std::vector<std::uint16_t>& samples) const override {
    return toMetres(samples);
  }

 private:
  std::vector<float> toMetres(const std::vector<std::uint16_t>& depth) const {
    if (registered_) return depth_camera::depthUnitsToMetres(depth.data(), depth.size(), 0.001, depth_camera::kKinectMmMax);
    return depth_camera::registerDepth(depth_camera::kinectRawToMetres(depth.data(), depth.size()), K_ir_, intrinsics(), T_rgb_ir_);
  }

  bool registered_ = true;
  Intrinsics K_ir_;
  Pose3 T_rgb_ir_ = Pose3::Identity();  ///< IR camera coordinates to RGB camera coordinates (ir_to_rgb)
  std::unique_ptr<FreenectDevice> device_;
};

}  // namespace

AOM_PLUGIN(camera, KinectV1, "kinect_v1")

}  // namespace aom::kinect
