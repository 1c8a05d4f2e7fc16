// The test programs' main: GoogleTest's, except that a run in which no
// selected test passed but none failed (every one skipped, as a suite whose
// tests all need ../shared/data, or none run, as a suite of disabled tests)
// exits 77, which ctest reports as skipped (SKIP_RETURN_CODE), not passed.
#include <gtest/gtest.h>

namespace {
constexpr int kAllSkipped = 77;
}

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  const int status = RUN_ALL_TESTS();
  const ::testing::UnitTest& run = *::testing::UnitTest::GetInstance();
  if (GTEST_FLAG_GET(list_tests)) return status;  // test discovery
  if (status == 0 && run.successful_test_count() == 0) return kAllSkipped;
  return status;
}
