// The test programs' main: GoogleTest's, except that a run in which every
// selected test skipped (a suite whose tests all need ../shared/data, say)
// exits 77, which ctest reports as skipped (SKIP_RETURN_CODE), not passed.
#include <gtest/gtest.h>

namespace {
constexpr int kAllSkipped = 77;
}

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  const int status = RUN_ALL_TESTS();
  const ::testing::UnitTest& run = *::testing::UnitTest::GetInstance();
  if (status == 0 && run.successful_test_count() == 0 && run.skipped_test_count() > 0) return kAllSkipped;
  return status;
}
