// The manual arm: its words (answers, instructions in table-frame mm), the
// motion a person makes for a support change (exact geometry), the plugin
// answered from a file and from a FIFO, handing confirmed actions to a robot,
// and a short `aom run` driven by scripted answers.
#include <sys/stat.h>

#include <fcntl.h>
#include <unistd.h>

#include <fstream>
#include <thread>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <aom/arm.hpp>
#include <aom/camera.hpp>

#include "manual_arm.hpp"
#include "plugin_host.hpp"
#include "test_support.hpp"

namespace aom::test {
namespace {
namespace fs = std::filesystem;
using manual::Answer;

TEST(ManualArmWords, AnswersAreOkSkipOrFailedWithAReason) {
  EXPECT_EQ(manual::parseAnswer("ok").kind, Answer::Kind::Ok);
  EXPECT_EQ(manual::parseAnswer("  Done\r").kind, Answer::Kind::Ok);
  EXPECT_EQ(manual::parseAnswer("yes").kind, Answer::Kind::Ok);
  EXPECT_EQ(manual::parseAnswer("skip").kind, Answer::Kind::Skip);
  EXPECT_EQ(manual::parseAnswer("NO").kind, Answer::Kind::Skip);
  const Answer failed = manual::parseAnswer("failed  the box slid away \r");
  EXPECT_EQ(failed.kind, Answer::Kind::Failed);
  EXPECT_EQ(failed.reason, "the box slid away");
  EXPECT_EQ(manual::parseAnswer("   ").kind, Answer::Kind::Empty);
  EXPECT_EQ(manual::parseAnswer("maybe").kind, Answer::Kind::Unknown);
}

TEST(ManualArmWords, APushIsDescribedInTableFrameMillimetres) {
  PushAction push;
  push.contact_W = {-0.064, 0.0105, 0.06};
  push.direction_W = {0.0, 1.0, 0.0};
  push.distance = 0.02;
  EXPECT_EQ(manual::pushInstruction(push),
            "push: put the pusher against the object at (-64.0, 10.5, 60.0) mm (table frame), then push along "
            "(0.000, 1.000, 0.000) (heading 90.0 deg from +x towards +y) by 20.0 mm, level with the table");
}

TEST(ManualArmWords, ASupportChangeNamesTheFacesToGraspAndToPutDown) {
  SupportChangeAction action;
  action.task = {ObbSide::NegX, ObbSide::PosY};
  action.obb.extents = {0.128, 0.257, 0.119};
  action.obb.T_W_B.translation() = Eigen::Vector3d(0.01, 0.02, 0.0595);
  EXPECT_EQ(manual::supportChangeInstruction(action),
            "support change -X+Y: the object's box is centred at (10.0, 20.0, 59.5) mm, 128 x 257 x 119 mm, yaw 0.0 "
            "deg; grasp it from its -X side (the face centred at (-54.0, 20.0, 59.5) mm, facing (-1.000, 0.000, 0.000), "
            "green in the picture), turn it over so that its +Y side (centred at (10.0, 148.5, 59.5) mm, now facing "
            "(0.000, 1.000, 0.000), red in the picture) faces the table, and put it down where it stood");
}

/// The box's corners after `motion`.
std::vector<Eigen::Vector3d> cornersAfter(const Obb& obb, const Pose3& motion) {
  std::vector<Eigen::Vector3d> corners;
  for (int i = 0; i < 8; ++i) {
    const Eigen::Vector3d p_B((i & 1 ? 0.5 : -0.5) * obb.extents.x(), (i & 2 ? 0.5 : -0.5) * obb.extents.y(),
                              (i & 4 ? 0.5 : -0.5) * obb.extents.z());
    corners.push_back(motion * (obb.T_W_B * p_B));
  }
  return corners;
}

TEST(ManualArmMotion, ASupportChangeTurnsTheAskedSideDownAndPutsTheBoxOnTheTable) {
  Obb obb;
  obb.extents = {0.128, 0.257, 0.119};
  obb.T_W_B = Pose3(Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()));
  obb.T_W_B.translation() = Eigen::Vector3d(0.01, -0.02, 0.0595);
  for (const SupportTask task : {SupportTask{ObbSide::PosX, ObbSide::PosY}, SupportTask{ObbSide::PosZ, ObbSide::PosZ},
                                 SupportTask{ObbSide::PosY, ObbSide::NegX}, SupportTask{ObbSide::NegY, ObbSide::NegZ}}) {
    const Pose3 motion = manual::intendedSupportChange({task, obb});
    ASSERT_TRUE(isRigid(motion, 1e-12)) << task.name();
    const Eigen::Vector3d down = motion.linear() * obb.T_W_B.linear() * sideNormal(task.support);
    EXPECT_LT((down - Eigen::Vector3d(0, 0, -1)).norm(), 1e-12) << task.name();
    double lowest = 1e9;
    for (const auto& corner : cornersAfter(obb, motion)) lowest = std::min(lowest, corner.z());
    EXPECT_NEAR(lowest, 0.0, 1e-12) << task.name() << ": the box rests on the table";
    const Eigen::Vector3d centre = motion * obb.T_W_B.translation();
    EXPECT_NEAR(centre.x(), 0.01, 1e-12) << task.name();
    EXPECT_NEAR(centre.y(), -0.02, 1e-12) << task.name();
  }
  // The side it stands on stays down: no motion at all.
  EXPECT_TRUE(manual::intendedSupportChange({{ObbSide::NegY, ObbSide::NegZ}, obb}).isApprox(Pose3::Identity(), 1e-12));
  // +Z+Z: half a turn about the narrower horizontal axis across the approach (x, 128 mm).
  const Pose3 flip = manual::intendedSupportChange({{ObbSide::PosZ, ObbSide::PosZ}, obb});
  EXPECT_NEAR(Eigen::AngleAxisd(flip.linear()).angle(), M_PI, 1e-12);
  EXPECT_NEAR(std::abs(Eigen::AngleAxisd(flip.linear()).axis().dot(obb.T_W_B.linear().col(0))), 1.0, 1e-9);
}

std::string fixtureScene() {
  return "camera: {plugin: fixture_camera, world: scene}\n"
         "scene: {plugin: fixture_world, box_extents: [0.128, 0.257, 0.119]}\n";
}

PushAction pushAt(double y) {
  PushAction push;
  push.contact_W = {-0.064, y, 0.06};
  push.direction_W = Eigen::Vector3d::UnitX();
  push.distance = 0.03;
  return push;
}

/// Pixels that differ between two images of the same size.
int changedNear(const cv::Mat& a, const cv::Mat& b, cv::Point at, int radius) {
  int changed = 0;
  for (int v = std::max(0, at.y - radius); v <= std::min(a.rows - 1, at.y + radius); ++v)
    for (int u = std::max(0, at.x - radius); u <= std::min(a.cols - 1, at.x + radius); ++u)
      changed += a.at<cv::Vec3b>(v, u) != b.at<cv::Vec3b>(v, u);
  return changed;
}

cv::Point pixelOf(const RgbdFrame& frame, const Eigen::Vector3d& p_W) {
  const Eigen::Vector2d uv = frame.intrinsics.project(frame.T_W_C.inverse() * p_W);
  return {int(std::lround(uv.x())), int(std::lround(uv.y()))};
}

TEST(ManualArm, FollowsScriptedAnswersDrawsEachActionAndStopsWhenTheAnswersEnd) {
  TempFolder folder("manual_answers");
  const fs::path answers = folder.path() / "answers.txt";
  std::ofstream(answers) << "ok\n\nmaybe\nskip\nfailed it slipped\n";
  PluginHost host(fixtureScene() + "arm: {plugin: manual, camera: camera, answers: '" + answers.string() + "'}\n");
  Arm& arm = host.get<Arm>();
  EXPECT_EQ(arm.motionCost(), nullptr);
  const ActionResult done = arm.push(pushAt(0.0));
  EXPECT_TRUE(done.success);
  EXPECT_EQ(done.message, "done by hand (confirmed by the operator)");
  EXPECT_TRUE(done.intended_motion_W.isApprox(Pose3::Identity()));
  const ActionResult skipped = arm.push(pushAt(0.01));  // an empty line and "maybe" are asked again
  EXPECT_FALSE(skipped.success);
  EXPECT_EQ(skipped.message, "skipped by the operator: not carried out");
  const ActionResult failed = arm.push(pushAt(0.02));
  EXPECT_FALSE(failed.success);
  EXPECT_EQ(failed.message, "failed (operator): it slipped");
  EXPECT_NE(errorOf([&] { arm.push(pushAt(0.03)); })
                .find("manual arm: the answers on '" + answers.string() + "' ended before action 3 was answered"),
            std::string::npos);

  // The picture of action 0: the frame with the contact and the push arrow drawn where they project.
  const fs::path manual = fs::path(host.runDirectory()) / "manual";
  const cv::Mat picture = cv::imread((manual / "action_000_push.png").string());
  ASSERT_FALSE(picture.empty());
  const RgbdFrame frame = host.get<Camera>().capture();
  cv::Mat raw(frame.intrinsics.height, frame.intrinsics.width, CV_8UC3, const_cast<std::uint8_t*>(frame.rgb.data()));
  cv::cvtColor(raw, raw, cv::COLOR_RGB2BGR);
  ASSERT_EQ(picture.size(), raw.size());
  const PushAction push = pushAt(0.0);
  EXPECT_GT(changedNear(picture, raw, pixelOf(frame, push.contact_W), 6), 5);
  EXPECT_GT(changedNear(picture, raw, pixelOf(frame, push.contact_W + push.direction_W * push.distance), 3), 2);
  EXPECT_EQ(changedNear(picture, raw, {5, 5}, 4), 0) << "only the action is drawn";
  EXPECT_TRUE(fs::exists(manual / "action_002_push.png"));
  // What the person was told and answered.
  const std::string told = readFile(manual / "instructions.txt");
  EXPECT_NE(told.find("action 0, push: put the pusher against the object at (-64.0, 0.0, 60.0) mm (table frame)"),
            std::string::npos)
      << told;
  EXPECT_NE(told.find("answer: skip\n"), std::string::npos);
  EXPECT_NE(told.find("answer: failed it slipped\n"), std::string::npos);
}

TEST(ManualArm, ASupportChangePictureShowsTheFaceToGraspAndTheFaceToPutDown) {
  TempFolder folder("manual_change");
  const fs::path answers = folder.path() / "answers.txt";
  std::ofstream(answers) << "done\n";
  PluginHost host(fixtureScene() + "arm: {plugin: manual, camera: camera, answers: '" + answers.string() + "'}\n");
  SupportChangeAction action;
  action.task = {ObbSide::NegX, ObbSide::PosZ};  // -X faces the camera; +Z is the top
  action.obb.extents = {0.128, 0.257, 0.119};
  action.obb.T_W_B.translation() = Eigen::Vector3d(0, 0, 0.0595);
  const ActionResult result = host.get<Arm>().changeSupport(action);
  EXPECT_TRUE(result.success);
  EXPECT_TRUE(result.intended_motion_W.isApprox(manual::intendedSupportChange(action), 1e-12));
  const cv::Mat picture =
      cv::imread((fs::path(host.runDirectory()) / "manual" / "action_000_support_change_-X+Z.png").string());
  ASSERT_FALSE(picture.empty());
  const RgbdFrame frame = host.get<Camera>().capture();
  const auto rgbAt = [&](cv::Point p) {
    const std::size_t i = 3 * (std::size_t(p.y) * frame.intrinsics.width + p.x);
    return cv::Vec3i(frame.rgb[i + 2], frame.rgb[i + 1], frame.rgb[i]);  // as BGR
  };
  const cv::Point on_grasp = pixelOf(frame, {-0.064, 0.05, 0.03}), on_top = pixelOf(frame, {0.0, 0.05, 0.119});
  const cv::Vec3i grasp = picture.at<cv::Vec3b>(on_grasp), grasp_before = rgbAt(on_grasp);
  const cv::Vec3i down = picture.at<cv::Vec3b>(on_top), down_before = rgbAt(on_top);
  EXPECT_GT(grasp[1], grasp_before[1] + 25) << "green over the face to grasp: " << grasp_before << " -> " << grasp;
  EXPECT_LT(grasp[2], grasp_before[2] - 60);
  EXPECT_GT(down[2], down_before[2] + 40) << "red over the face to put down: " << down_before << " -> " << down;
  EXPECT_LT(down[1], down_before[1] - 40);
}

TEST(ManualArm, ReadsAnswersFromAFifoAsThePersonWritesThem) {
  TempFolder folder("manual_fifo");
  const fs::path fifo = folder.path() / "answers";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  PluginHost host(fixtureScene() + "arm: {plugin: manual, camera: '', answers: '" + fifo.string() + "', timeout_s: 5}\n");
  // A person answering twice, each time with `echo ANSWER > FIFO` (open, write, close).
  std::thread person([&] {
    for (const char* answer : {"ok\n", "failed no grip\n"}) {
      std::this_thread::sleep_for(std::chrono::milliseconds(150));
      const int fd = ::open(fifo.c_str(), O_WRONLY);
      ASSERT_GE(fd, 0);
      ASSERT_EQ(::write(fd, answer, std::strlen(answer)), ssize_t(std::strlen(answer)));
      ::close(fd);
    }
  });
  EXPECT_TRUE(host.get<Arm>().push(pushAt(0.0)).success);
  EXPECT_EQ(host.get<Arm>().push(pushAt(0.0)).message, "failed (operator): no grip");
  person.join();
  EXPECT_FALSE(fs::exists(fs::path(host.runDirectory()) / "manual" / "action_000_push.png")) << "no camera, no picture";
  // Nobody answers: after timeout_s the run stops with a device error.
  PluginHost waiting(fixtureScene() + "arm: {plugin: manual, camera: '', answers: '" + fifo.string() +
                     "', timeout_s: 0.3}\n");
  const auto start = std::chrono::steady_clock::now();
  EXPECT_NE(errorOf([&] { waiting.get<Arm>().push(pushAt(0.0)); }).find("no answer on '" + fifo.string() + "' within 0.3"),
            std::string::npos);
  EXPECT_GE(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), 0.29);
}

