// core::Watchdog on its own: calls within their limit, unwatched kinds, and
// an overrun, which names the call and ends the process with status 3.
#include <chrono>
#include <iostream>
#include <thread>

#include <gtest/gtest.h>

#include "aom/core/watchdog.hpp"

namespace aom::core {
namespace {

const std::string kInstance = "arm", kPlugin = "sim_arm", kArm = "arm", kCamera = "camera";

TEST(Watchdog, CallsWithinTheirLimitAndUnwatchedKindsGoOn) {
  Watchdog watchdog;
  watchdog.setLimits({{"arm", 0.2}, {"camera", 0.0}});
  watchdog.arm([](const CallOverrun& overrun) { std::cerr << "unexpected: " << overrun.describe() << "\n"; });
  for (int i = 0; i < 100; ++i) {
    watchdog.started({&kInstance, &kPlugin, &kArm}, "push");
    watchdog.ended();
  }
  watchdog.started({&kInstance, &kPlugin, &kCamera}, "capture");  // 0 s: not watched
  std::this_thread::sleep_for(std::chrono::milliseconds(400));
  watchdog.ended();
  SUCCEED();
}

TEST(WatchdogDeathTest, AnOverrunCallIsNamedAndEndsTheProcessWithStatus3) {
  const auto overrun = [] {
    Watchdog watchdog;
    watchdog.setLimits({{"arm", 0.2}});
    watchdog.arm([](const CallOverrun& call) { std::cerr << call.describe() << (call.on_run_thread ? " [run]" : ""); });
    watchdog.started({&kInstance, &kPlugin, &kArm}, "push");
    std::this_thread::sleep_for(std::chrono::seconds(10));  // the call that does not return in time
    watchdog.ended();  // blocks for good once the watchdog has fired
  };
  EXPECT_EXIT(overrun(), ::testing::ExitedWithCode(Watchdog::kExitCode),
              "arm 'arm' \\(plugin sim_arm\\) call push did not return within 0.2 s "
              "\\(pipeline.plugin_timeout_s.arm\\) \\[run\\]");
}

}  // namespace
}  // namespace aom::core
