#pragma once
// What every live RGB-D camera plugin does besides talking to its device
// (kinect_v1, openni2, and out-of-tree drivers): the pose file, a raw dump in
// place of the device, the capture timeout, the frames' stamps and the
// position in the dump that a resumed run continues from.
#include <chrono>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <aom/camera.hpp>
#include <aom/depth_camera/depth_sensor.hpp>

namespace aom::depth_camera {

/// The camera's pose from `pose_file` (a camera.yaml of `aom calibrate`); an
/// empty path means "not calibrated": identity, with a warning (aom calibrate
/// itself runs the camera that way). Throws ConfigError("pose_file").
Pose3 readPoseFile(const std::string& path, Logger& log);

/// A live camera: configures the parameters every driver has, then the
/// driver's own (onConfigureDevice); captures from the raw dump when one is
/// given, else from the device (captureFromDevice).
class DepthCamera : public Camera {
 public:
  /// The help texts of the parameters every live camera has, in the driver's words.
  struct SharedParamHelp {
    const char* raw_dump;
    const char* dump_byte_order;
    const char* timeout_s;
  };
  /// Declares pose_file, raw_dump, dump_byte_order and timeout_s (after the driver's own).
  static void declareSharedParams(ParamSchema& s, const SharedParamHelp& help);

 protected:
  /// The driver's parameters and device. `first_dump_frame` is the raw dump's
  /// first frame when raw_dump is set (no device is opened then), else null.
  /// Returns the intrinsics every frame carries.
  virtual Intrinsics onConfigureDevice(const Params& params, const RawDump::Frame* first_dump_frame) = 0;
  /// One frame from the device: depth in metres, colour and stamp
  /// (secondsSinceStart() when it arrived).
  virtual void captureFromDevice(RgbdFrame& frame) = 0;
  /// A raw dump's depth samples in metres, as the device's would be.
  virtual std::vector<float> dumpDepthToMetres(const std::vector<std::uint16_t>& samples) const = 0;

  double timeoutSeconds() const { return timeout_s_; }
  double secondsSinceStart() const;
  /// The raw dump replayed instead of a device; null when there is none.
  const RawDump* rawDump() const { return dump_ ? &*dump_ : nullptr; }

 private:
  void onConfigure(const Params& params, Context& context) final;
  Intrinsics doIntrinsics() const final { return K_; }
  void onSaveState(StateWriter& out) const final { out.put(std::uint64_t(next_dump_frame_)); }
  void onRestoreState(StateReader& in) final { next_dump_frame_ = std::size_t(in.read<std::uint64_t>()); }
  RgbdFrame doCapture() final;

  Intrinsics K_;
  Pose3 T_W_C_ = Pose3::Identity();
  double timeout_s_ = 2.0;
  bool little_endian_ = true;
  std::chrono::steady_clock::time_point start_;
  std::optional<RawDump> dump_;
  std::size_t next_dump_frame_ = 0;
};

}  // namespace aom::depth_camera