TEST(ManualArm, HandsConfirmedActionsToTheRobotAndKeepsRefusedOnesFromIt) {
  TempFolder folder("manual_robot");
  const fs::path answers = folder.path() / "answers.txt", outcomes = folder.path() / "outcomes.txt";
  std::ofstream(answers) << "ok\nskip\nok\n";
  std::ofstream(outcomes) << "ok\nfail no contact\n";
  PluginHost host(fixtureScene() + "arm: {plugin: manual, camera: camera, robot: robot, answers: '" + answers.string() +
                  "'}\nrobot: {plugin: fixture_arm, outcomes: '" + outcomes.string() + "'}\n");
  Arm& arm = host.get<Arm>();
  const ActionResult first = arm.push(pushAt(0.0));
  EXPECT_TRUE(first.success);
  EXPECT_EQ(first.message.rfind("confirmed by the operator; push at (", 0), 0u) << first.message;
  const ActionResult refused = arm.push(pushAt(0.0));  // skip: the robot is not asked
  EXPECT_EQ(refused.message, "skipped by the operator: not carried out");
  const ActionResult second = arm.push(pushAt(0.0));  // the robot's second outcome
  EXPECT_FALSE(second.success);
  EXPECT_NE(second.message.find("no contact"), std::string::npos) << second.message;
}

