// openni2: RGB-D cameras through OpenNI2 (Kinect v1, Asus Xtion, Orbbec Astra
// and other PrimeSense-style devices), depth registered to colour by the device
// (IMAGE_REGISTRATION_DEPTH_TO_COLOR), intrinsics from the colour stream's fields
// of view unless given. `device` may also be an .oni recording (OpenNI2 plays it
// back as a device); raw_dump reads a fakenect-layout folder with depth in mm.
#include <OpenNI.h>

#include <memory>
#include <optional>

#include <aom/depth_camera/depth_camera.hpp>

namespace aom::openni2 {
namespace {

std::string openniError() {
  const char* text = openni::OpenNI::getExtendedError();
  return text != nullptr && *text != '\0' ? std::string(": ") + text : "";
}

/// One OpenNI2 device with its depth and colour streams.
class OpenNiDevice {
 public:
  OpenNiDevice(const std::string& uri, int width, int height, int fps) {
    if (openni::OpenNI::initialize() != openni::STATUS_OK)
      throw DeviceError("openni2: OpenNI2 could not start" + openniError());
    initialized_ = true;
    openni::Array<openni::DeviceInfo> list;
    openni::OpenNI::enumerateDevices(&list);
    std::string found;
    for (int i = 0; i < list.getSize(); ++i)
      found += std::string(i ? ", " : "") + list[i].getUri() + " (" + list[i].getVendor() + " " + list[i].getName() + ")";
    const bool is_file = uri.size() > 4 && uri.substr(uri.size() - 4) == ".oni";
    if (list.getSize() == 0 && !is_file) {
      shutdown();
      throw DeviceError("openni2: no OpenNI2 device found (OpenNI2 sees 0 devices). Connect a Kinect v1, Asus Xtion, "
                        "Orbbec Astra or another OpenNI2 camera, check `lsusb`, give this user access to it (udev rule, "
                        "or root), and check that OpenNI2 has its drivers (libPS1080.so in the OpenNI2/Drivers folder "
                        "next to libOpenNI2.so); an .oni recording can be given as device; without hardware, set raw_dump");
    }
    if (device_.open(uri.empty() ? openni::ANY_DEVICE : uri.c_str()) != openni::STATUS_OK) {
      const std::string why = openniError();
      shutdown();
      throw DeviceError("openni2: cannot open " + (uri.empty() ? std::string("the first device") : "'" + uri + "'") + why +
                        "; found: " + (found.empty() ? "none" : found));
    }
    name_ = device_.getDeviceInfo().getName();
    if (!device_.isFile()) {
      if (!device_.isImageRegistrationModeSupported(openni::IMAGE_REGISTRATION_DEPTH_TO_COLOR)) {
        close();
        throw DeviceError("openni2: " + name_ + " cannot register depth to colour; aom needs registered RGB-D frames");
      }
      device_.setImageRegistrationMode(openni::IMAGE_REGISTRATION_DEPTH_TO_COLOR);
      device_.setDepthColorSyncEnabled(true);
    }
    start(depth_, openni::SENSOR_DEPTH, width, height, fps, {openni::PIXEL_FORMAT_DEPTH_1_MM, openni::PIXEL_FORMAT_DEPTH_100_UM});
    start(colour_, openni::SENSOR_COLOR, width, height, fps, {openni::PIXEL_FORMAT_RGB888});
  }
  ~OpenNiDevice() { close(); }

  const std::string& name() const { return name_; }
  double horizontalFov() const { return colour_.getHorizontalFieldOfView(); }
  double verticalFov() const { return colour_.getVerticalFieldOfView(); }

