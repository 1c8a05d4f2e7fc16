#include "aom/depth_camera/depth_camera.hpp"

#include <aom/errors.hpp>

#include "aom/recording/recording.hpp"

namespace aom::depth_camera {

Pose3 readPoseFile(const std::string& path, Logger& log) {
  if (path.empty()) {
    log.warn("pose_file is empty: the camera is not calibrated and reports T_W_C = identity; run `aom calibrate "
             "CONFIG` before modelling");
    return Pose3::Identity();
  }
  try {
    return recording::readCameraFile(path).T_W_C;
  } catch (const Error& error) {
    throw ConfigError("pose_file", std::string(error.what()));
  }
}

void DepthCamera::declareSharedParams(ParamSchema& s, const SharedParamHelp& help) {
  s.path("pose_file", "", "camera.yaml with the camera's pose in the table frame, written by `aom calibrate CONFIG`; "
                          "empty: not calibrated (identity)")
      .required();
  s.path("raw_dump", "", help.raw_dump).mustExist();
  s.choice("dump_byte_order", "little", {"little", "big"}, help.dump_byte_order);
  s.real("timeout_s", 2.0, "s", help.timeout_s).range(0.05, 60);
}

void DepthCamera::onConfigure(const Params& params, Context& context) {
  (void)context;
  T_W_C_ = readPoseFile(params.text("pose_file"), log());
  timeout_s_ = params.real("timeout_s");
  little_endian_ = params.text("dump_byte_order") == "little";
  start_ = std::chrono::steady_clock::now();
  if (params.text("raw_dump").empty()) {
    K_ = onConfigureDevice(params, nullptr);
    return;
  }
  RawDump::Frame first;
  try {
    dump_.emplace(params.text("raw_dump"));
    first = dump_->frame(0, little_endian_);
  } catch (const Error& error) {
    throw ConfigError("raw_dump", error.what());
  }
  K_ = onConfigureDevice(params, &first);
}

double DepthCamera::secondsSinceStart() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
}

RgbdFrame DepthCamera::doCapture() {
  RgbdFrame frame;
  frame.intrinsics = K_;
  frame.T_W_C = T_W_C_;
  if (!dump_) {
    captureFromDevice(frame);
    return frame;
  }
  const RawDump::Frame raw = dump_->frame(next_dump_frame_++, little_endian_);
  frame.depth = dumpDepthToMetres(raw.depth.samples);
  frame.rgb.assign(raw.rgb.samples.begin(), raw.rgb.samples.end());
  frame.stamp = raw.stamp;
  return frame;
}

}  // namespace aom::depth_camera