TEST(ManualArm, ConfigProblemsNameTheKeyAndTheFix) {
  EXPECT_NE(errorOf([&] { PluginHost(fixtureScene() + "arm: {plugin: manual, answers: /nonexistent/fifo}\n"); })
                .find("answers: '/nonexistent/fifo' does not exist; create the FIFO first (mkfifo /nonexistent/fifo)"),
            std::string::npos);
  EXPECT_NE(errorOf([&] { PluginHost(fixtureScene() + "arm: {plugin: manual, robot: arm}\n"); })
                .find("robot"),
            std::string::npos);
}

TEST(ManualArmRun, AShortRunIsDrivenByScriptedAnswers) {
  TempFolder folder("manual_run");
  const fs::path answers = folder.path() / "answers.txt", run = folder.path() / "run";
  {
    std::ofstream out(answers);
    out << "ok\nskip\nok\nfailed the box slid\n";
    for (int i = 0; i < 60; ++i) out << "ok\n";
  }
  const CommandResult result =
      runAom("run tests/hardware/configs/manual_short.yaml --set arm.answers=" + answers.string() + " --out " + run.string());
  ASSERT_EQ(result.exit_code, 0) << result.err;
  const std::string log = readFile(run / "aom.log");
  EXPECT_NE(log.find("push failed (skipped by the operator: not carried out)"), std::string::npos);
  EXPECT_NE(log.find("push failed (failed (operator): the box slid)"), std::string::npos);
  const std::string told = readFile(run / "manual" / "instructions.txt");
  int asked = 0;
  for (std::size_t at = told.find("action "); at != std::string::npos; at = told.find("\naction ", at + 1)) ++asked;
  int pictures = 0;
  for (const auto& entry : fs::directory_iterator(run / "manual")) pictures += entry.path().extension() == ".png";
  EXPECT_EQ(pictures, asked);
  EXPECT_GE(asked, 8);
  nlohmann::json metrics;
  std::ifstream(run / "metrics.json") >> metrics;
  // The pushes confirmed were carried out by the sim arm: the loop turned and registered.
  std::cout << asked << " actions asked, " << metrics["frames"] << " frames kept, median pose error "
            << metrics["frame_rotation_deg_median"] << " deg, stop: " << metrics["stop_reason"] << "\n";
  EXPECT_GE(metrics["frames"].get<int>(), 6);
  EXPECT_LT(metrics["frame_rotation_deg_median"].get<double>(), 1.0);
}

}  // namespace
}  // namespace aom::test
