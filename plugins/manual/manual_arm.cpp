// manual: a person in the loop instead of a robot arm (or before one). For each
// action it captures the current frame, draws the action on it (push: contact
// point, direction and distance; support change: the box, the side to grasp
// from and the side to put down), writes the picture and the instruction (in
// table-frame millimetres) into RUN/manual/, prints the instruction and waits
// for the answer on standard input or on a file / FIFO:
//   ok | done | yes          the action was carried out (with `robot`: carry it out)
//   skip | no               not carried out (a robot's "unreachable": nothing moved)
//   failed [reason]         tried and failed (a robot's "no contact", "slipped": something may have moved)
// With `robot` set, the manual arm checks a plan before a robot runs it: the
// robot carries out each action the person confirms, and reports as usual.
#include <fcntl.h>
#include <poll.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <aom/arm.hpp>
#include <aom/camera.hpp>

#include "manual_arm.hpp"

namespace aom::manual {

namespace fs = std::filesystem;

namespace {

// ------------------------------------------------------------ pictures

struct Projector {
  const RgbdFrame& frame;
  /// Pixel of a table-frame point; false behind the camera.
  bool operator()(const Eigen::Vector3d& p_W, cv::Point2d& pixel) const {
    const Eigen::Vector3d p_C = frame.T_W_C.inverse() * p_W;
    if (p_C.z() <= 1e-3) return false;
    const Eigen::Vector2d uv = frame.intrinsics.project(p_C);
    pixel = {uv.x(), uv.y()};
    return true;
  }
};

cv::Mat imageOf(const RgbdFrame& frame) {
  const cv::Mat rgb(frame.intrinsics.height, frame.intrinsics.width, CV_8UC3, const_cast<std::uint8_t*>(frame.rgb.data()));
  cv::Mat bgr;
  cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
  return bgr;
}

void label(cv::Mat& image, const std::string& text, cv::Point at, const cv::Scalar& colour) {
  const double scale = std::max(0.35, image.cols / 1280.0);
  cv::putText(image, text, at, cv::FONT_HERSHEY_SIMPLEX, scale, cv::Scalar(0, 0, 0), 3, cv::LINE_AA);
  cv::putText(image, text, at, cv::FONT_HERSHEY_SIMPLEX, scale, colour, 1, cv::LINE_AA);
}

const cv::Scalar kContact(0, 255, 255), kArrow(0, 0, 255), kGrasp(0, 200, 0), kDown(0, 0, 255), kBox(255, 255, 255);

cv::Point rounded(const cv::Point2d& p) { return {int(std::lround(p.x)), int(std::lround(p.y))}; }

void drawPush(cv::Mat& image, const RgbdFrame& frame, const PushAction& push) {
  const Projector project{frame};
  cv::Point2d contact, end, start;
  const Eigen::Vector3d end_W = push.contact_W + push.direction_W * push.distance;
  const Eigen::Vector3d start_W = push.contact_W - push.direction_W * 0.05;
  const int thickness = std::max(1, image.cols / 320);
  if (project(start_W, start) && project(push.contact_W, contact))
    cv::line(image, rounded(start), rounded(contact), kContact, thickness, cv::LINE_AA);
  if (project(push.contact_W, contact)) cv::circle(image, rounded(contact), 3 * thickness + 2, kContact, thickness, cv::LINE_AA);
  if (project(push.contact_W, contact) && project(end_W, end))
    cv::arrowedLine(image, rounded(contact), rounded(end), kArrow, 2 * thickness, cv::LINE_AA, 0, 0.3);
  // The label at the start of the approach, clear of the arrow.
  if (project(start_W, start)) {
    char text[64];
    std::snprintf(text, sizeof text, "push %.0f mm", push.distance * 1e3);
    const cv::Point at = rounded(start) + cv::Point(start.x < contact.x ? -image.cols / 6 : 6, start.y < contact.y ? -6 : 16);
    label(image, text, at, kContact);
  }
}

std::vector<Eigen::Vector3d> faceCorners(const Obb& obb, ObbSide side) {
  const int axis = static_cast<int>(side) / 2, u = (axis + 1) % 3, v = (axis + 2) % 3;
  const double sign = static_cast<int>(side) % 2 == 0 ? 1.0 : -1.0;
  std::vector<Eigen::Vector3d> corners;
  for (const auto& [a, b] : {std::pair{-1, -1}, {1, -1}, {1, 1}, {-1, 1}}) {
    Eigen::Vector3d p_B = Eigen::Vector3d::Zero();
    p_B[axis] = sign * obb.extents[axis] / 2;
    p_B[u] = a * obb.extents[u] / 2;
    p_B[v] = b * obb.extents[v] / 2;
    corners.push_back(obb.T_W_B * p_B);
  }
  return corners;
}

void fillFace(cv::Mat& image, const RgbdFrame& frame, const Obb& obb, ObbSide side, const cv::Scalar& colour) {
  const Projector project{frame};
  std::vector<cv::Point> polygon;
  for (const auto& corner : faceCorners(obb, side)) {
    cv::Point2d pixel;
    if (!project(corner, pixel)) return;
    polygon.push_back(rounded(pixel));
  }
  cv::Mat overlay = image.clone();
  cv::fillConvexPoly(overlay, polygon, colour, cv::LINE_AA);
  cv::addWeighted(overlay, 0.45, image, 0.55, 0.0, image);
  cv::polylines(image, polygon, true, colour, std::max(1, image.cols / 320), cv::LINE_AA);
}

void drawSupportChange(cv::Mat& image, const RgbdFrame& frame, const SupportChangeAction& action) {
  const Projector project{frame};
  const Obb& obb = action.obb;
  fillFace(image, frame, obb, action.task.support, kDown);
  fillFace(image, frame, obb, action.task.approach, kGrasp);
  for (int side = 0; side < 6; ++side) {
    const auto corners = faceCorners(obb, static_cast<ObbSide>(side));
    for (int i = 0; i < 4; ++i) {
      cv::Point2d a, b;
      if (project(corners[i], a) && project(corners[(i + 1) % 4], b))
        cv::line(image, rounded(a), rounded(b), kBox, 1, cv::LINE_AA);
    }
  }
  const auto centreOf = [&](ObbSide side) {
    const int axis = static_cast<int>(side) / 2;
    return Eigen::Vector3d(obb.T_W_B * (sideNormal(side) * obb.extents[axis] / 2));
  };
  const Eigen::Vector3d grasp = centreOf(action.task.approach);
  const Eigen::Vector3d from = grasp + obb.T_W_B.linear() * sideNormal(action.task.approach) * 0.08;
  cv::Point2d a, b;
  if (project(from, a) && project(grasp, b)) {
    cv::arrowedLine(image, rounded(a), rounded(b), kGrasp, 2, cv::LINE_AA, 0, 0.25);
    label(image, std::string("grasp ") + toString(action.task.approach), rounded(a) + cv::Point(4, -4), kGrasp);
  }
  if (project(centreOf(action.task.support), a))
    label(image, std::string("put down ") + toString(action.task.support), rounded(a) + cv::Point(4, 14), kDown);
}

// ------------------------------------------------------------ answers

/// Lines from standard input, a file or a FIFO, with an optional timeout.
class AnswerSource {
 public:
  AnswerSource() = default;
  AnswerSource(const AnswerSource&) = delete;
  AnswerSource& operator=(const AnswerSource&) = delete;
  ~AnswerSource() {
    if (fd_ > 0) ::close(fd_);
  }
  void open(const std::string& path) {
    name_ = path.empty() ? "standard input" : "'" + path + "'";
    if (path.empty()) {
      fd_ = 0;
      return;
    }
    struct stat info {};
    if (::stat(path.c_str(), &info) != 0)
      throw DeviceError("manual arm: the answers file " + name_ + " does not exist (" + std::strerror(errno) + ")");
    // A FIFO is opened for reading and writing so that a writer closing it is not an end of file:
    // the person's next `echo ok > FIFO` is read like the first.
    fd_ = ::open(path.c_str(), S_ISFIFO(info.st_mode) ? O_RDWR : O_RDONLY);
    if (fd_ < 0) throw DeviceError("manual arm: cannot open " + name_ + ": " + std::strerror(errno));
  }
  const std::string& name() const { return name_; }
  /// The next line; nullopt at the end of the input. Throws DeviceError after `timeout_s` (> 0) without one.
  std::optional<std::string> line(double timeout_s) {
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
    for (;;) {
      if (const auto end = buffer_.find('\n'); end != std::string::npos) {
        std::string text = buffer_.substr(0, end);
        buffer_.erase(0, end + 1);
        return text;
      }
      if (eof_) {
        if (buffer_.empty()) return std::nullopt;
        std::string text;
        text.swap(buffer_);
        return text;
      }
      int wait_ms = -1;
      if (timeout_s > 0) {
        const double left = std::chrono::duration<double>(deadline - std::chrono::steady_clock::now()).count();
        if (left <= 0) throw DeviceError("manual arm: no answer on " + name_ + " within " + std::to_string(timeout_s) + " s");
        wait_ms = int(std::ceil(left * 1e3));
      }
      pollfd p{fd_, POLLIN, 0};
      const int ready = ::poll(&p, 1, wait_ms);
      if (ready < 0 && errno == EINTR) continue;
      if (ready < 0) throw DeviceError("manual arm: waiting for " + name_ + " failed: " + std::strerror(errno));
      if (ready == 0) continue;  // the deadline check above reports it
      char chunk[512];
      const ssize_t n = ::read(fd_, chunk, sizeof chunk);
      if (n < 0 && (errno == EINTR || errno == EAGAIN)) continue;
      if (n < 0) throw DeviceError("manual arm: reading " + name_ + " failed: " + std::strerror(errno));
      if (n == 0) eof_ = true;
      buffer_.append(chunk, std::size_t(std::max<ssize_t>(n, 0)));
    }
  }
  bool opened() const { return fd_ >= 0; }
  /// A person typing (a terminal), not a file or FIFO fed by a script.
  bool interactive() const { return fd_ >= 0 && ::isatty(fd_) == 1; }

