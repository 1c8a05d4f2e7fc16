// replay_camera, replay_arm and replay_world on a synthetic recording whose
// script is known (synthetic_recording.hpp): which frame and which recorded
// result each call returns, in strict and follow mode, and the errors.
#include <gtest/gtest.h>

#include <aom/arm.hpp>
#include <aom/camera.hpp>
#include <aom/world.hpp>

#include "aom/core/ground_truth_access.hpp"
#include "plugin_host.hpp"
#include "synthetic_recording.hpp"
#include "test_support.hpp"

namespace aom::test {
namespace {
namespace fs = std::filesystem;

/// The recorded frame a replayed one is: pixel 0's red is the frame number.
int which(const RgbdFrame& frame) { return frame.rgb[0]; }

PushAction somePush() {
  PushAction push;
  push.contact_W = {-0.064, 0.0, 0.06};
  return push;
}

SupportChangeAction change(ObbSide approach, ObbSide support) {
  SupportChangeAction action;
  action.task = {approach, support};
  action.obb.extents = {0.128, 0.257, 0.119};
  return action;
}

class Replay : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    folder_ = new TempFolder("replay_plugins");
    writeSyntheticRecording(folder_->path());
  }
  static void TearDownTestSuite() {
    delete folder_;
    folder_ = nullptr;
  }
  static std::string config(const std::string& mode, const std::string& extra = "") {
    return "camera: {plugin: replay_camera, recording: '" + folder_->path().string() + "', mode: " + mode + extra +
           "}\narm: {plugin: replay_arm, camera: camera}\nworld: {plugin: replay_world, camera: camera}\n";
  }
  static TempFolder* folder_;
};
TempFolder* Replay::folder_ = nullptr;

TEST_F(Replay, StrictModeReplaysTheRecordingOneForOneAndStopsAtTheFirstDifference) {
  PluginHost host(config("strict"));
  Camera& camera = host.get<Camera>();
  Arm& arm = host.get<Arm>();
  EXPECT_EQ(camera.intrinsics().width, 64);
  RgbdFrame f = camera.capture();
  EXPECT_EQ(which(f), 0);
  EXPECT_EQ(f.index, 0u);
  EXPECT_DOUBLE_EQ(f.stamp, 1.5);
  ActionResult r = arm.push(somePush());
  EXPECT_TRUE(r.success);
  EXPECT_EQ(r.message, "pushed [replayed action #0]");
  EXPECT_DOUBLE_EQ(r.duration_s, 1.25);
  EXPECT_EQ(which(camera.capture()), 1);
  EXPECT_TRUE(arm.push(somePush()).success);
  EXPECT_EQ(which(camera.capture()), 2);
  // The recording captured once more before its support change: asking for it now is a difference.
  EXPECT_NE(errorOf([&] { arm.changeSupport(change(ObbSide::PosX, ObbSide::PosZ)); })
                .find("before action #2 (support change +X+Z after loop 1, try 1, failed) the recording made 2 captures "
                      "since the previous action, the pipeline 1"),
            std::string::npos);
  // So is a push where the recording's loop has ended.
  EXPECT_NE(errorOf([&] { arm.push(somePush()); })
                .find("the pipeline asks for a push after frame 2 of " + folder_->path().string() +
                      ", but the recording's next action #2 (support change +X+Z after loop 1, try 1, failed) is a "
                      "support change"),
            std::string::npos);
  EXPECT_EQ(which(camera.capture()), 3);
  EXPECT_NE(errorOf([&] { arm.changeSupport(change(ObbSide::PosY, ObbSide::PosZ)); })
                .find("support change +Y+Z after frame 3 of"),
            std::string::npos);
  r = arm.changeSupport(change(ObbSide::PosX, ObbSide::PosZ));
  EXPECT_FALSE(r.success);
  EXPECT_EQ(r.message, "unreachable: test [replayed action #2]");
  r = arm.changeSupport(change(ObbSide::PosY, ObbSide::PosZ));
  EXPECT_TRUE(r.success);
  EXPECT_NEAR(Eigen::AngleAxisd(r.intended_motion_W.linear()).angle(), M_PI / 2, 1e-9);
  EXPECT_EQ(which(camera.capture()), 4);
  EXPECT_TRUE(arm.push(somePush()).success);
  EXPECT_EQ(which(camera.capture()), 5);
  EXPECT_NE(errorOf([&] { camera.capture(); })
                .find("the pipeline asks for a capture the recording does not hold: the recording made 1 captures after "
                      "its last action #4 (push 1 of loop 2, succeeded), and all were returned (mode strict)"),
            std::string::npos);
  EXPECT_NE(errorOf([&] { arm.push(somePush()); }).find("the recording holds no more actions (its last was #4"),
            std::string::npos);
}

