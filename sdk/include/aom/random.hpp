#pragma once
// splitmix64 (Steele, Lea and Flood, "Fast splittable pseudorandom number
// generators", OOPSLA 2014): the seeded stream the host and the plugins use
// where a draw must be the same on every platform and cost next to nothing.
#include <cstddef>
#include <cstdint>

namespace aom {

/// splitmix64's output function: a 64-bit value mixed so that nearby inputs
/// (seeds 1, 2, 3; a hash xor a seed) give unrelated outputs.
constexpr std::uint64_t splitMix64Mix(std::uint64_t z) {
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
  return z ^ (z >> 31);
}

/// The stream: the state advances by the golden-ratio increment, each output is its mix.
struct SplitMix64 {
  std::uint64_t state = 0;

  std::uint64_t next() { return splitMix64Mix(state += 0x9e3779b97f4a7c15ull); }
  /// In [0, n), n > 0 (modulo: the bias is below n / 2^64).
  std::size_t below(std::size_t n) { return std::size_t(next() % n); }
  /// Uniform in [0, 1), 53 bits.
  double uniform() { return double(next() >> 11) * 0x1.0p-53; }
};

}  // namespace aom