 private:
  int fd_ = -1;
  std::string name_;
  std::string buffer_;
  bool eof_ = false;
};

class ManualArm final : public Arm {
 public:
  static constexpr const char* kSummary =
      "a person carries out (or confirms for a robot) each action, from a picture and table-frame millimetres";

  static ParamSchema parameters() {
    ParamSchema s;
    s.instance("camera", "camera", "camera", "camera whose current frame the pictures show (empty: no pictures)");
    s.instance("robot", "arm", "", "arm that carries out each action the person confirms (empty: the person does it)");
    s.path("answers", "", "file or FIFO (mkfifo) the answers are read from, one per line; empty: standard input");
    s.real("timeout_s", 0.0, "s", "longest wait for an answer; 0 = no limit. None in time stops the run").range(0, 1e6);
    return s;
  }

 protected:
  void onConfigure(const Params& params, Context& context) override {
    if (!params.text("camera").empty()) camera_ = &context.instance<Camera>(params.text("camera"));
    if (!params.text("robot").empty()) {
      if (params.text("robot") == context.instanceId())
        throw ConfigError("robot", "the manual arm cannot hand its actions to itself; name another arm instance");
      robot_ = &context.instance<Arm>(params.text("robot"));
    }
    answers_path_ = params.text("answers");
    if (!answers_path_.empty() && !fs::exists(answers_path_))
      throw ConfigError("answers", "'" + answers_path_ + "' does not exist; create the FIFO first (mkfifo " +
                                       answers_path_ + ") or leave answers empty to answer on standard input");
    timeout_s_ = params.real("timeout_s");
    folder_ = (fs::path(context.runDirectory()) / "manual").string();
  }