  /// The next depth (in metres) and colour frame pair.
  void next(std::vector<float>& depth, std::vector<std::uint8_t>& rgb, int& width, int& height, double timeout_s) {
    openni::VideoFrameRef depth_frame, colour_frame;
    read(depth_, depth_frame, timeout_s);
    read(colour_, colour_frame, timeout_s);
    width = colour_frame.getWidth(), height = colour_frame.getHeight();
    if (depth_frame.getWidth() != width || depth_frame.getHeight() != height)
      throw DeviceError("openni2: depth " + std::to_string(depth_frame.getWidth()) + " x " +
                        std::to_string(depth_frame.getHeight()) + " and colour " + std::to_string(width) + " x " +
                        std::to_string(height) + " differ; the device did not register them");
    const double unit = depth_frame.getVideoMode().getPixelFormat() == openni::PIXEL_FORMAT_DEPTH_100_UM ? 1e-4 : 1e-3;
    const std::vector<std::uint16_t> values = depth_camera::packDepth(
        static_cast<const std::uint16_t*>(depth_frame.getData()), width, height, std::size_t(depth_frame.getStrideInBytes()));
    depth = depth_camera::depthUnitsToMetres(values.data(), values.size(), unit, 65535);
    rgb = depth_camera::packRgb(static_cast<const std::uint8_t*>(colour_frame.getData()), width, height,
                  std::size_t(colour_frame.getStrideInBytes()), false);
  }

 private:
  void start(openni::VideoStream& stream, openni::SensorType sensor, int width, int height, int fps,
             const std::vector<openni::PixelFormat>& formats) {
    const char* what = sensor == openni::SENSOR_DEPTH ? "depth" : "colour";
    if (stream.create(device_, sensor) != openni::STATUS_OK) {
      close();
      throw DeviceError(std::string("openni2: ") + name_ + " has no " + what + " stream" + openniError());
    }
    if (!device_.isFile()) {
      bool set = false;
      for (const openni::PixelFormat format : formats) {
        openni::VideoMode mode = stream.getVideoMode();
        mode.setResolution(width, height);
        mode.setFps(fps);
        mode.setPixelFormat(format);
        if (stream.setVideoMode(mode) == openni::STATUS_OK) {
          set = true;
          break;
        }
      }
      if (!set) {
        std::string modes;
        const auto& supported = stream.getSensorInfo().getSupportedVideoModes();
        for (int i = 0; i < supported.getSize(); ++i)
          modes += std::string(i ? ", " : "") + std::to_string(supported[i].getResolutionX()) + " x " +
                   std::to_string(supported[i].getResolutionY()) + " @ " + std::to_string(supported[i].getFps());
        close();
        throw DeviceError(std::string("openni2: ") + name_ + "'s " + what + " stream has no mode " +
                          std::to_string(width) + " x " + std::to_string(height) + " @ " + std::to_string(fps) +
                          " fps in the needed format; it offers " + modes);
      }
    }
    if (stream.start() != openni::STATUS_OK) {
      close();
      throw DeviceError(std::string("openni2: the ") + what + " stream of " + name_ + " would not start" + openniError());
    }
  }

  void read(openni::VideoStream& stream, openni::VideoFrameRef& frame, double timeout_s) {
    openni::VideoStream* streams[] = {&stream};
    int ready = -1;
    if (openni::OpenNI::waitForAnyStream(streams, 1, &ready, int(timeout_s * 1000)) != openni::STATUS_OK)
      throw DeviceError("openni2: no frame from " + name_ + " within " + std::to_string(timeout_s) +
                        " s; check the USB connection" + openniError());
    if (stream.readFrame(&frame) != openni::STATUS_OK || !frame.isValid())
      throw DeviceError("openni2: reading a frame from " + name_ + " failed" + openniError());
  }

  void close() {
    for (openni::VideoStream* stream : {&depth_, &colour_})
      if (stream->isValid()) stream->stop(), stream->destroy();
    if (device_.isValid()) device_.close();
    shutdown();
  }
  void shutdown() {
    if (initialized_) openni::OpenNI::shutdown();
    initialized_ = false;
  }

