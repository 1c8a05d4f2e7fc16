#pragma once
// parallelFor: the one way the framework and the plugins spread independent per-index work
// over the machine's cores. Results stay deterministic as long as `body(i)`
// only writes to the i-th slot of its outputs: the split never changes what
// is computed, only who computes it.
#include <algorithm>
#include <cstddef>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

namespace aom {

/// Calls body(i) for every i in [0, count), in contiguous chunks on up to
/// std::thread::hardware_concurrency() threads (the caller's among them), or
/// up to `max_threads` when that is not 0. Work smaller than `min_per_thread`
/// indices a thread stays on the caller's thread.
/// The first exception a chunk throws is rethrown here once all have finished.
template <class Body>
void parallelFor(std::size_t count, Body&& body, std::size_t min_per_thread = 256, std::size_t max_threads = 0) {
  std::size_t cores = std::max(1u, std::thread::hardware_concurrency());
  if (max_threads > 0) cores = std::min(cores, max_threads);
  const std::size_t threads = std::min(cores, std::max<std::size_t>(1, count / std::max<std::size_t>(1, min_per_thread)));
  std::exception_ptr failure;
  std::mutex failure_mutex;
  const auto run = [&](std::size_t begin, std::size_t end) {
    try {
      for (std::size_t i = begin; i < end; ++i) body(i);
    } catch (...) {
      const std::lock_guard<std::mutex> lock(failure_mutex);
      if (!failure) failure = std::current_exception();
    }
  };
  std::vector<std::thread> workers;
  const std::size_t chunk = (count + threads - 1) / std::max<std::size_t>(1, threads);
  for (std::size_t t = 1; t < threads; ++t)
    workers.emplace_back(run, std::min(count, t * chunk), std::min(count, (t + 1) * chunk));
  run(0, std::min(count, chunk));
  for (std::thread& worker : workers) worker.join();
  if (failure) std::rethrow_exception(failure);
}

}  // namespace aom