  const MotionCostModel* doMotionCost() const override { return robot_ != nullptr ? robot_->motionCost() : nullptr; }
  void onSaveState(StateWriter& out) const override { out.put(actions_); }
  void onRestoreState(StateReader& in) override { in.get(actions_); }

  ActionResult doPush(const PushAction& action) override {
    const std::string instruction = pushInstruction(action);
    return ask("push", instruction, [&](cv::Mat& image, const RgbdFrame& frame) { drawPush(image, frame, action); },
               [&] { return robot_->push(action); }, Pose3::Identity());
  }

  ActionResult doChangeSupport(const SupportChangeAction& action) override {
    const std::string instruction = supportChangeInstruction(action);
    return ask("support_change_" + action.task.name(), instruction,
               [&](cv::Mat& image, const RgbdFrame& frame) { drawSupportChange(image, frame, action); },
               [&] { return robot_->changeSupport(action); }, intendedSupportChange(action));
  }

 private:
  template <class Draw, class Execute>
  ActionResult ask(const std::string& kind, const std::string& instruction, Draw draw, Execute execute,
                   const Pose3& intended) {
    const auto start = std::chrono::steady_clock::now();
    const std::uint64_t number = actions_++;
    char stem[64];
    std::snprintf(stem, sizeof stem, "action_%03llu_", static_cast<unsigned long long>(number));
    fs::create_directories(folder_);
    std::string picture;
    if (camera_ != nullptr) {
      const RgbdFrame frame = camera_->capture();
      cv::Mat image = imageOf(frame);
      draw(image, frame);
      picture = (fs::path(folder_) / (stem + kind + ".png")).string();
      if (!cv::imwrite(picture, image)) throw DeviceError("manual arm: cannot write the picture '" + picture + "'");
    }
    const std::string text = "action " + std::to_string(number) + ", " + instruction +
                             (picture.empty() ? "" : "; picture: " + picture) +
                             (robot_ != nullptr ? " -- answer ok to let the robot do it" : " -- do it, then answer");
    std::ofstream(fs::path(folder_) / "instructions.txt", std::ios::app) << text << "\n";
    log().info(text);
    if (!answers_.opened()) answers_.open(answers_path_);
    Answer answer;
    for (;;) {
      std::cout << "[" << id() << "] action " << number << ": ok (done) / skip (not done) / failed [reason]? "
                << std::flush;
      const std::optional<std::string> line = answers_.line(timeout_s_);
      if (!line)
        throw DeviceError("manual arm: the answers on " + answers_.name() + " ended before action " +
                          std::to_string(number) + " was answered; the run stops here (answer ok, skip or failed)");
      if (!answers_.interactive()) std::cout << *line << std::endl;  // the answer after its prompt, as typed
      answer = parseAnswer(*line);
      if (answer.kind == Answer::Kind::Empty) continue;
      if (answer.kind != Answer::Kind::Unknown) break;
      log().warn("'" + *line + "' is not an answer; answer ok (done), skip (not done) or failed [reason]");
    }
    std::ofstream(fs::path(folder_) / "instructions.txt", std::ios::app)
        << "answer: " << (answer.kind == Answer::Kind::Ok ? "ok" : answer.kind == Answer::Kind::Skip ? "skip" : "failed")
        << (answer.reason.empty() ? "" : " " + answer.reason) << "\n";
    const double waited = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    ActionResult result;
    if (answer.kind == Answer::Kind::Ok) {
      if (robot_ != nullptr) {
        result = execute();
        result.message = "confirmed by the operator; " + result.message;
        return result;
      }
      result = {true, "done by hand (confirmed by the operator)", waited, intended};
    } else if (answer.kind == Answer::Kind::Skip) {
      result = {false, "skipped by the operator: not carried out" + (answer.reason.empty() ? "" : " (" + answer.reason + ")"),
                waited, Pose3::Identity()};
    } else {
      result = {false, "failed (operator): " + (answer.reason.empty() ? std::string("no reason given") : answer.reason),
                waited, Pose3::Identity()};
    }
    log().info("action " + std::to_string(number) + ": " + result.message);
    return result;
  }

  Camera* camera_ = nullptr;
  Arm* robot_ = nullptr;
  std::string answers_path_;
  double timeout_s_ = 0.0;
  std::string folder_;
  AnswerSource answers_;
  std::uint64_t actions_ = 0;
};

}  // namespace

AOM_PLUGIN(arm, ManualArm, "manual")

}  // namespace aom::manual
