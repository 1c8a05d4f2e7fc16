#pragma once
// Recordings of runs in the TUM RGB-D layout (Sturm et al. 2012), written by
// `aom run --record` and read back by the replay plugins:
//
//   rgb/NNNNNN.png      8-bit RGB, one per capture (NNNNNN = the camera's frame number)
//   depth/NNNNNN.png    16-bit depth, value / 5000 = metres, 0 = no return
//   rgb.txt, depth.txt  "timestamp file" per capture, TUM headers
//   associations.txt    "t_rgb rgb/N.png t_depth depth/N.png" per capture
//   camera.yaml         intrinsics and the camera's pose in the table frame (T_W_C)
//   actions.jsonl       one JSON object per arm action: parameters, result, times
//   motion_estimates.jsonl  the arm's reachability and path cost of every candidate
//                       support change, per loop (what the planner weighed)
//   groundtruth.txt     simulation only: the object's pose T_W_O at every capture (TUM format)
//   object_mesh.ply     simulation only: the true mesh in the object frame O
//
// Timestamps are the frames' own (seconds since the start of the run), made
// strictly increasing (+1 µs when two captures share one) so that TUM tools
// associate them. Every reader error names the file, the line and the rule.
//
// Linked by the host (the recorder) and by the replay plugins; std, Eigen,
// OpenCV (PNG), yaml-cpp and nlohmann::json inside the .cpp only.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <aom/types.hpp>

namespace aom::recording {

constexpr double kDepthFactor = 5000.0;  ///< TUM: stored value = metres x 5000
constexpr const char* kCameraFile = "camera.yaml";
constexpr const char* kActionsFile = "actions.jsonl";
constexpr const char* kTruthFile = "groundtruth.txt";
constexpr const char* kMeshFile = "object_mesh.ply";
constexpr const char* kMotionFile = "motion_estimates.jsonl";

// ------------------------------------------------------------ camera.yaml

/// A fixed camera: its pose in the table frame and, optionally, its
/// intrinsics. `aom run --record` writes one per recording, `aom calibrate`
/// one per calibration; camera plugins read the pose from it (`pose_file`).
struct CameraFile {
  std::optional<Intrinsics> intrinsics;  ///< all of width, height, fx, fy, cx, cy, or none
  Pose3 T_W_C = Pose3::Identity();
  double depth_factor = kDepthFactor;  ///< recordings only
  std::string source;                  ///< who wrote it, for people
};
void writeCameraFile(const std::string& path, const CameraFile& camera);
/// Throws Error "FILE:LINE: key: problem; fix" (missing T_W_C, not rigid, partial intrinsics, ...).
CameraFile readCameraFile(const std::string& path);

// ------------------------------------------------------------ depth and colour images

/// Metres to TUM values, round(depth x factor); NaN, <= 0 and values above
/// 65535 become 0 (no return). `out_of_range` (optional) counts finite positive
/// depths that had to be dropped (too far for 16 bits, or below half a step).
std::vector<std::uint16_t> encodeDepth(const std::vector<float>& depth_m, double factor,
                                       std::size_t* out_of_range = nullptr);
/// TUM values to metres; 0 becomes NaN.
std::vector<float> decodeDepth(const std::vector<std::uint16_t>& values, double factor);

void writeRgbPng(const std::string& path, const RgbdFrame& frame);
void writeDepthPng(const std::string& path, const RgbdFrame& frame, double factor, std::size_t* out_of_range = nullptr);
/// Throws Error naming the file when it is missing, not 8-bit colour, or not width x height.
std::vector<std::uint8_t> readRgbPng(const std::string& path, int width, int height);
/// Throws Error naming the file when it is missing, not 16-bit single-channel, or not width x height.
std::vector<float> readDepthPng(const std::string& path, int width, int height, double factor);

// ------------------------------------------------------------ TUM lists and trajectories

struct StampedFile {
  double stamp = 0.0;
  std::string file;  ///< relative to the recording folder
};
/// rgb.txt / depth.txt: "timestamp file" lines, '#' comments.
std::vector<StampedFile> readFileList(const std::string& path);

struct FramePair {
  StampedFile rgb, depth;
};
/// associations.txt: "t_rgb rgb_file t_depth depth_file" lines.
std::vector<FramePair> readAssociations(const std::string& path);
/// What TUM's associate.py does: each colour image with the depth image
/// nearest in time within `max_difference` seconds, each used once, in
/// colour order. For recordings that come without associations.txt.
std::vector<FramePair> associate(const std::vector<StampedFile>& rgb, const std::vector<StampedFile>& depth,
                                 double max_difference);

struct StampedPose {
  double stamp = 0.0;
  Pose3 pose = Pose3::Identity();
};
/// "timestamp tx ty tz qx qy qz qw" lines (TUM trajectory format).
std::vector<StampedPose> readTrajectory(const std::string& path);
std::string trajectoryLine(double stamp, const Pose3& pose);

// ------------------------------------------------------------ actions.jsonl

struct RecordedAction {
  enum class Type : std::uint8_t { Push, SupportChange };
  Type type = Type::Push;
  std::size_t index = 0;            ///< 0, 1, ... in the order the pipeline asked
  int loop = 0;                     ///< 0-based (written 1-based)
  int attempt = 0;                  ///< push: pushes before it in its loop; support change: try number
  std::uint64_t frames_before = 0;  ///< captures recorded before this action
  double stamp = 0.0;               ///< stamp of the last capture before it, seconds
  PushAction push;
  SupportChangeAction support_change;
  ActionResult result;
  double call_s = 0.0;  ///< wall time the arm took
};
const char* toString(RecordedAction::Type type);
/// actions.jsonl's "outcome": the result is what the arm itself sensed. Lines
/// without it (older recordings) have their truth-based failures ignored.
constexpr const char* kSensedOutcome = "sensed";
std::string toJsonLine(const RecordedAction& action);
/// Throws Error "FILE:LINE: problem" for a line that is not a complete action.
std::vector<RecordedAction> readActions(const std::string& path);

/// The arm's estimate of one candidate support change after one loop.
struct RecordedEstimate {
  int loop = 0;  ///< 0-based (written 1-based)
  SupportTask task;
  MotionEstimate estimate;
};
std::string toJsonLine(const RecordedEstimate& estimate);
std::vector<RecordedEstimate> readEstimates(const std::string& path);

// ------------------------------------------------------------ meshes

/// Binary little-endian PLY with float vertices and int faces.
void writeMeshPly(const std::string& path, const TriangleMesh& mesh);
/// Reads what writeMeshPly writes (and ASCII PLY of the same elements).
TriangleMesh readMeshPly(const std::string& path);

// ------------------------------------------------------------ writer and reader

/// Writes a recording into a folder (normally the run folder). A folder that
/// already holds one is appended to (a resumed run: the checkpoint has cut the
/// appended files back to where they were).
class Writer {
 public:
  /// `camera_source` goes into camera.yaml ("camera 'camera' (sim_kinect_v1)").
  Writer(std::string folder, std::string camera_source);
  /// Images, list lines, and camera.yaml with the first frame. A frame whose
  /// intrinsics or pose differ from camera.yaml's throws Error (recordings
  /// hold one fixed camera). `T_W_O`: the true object pose (simulation).
  void addFrame(const RgbdFrame& frame, const Pose3* T_W_O);
  /// Fills index, frames_before and stamp from what was recorded so far.
  void addAction(RecordedAction action);
  /// The arm's estimates of the candidates the planner weighed after a loop.
  void addEstimates(const std::vector<RecordedEstimate>& estimates);
  /// The true mesh (object frame) and its name, for groundtruth.txt's header.
  void writeObject(const std::string& name, const TriangleMesh& mesh_O);