TEST_F(Replay, StrictModeRefusesASupportChangeWhereTheRecordingPushesOn) {
  PluginHost host(config("strict"));
  host.get<Camera>().capture();
  const std::string error = errorOf([&] { host.get<Arm>().changeSupport(change(ObbSide::PosY, ObbSide::PosZ)); });
  EXPECT_NE(error.find("replay (mode strict): the pipeline asks for support change +Y+Z after frame 0 of " +
                       folder_->path().string() + ", but the recording pushes on: its next action is #0 (push 1 of loop 1"),
            std::string::npos)
      << error;
}

TEST_F(Replay, FollowModeShowsTheSameSceneAgainRatherThanStepPastAnAction) {
  PluginHost host(config("follow"));
  Camera& camera = host.get<Camera>();
  EXPECT_EQ(which(camera.capture()), 0);
  const RgbdFrame again = camera.capture();  // the segmenter asked for another capture
  EXPECT_EQ(which(again), 0);
  EXPECT_EQ(again.index, 1u);
  host.get<Arm>().push(somePush());
  EXPECT_EQ(which(camera.capture()), 1);
}

TEST_F(Replay, FollowModeDeclinesAPushTheRecordedLoopDoesNotHold) {
  PluginHost host(config("follow"));
  Camera& camera = host.get<Camera>();
  Arm& arm = host.get<Arm>();
  camera.capture(), arm.push(somePush()), camera.capture(), arm.push(somePush());
  EXPECT_EQ(which(camera.capture()), 2);
  EXPECT_EQ(which(camera.capture()), 3);
  const ActionResult declined = arm.push(somePush());
  EXPECT_FALSE(declined.success);
  EXPECT_EQ(declined.message,
            "replay: not carried out: the recording's next action #2 (support change +X+Z after loop 1, try 1, failed) "
            "is a support change: its loop 1 holds no more pushes; the object stays where it is");
  EXPECT_TRUE(declined.intended_motion_W.isApprox(Pose3::Identity()));
  EXPECT_EQ(which(camera.capture()), 3);  // nothing moved
}

TEST_F(Replay, FollowModeSkipsTheRecordedPushesToTheSupportChangeAskedFor) {
  PluginHost host(config("follow"));
  Camera& camera = host.get<Camera>();
  camera.capture();
  // The variant ends loop 1 after one frame and asks for +Y+Z: pushes #0, #1, their frames and
  // the failed try #2 are skipped.
  const ActionResult r = host.get<Arm>().changeSupport(change(ObbSide::PosY, ObbSide::PosZ));
  EXPECT_TRUE(r.success);
  EXPECT_EQ(r.message, "support changed: +Y+Z [replayed action #3]");
  EXPECT_EQ(which(camera.capture()), 4);
}

TEST_F(Replay, FollowModeReplaysTheRecordedTryWhenAnotherTaskIsAsked) {
  PluginHost host(config("follow"));
  Camera& camera = host.get<Camera>();
  Arm& arm = host.get<Arm>();
  camera.capture(), arm.push(somePush()), camera.capture(), arm.push(somePush()), camera.capture(), camera.capture();
  ActionResult r = arm.changeSupport(change(ObbSide::NegX, ObbSide::PosZ));
  EXPECT_FALSE(r.success);
  EXPECT_EQ(r.message, "unreachable: test (replayed the recorded +X+Z; the pipeline asked for -X+Z) [replayed action #2]");
  r = arm.changeSupport(change(ObbSide::NegX, ObbSide::PosZ));
  EXPECT_TRUE(r.success);
  EXPECT_EQ(which(camera.capture()), 4);
}

TEST_F(Replay, FollowModeReportsActionsBeyondTheRecordingAsFailedAndSaysWhere) {
  PluginHost host(config("follow"));
  Camera& camera = host.get<Camera>();
  Arm& arm = host.get<Arm>();
  camera.capture(), arm.push(somePush()), camera.capture(), arm.push(somePush()), camera.capture(), camera.capture();
  arm.changeSupport(change(ObbSide::PosY, ObbSide::PosZ));
  camera.capture(), arm.push(somePush());
  EXPECT_EQ(which(camera.capture()), 5);
  const ActionResult push = arm.push(somePush());
  EXPECT_FALSE(push.success);
  EXPECT_EQ(push.message,
            "replay: not carried out: the recording holds no more actions (its last was #4 (push 1 of loop 2, succeeded))");
  EXPECT_FALSE(arm.changeSupport(change(ObbSide::PosY, ObbSide::PosZ)).success);
  EXPECT_EQ(which(camera.capture()), 5);
}

