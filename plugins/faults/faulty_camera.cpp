// faulty_camera: another camera of the config, with seeded faults: frames
// that never arrive, depth with holes, a stale frame, a colour/exposure shift.
// The frame it returns is all the pipeline learns; the faults go to the run
// folder's faults.jsonl for evaluation.
#include <algorithm>
#include <cmath>
#include <numeric>

#include <aom/camera.hpp>

#include "fault_support.hpp"

namespace aom::faults {
namespace {

enum CameraFault : std::uint64_t { kDrop = 1, kHoles, kStale, kExposure };

class FaultyCamera final : public Camera {
 public:
  static constexpr const char* kSummary =
      "fault injection: another camera whose frames drop, lose depth, repeat or shift colour at seeded rates";
  static ParamSchema parameters() {
    ParamSchema s;
    s.instance("camera", "camera", "", "the camera that takes the frames").required();
    s.integer("seed", 0, "", "seed of the faults (0: the instance's seed, from the run's)").atLeast(0);
    s.real("drop_rate", 0.0, "", "share of captures that deliver no frame (the capture fails as a driver's timeout does)")
        .range(0.0, 1.0);
    s.real("depth_hole_rate", 0.0, "", "share of frames that lose depth_hole_fraction of their valid depth").range(0.0, 1.0);
    s.real("depth_hole_fraction", 0.3, "", "share of a holed frame's valid depth pixels set to no return").range(0.0, 1.0);
    s.real("stale_rate", 0.0, "", "share of captures that return the previous frame again (a stale buffer)")
        .range(0.0, 1.0);
    s.real("exposure_rate", 0.0, "", "share of frames whose colour is scaled by an exposure gain and a tint")
        .range(0.0, 1.0);
    s.reals("exposure_gain", {0.6, 1.5}, "", "lowest and highest exposure gain, drawn uniformly").range(0.05, 10.0).elements(2);
    s.real("colour_tint", 0.15, "", "each channel is further scaled by U(1 - t, 1 + t)").range(0.0, 0.9);
    return s;
  }

 protected:
  void onConfigure(const Params& params, Context& context) override {
    inner_ = &context.instance<Camera>(params.text("camera"));
    seed_ = params.integer("seed") > 0 ? std::uint64_t(params.integer("seed")) : context.seed();
    drop_ = params.real("drop_rate");
    holes_ = params.real("depth_hole_rate");
    hole_fraction_ = params.real("depth_hole_fraction");
    stale_ = params.real("stale_rate");
    exposure_ = params.real("exposure_rate");
    gain_ = params.reals("exposure_gain");
    tint_ = params.real("colour_tint");
    if (gain_[0] > gain_[1])
      throw ConfigError("exposure_gain", "[" + number(gain_[0]) + ", " + number(gain_[1]) +
                                             "]: the lowest gain must not exceed the highest; swap them");
    log_.open(context, "faulty_camera");
  }

  RgbdFrame doCapture() override {
    const std::uint64_t call = ++calls_;
    if (draw(seed_, call, kDrop) < drop_) {
      log_.write(call, "dropped_frame");
      throw DeviceError("no frame arrived within the driver's timeout");
    }
    if (have_last_ && draw(seed_, call, kStale) < stale_) {
      log_.write(call, "stale_frame", "\"repeats_stamp\":" + number(last_.stamp));
      return last_;
    }
    RgbdFrame frame = inner_->capture();
    if (draw(seed_, call, kHoles) < holes_) {
      const std::size_t removed = punchHoles(frame, call);
      log_.write(call, "depth_holes", "\"removed_pixels\":" + std::to_string(removed));
    }
    if (draw(seed_, call, kExposure) < exposure_) {
      const double gain = gain_[0] + (gain_[1] - gain_[0]) * draw(seed_, call, kExposure, 1);
      double tint[3];
      for (int c = 0; c < 3; ++c) tint[c] = 1.0 + tint_ * (2.0 * draw(seed_, call, kExposure, 2 + c) - 1.0);
      for (std::size_t i = 0; i < frame.rgb.size(); ++i)
        frame.rgb[i] = std::uint8_t(std::clamp(std::lround(frame.rgb[i] * gain * tint[i % 3]), 0L, 255L));
      log_.write(call, "exposure_shift", "\"gain\":" + number(gain) + ",\"tint\":[" + number(tint[0]) + "," +
                                             number(tint[1]) + "," + number(tint[2]) + "]");
    }
    last_ = frame;
    have_last_ = true;
    return frame;
  }
  Intrinsics doIntrinsics() const override { return inner_->intrinsics(); }

  // The call counter makes the draws after a resume the original's; the last
  // frame (for a stale one) is not kept: the first capture after a resume is never stale.
  void onSaveState(StateWriter& out) const override { out.put(calls_); }
  void onRestoreState(StateReader& in) override { in.get(calls_); }

 private:
  /// Sets exactly round(fraction x valid) of the valid depth pixels, chosen at random, to NaN.
  std::size_t punchHoles(RgbdFrame& frame, std::uint64_t call) const {
    std::vector<std::size_t> valid;
    for (std::size_t i = 0; i < frame.depth.size(); ++i)
      if (std::isfinite(frame.depth[i])) valid.push_back(i);
    const std::size_t count = std::size_t(std::llround(hole_fraction_ * double(valid.size())));
    Stream random(splitmix64(seed_ ^ (call * 0x100000001b3ULL)));
    for (std::size_t k = 0; k < count; ++k) {  // partial Fisher-Yates
      const std::size_t j = k + std::size_t(random.uniform() * double(valid.size() - k));
      std::swap(valid[k], valid[std::min(j, valid.size() - 1)]);
      frame.depth[valid[k]] = std::numeric_limits<float>::quiet_NaN();
    }
    return count;
  }

  Camera* inner_ = nullptr;
  std::uint64_t seed_ = 0, calls_ = 0;
  double drop_ = 0, holes_ = 0, hole_fraction_ = 0.3, stale_ = 0, exposure_ = 0, tint_ = 0.15;
  std::vector<double> gain_;
  RgbdFrame last_;
  bool have_last_ = false;
  FaultLog log_;
};

}  // namespace
AOM_PLUGIN(camera, FaultyCamera, "faulty_camera")
}  // namespace aom::faults
