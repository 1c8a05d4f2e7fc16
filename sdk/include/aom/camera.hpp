#pragma once
// Kind "camera": captures registered RGB-D frames with intrinsics and the
// camera's pose in the table frame.
#include "kind_checks.hpp"
#include "plugin.hpp"
#include "types.hpp"

namespace aom {

class Camera : public Plugin {
 public:
  static constexpr const char* kKind = "camera";
  const char* kind() const final { return kKind; }

  /// One frame; sizes and pose are checked, the frame index is assigned here.
  RgbdFrame capture() {
    RgbdFrame frame = timed("capture", [&] { return doCapture(); });
    detail::checkFrame(frame, context(), /*produced=*/true);
    frame.index = frames_captured_++;
    return frame;
  }
  Intrinsics intrinsics() const { return doIntrinsics(); }

 protected:
  virtual RgbdFrame doCapture() = 0;
  virtual Intrinsics doIntrinsics() const = 0;

 private:
  void saveKindState(StateWriter& out) const final { out.put(frames_captured_); }
  void restoreKindState(StateReader& in) final { in.get(frames_captured_); }

  std::uint64_t frames_captured_ = 0;
};

namespace kinds { using camera = Camera; }

}  // namespace aom