  /// The files written by appending (a checkpoint cuts them back).
  static std::vector<std::string> appendedFiles();
  /// Counters a resumed run continues from.
  std::string saveState() const;
  void restoreState(const std::string& bytes);

  std::uint64_t frames() const { return frames_; }
  std::uint64_t depthsOutOfRange() const { return out_of_range_; }

 private:
  void append(const char* file, const std::string& line) const;
  std::string folder_;
  std::string camera_source_;
  std::uint64_t frames_ = 0;
  std::uint64_t actions_ = 0;
  double last_stamp_ = -1.0;
  std::uint64_t out_of_range_ = 0;
  bool camera_written_ = false;
  CameraFile camera_;
};

/// A recording opened for replay: the frames (paired through
/// associations.txt, else by time like associate.py), camera.yaml, the
/// actions and, when present, the ground truth. Images load on demand.
class Reader {
 public:
  /// `camera_file`: another camera.yaml (e.g. a later calibration); empty =
  /// the recording's own. Throws Error naming the file and what is wrong.
  explicit Reader(std::string folder, const std::string& camera_file = "");
  const std::string& folder() const { return folder_; }
  std::size_t frameCount() const { return pairs_.size(); }
  /// Frame i (0-based) with the recording's intrinsics, pose and stamp.
  RgbdFrame frame(std::size_t i) const;
  /// Throws Error naming the first image that is missing, not a PNG, cut
  /// short or of another size than camera.yaml's (reads a few bytes of each).
  void checkImages() const;
  const std::vector<RecordedAction>& actions() const { return actions_; }
  /// The recorded estimate of `task` after loop `loop`; nullptr when not recorded.
  const MotionEstimate* estimate(int loop, const SupportTask& task) const;
  bool hasEstimates() const { return !estimates_.empty(); }
  const CameraFile& camera() const { return camera_; }
  const Intrinsics& intrinsics() const { return *camera_.intrinsics; }

  bool hasTruth() const { return !truth_.empty(); }
  /// T_W_O at frame i; only when hasTruth().
  const Pose3& truth(std::size_t i) const { return truth_.at(i); }
  /// Empty when the recording has no object_mesh.ply.
  const std::optional<TriangleMesh>& objectMesh() const { return mesh_; }
  const std::string& objectName() const { return object_name_; }

 private:
  std::string path(const std::string& file) const;
  std::string folder_;
  CameraFile camera_;
  std::vector<FramePair> pairs_;
  std::vector<RecordedAction> actions_;
  std::vector<RecordedEstimate> estimates_;
  std::vector<Pose3> truth_;
  std::optional<TriangleMesh> mesh_;
  std::string object_name_;
};

}  // namespace aom::recording
