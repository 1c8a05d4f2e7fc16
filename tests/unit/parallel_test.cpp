// parallelFor: every index exactly once, results independent of the split,
// and a failure in any chunk reaches the caller.
#include <aom/parallel.hpp>

#include <atomic>
#include <cmath>
#include <numeric>
#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>

namespace aom {
namespace {

TEST(ParallelFor, VisitsEveryIndexExactlyOnce) {
  for (const std::size_t count : {0u, 1u, 7u, 255u, 256u, 257u, 10000u}) {
    std::vector<std::atomic<int>> visits(count);
    parallelFor(count, [&](std::size_t i) { ++visits[i]; }, 1);
    for (std::size_t i = 0; i < count; ++i) ASSERT_EQ(visits[i].load(), 1) << "index " << i << " of " << count;
  }
}

TEST(ParallelFor, GivesTheSequentialResultWhateverTheChunkSize) {
  std::vector<double> sequential(5000), split(5000);
  const auto work = [](std::size_t i) { return std::sqrt(double(i)) * 1e-3 + double(i % 7); };
  for (std::size_t i = 0; i < sequential.size(); ++i) sequential[i] = work(i);
  for (const std::size_t min_per_thread : {1u, 100u, 100000u}) {
    parallelFor(split.size(), [&](std::size_t i) { split[i] = work(i); }, min_per_thread);
    EXPECT_EQ(split, sequential) << "min_per_thread " << min_per_thread;
  }
}

TEST(ParallelFor, RethrowsAFailureAfterEveryChunkHasFinished) {
  std::atomic<std::size_t> done{0};
  EXPECT_THROW(parallelFor(
                   1000,
                   [&](std::size_t i) {
                     if (i == 999) throw std::runtime_error("index 999 failed");
                     ++done;
                   },
                   1),
               std::runtime_error);
  EXPECT_EQ(done.load(), 999u) << "the other chunks ran to their end";
}

}  // namespace
}  // namespace aom