  bool initialized_ = false;
  openni::Device device_;
  openni::VideoStream depth_, colour_;
  std::string name_ = "the device";
};

class OpenNi2Camera final : public depth_camera::DepthCamera {
 public:
  static constexpr const char* kSummary = "OpenNI2 RGB-D camera (Kinect v1, Xtion, Astra, .oni files), depth registered to colour";

  static ParamSchema parameters() {
    ParamSchema s;
    s.text("device", "", "device URI (as `aom` lists when none matches), or an .oni recording; empty: the first device");
    s.integer("width", 640, "px", "image width").range(160, 1920);
    s.integer("height", 480, "px", "image height").range(120, 1080);
    s.integer("fps", 30, "1/s", "frame rate").range(1, 120);
    s.real("fx", 0.0, "px", "colour focal length x; 0: from the stream's horizontal field of view").range(0, 5000);
    s.real("fy", 0.0, "px", "colour focal length y; 0: from the vertical field of view").range(0, 5000);
    s.real("cx", 0.0, "px", "principal point x; 0 (with fx 0): the image centre").range(0, 4096);
    s.real("cy", 0.0, "px", "principal point y; 0 (with fy 0): the image centre").range(0, 4096);
    declareSharedParams(s, {"a folder in libfreenect's fakenect layout with depth in mm (d-*.pgm) and colour (r-*.ppm), "
                            "read instead of a device; needs fx, fy, cx, cy",
                            "16-bit PGM samples of raw_dump: little- or big-endian", "longest wait for a frame"});
    return s;
  }

 protected:
  Intrinsics onConfigureDevice(const Params& params, const depth_camera::RawDump::Frame* first_dump_frame) override {
    Intrinsics K;
    K.width = int(params.integer("width"));
    K.height = int(params.integer("height"));
    const double fx = params.real("fx"), fy = params.real("fy");
    if (first_dump_frame != nullptr) {
      K.width = first_dump_frame->depth.width, K.height = first_dump_frame->depth.height;
      if (fx <= 0 || fy <= 0) throw ConfigError("fx", "a raw dump has no fields of view: give fx, fy, cx and cy");
    } else {
      device_ = std::make_unique<OpenNiDevice>(params.text("device"), K.width, K.height, int(params.integer("fps")));
      K = depth_camera::intrinsicsFromFov(K.width, K.height, device_->horizontalFov(), device_->verticalFov());
    }
    if (fx > 0) K.fx = fx, K.cx = params.real("cx") > 0 ? params.real("cx") : (K.width - 1) / 2.0;
    if (fy > 0) K.fy = fy, K.cy = params.real("cy") > 0 ? params.real("cy") : (K.height - 1) / 2.0;
    log().info("openni2: " + (rawDump() ? "raw dump " + rawDump()->folder() : device_->name()) + ", " +
               std::to_string(K.width) + " x " + std::to_string(K.height) + ", fx " + std::to_string(K.fx) + ", fy " +
               std::to_string(K.fy));
    return K;
  }

  void captureFromDevice(RgbdFrame& frame) override {
    int width = 0, height = 0;
    device_->next(frame.depth, frame.rgb, width, height, timeoutSeconds());
    if (width != frame.intrinsics.width || height != frame.intrinsics.height)
      throw DeviceError("openni2: the device sent " + std::to_string(width) + " x " + std::to_string(height) +
                        " frames, not the " + std::to_string(frame.intrinsics.width) + " x " +
                        std::to_string(frame.intrinsics.height) + " asked for");
    frame.stamp = secondsSinceStart();
  }

  std::vector<float> dumpDepthToMetres(const std::vector<std::uint16_t>& samples) const override {
    return depth_camera::depthUnitsToMetres(samples.data(), samples.size(), 1e-3, 65535);
  }

 private:
  std::unique_ptr<OpenNiDevice> device_;
};

}  // namespace

AOM_PLUGIN(camera, OpenNi2Camera, "openni2")

}  // namespace aom::openni2