TEST_F(Replay, TheWorldsGroundTruthIsTheRecordedPoseOfTheFrameLastReturned) {
  PluginHost host(config("follow"));
  const GroundTruth* truth = GroundTruthAccess::of(host.get<World>());
  ASSERT_NE(truth, nullptr);
  EXPECT_EQ(truth->objectName(), "synthetic_box");
  EXPECT_EQ(truth->objectMesh().faces.size(), 12u);
  Camera& camera = host.get<Camera>();
  Arm& arm = host.get<Arm>();
  for (int step = 0; step < 2; ++step) {
    const int n = which(camera.capture());
    EXPECT_LT((truth->objectPose().matrix() - syntheticObjectPose(n).matrix()).cwiseAbs().maxCoeff(), 1e-8) << n;
    arm.push(somePush());
  }
  camera.capture();
  EXPECT_LT((truth->objectPose().matrix() - syntheticObjectPose(2).matrix()).cwiseAbs().maxCoeff(), 1e-8);
}

TEST_F(Replay, TheArmReplaysTheRecordedReachabilityOfEachCandidate) {
  PluginHost host(config("follow"));
  const MotionCostModel* costs = host.get<Arm>().motionCost();
  ASSERT_NE(costs, nullptr);
  const MotionEstimate refused = costs->estimateSupportChange(change(ObbSide::PosX, ObbSide::PosZ));
  EXPECT_FALSE(refused.reachable);
  EXPECT_EQ(refused.reason, "unreachable: test");
  EXPECT_DOUBLE_EQ(costs->estimateSupportChange(change(ObbSide::PosY, ObbSide::PosZ)).path_cost, 2.5);
  EXPECT_EQ(costs->estimateSupportChange(change(ObbSide::NegY, ObbSide::PosZ)).reason,
            "not in the recording (loop 1): counted as reachable");
  EXPECT_TRUE(costs->estimatePush(somePush()).reachable);
}

TEST_F(Replay, ASavedPositionRestoresIntoAFreshInstance) {
  std::string camera_state, world_state;
  {
    PluginHost host(config("strict"));
    host.get<Camera>().capture(), host.get<Arm>().push(somePush()), host.get<Camera>().capture();
    camera_state = host.get<Camera>().saveState();
    world_state = host.get<World>().saveState();
  }
  PluginHost fresh(config("strict"));
  fresh.get<Camera>().restoreState(camera_state);
  fresh.get<World>().restoreState(world_state);
  EXPECT_TRUE(fresh.get<Arm>().push(somePush()).success);  // strict: the captures before #1 count as done
  const RgbdFrame next = fresh.get<Camera>().capture();
  EXPECT_EQ(which(next), 2);
  EXPECT_EQ(next.index, 2u);  // the camera's frame counter came back too
  std::string damaged = camera_state;
  damaged.resize(damaged.size() - 1);
  PluginHost other(config("strict"));
  EXPECT_NE(errorOf([&] { other.get<Camera>().restoreState(damaged); }).find("ends early"), std::string::npos);
}

TEST_F(Replay, APoseFileReplacesTheRecordedCameraPose) {
  TempFolder folder("pose_file");
  recording::CameraFile calibrated;
  calibrated.T_W_C = syntheticCameraPose();
  calibrated.T_W_C.translation().z() += 0.01;
  const std::string path = (folder.path() / "calibrated.yaml").string();
  recording::writeCameraFile(path, calibrated);
  PluginHost host(config("follow", ", pose_file: '" + path + "'"));
  const RgbdFrame frame = host.get<Camera>().capture();
  EXPECT_NEAR(frame.T_W_C.translation().z(), syntheticCameraPose().translation().z() + 0.01, 1e-12);
  EXPECT_EQ(frame.intrinsics.width, 64);  // the file has no intrinsics: the recording's stay
}

TEST_F(Replay, ConfigProblemsNameTheKeyAndTheFix) {
  TempFolder empty("replay_empty");
  EXPECT_NE(errorOf([&] { PluginHost("camera: {plugin: replay_camera, recording: '" + empty.path().string() + "'}\n"); })
                .find("recording: recording '" + empty.path().string() + "' has no camera.yaml"),
            std::string::npos);
  EXPECT_NE(errorOf([&] { PluginHost("camera: {plugin: replay_camera}\n"); }).find("camera.recording"), std::string::npos);
  EXPECT_NE(errorOf([&] {
              PluginHost("camera: {plugin: fixture_camera}\narm: {plugin: replay_arm, camera: camera}\n");
            }).find("'camera' is not a replay_camera; point camera at the replay_camera instance"),
            std::string::npos);
  EXPECT_NE(errorOf([&] { PluginHost(config("follow", ", pose_file: '" + empty.path().string() + "/none.yaml'")); })
                .find("pose_file: camera file"),
            std::string::npos);
}

}  // namespace
}  // namespace aom::test
