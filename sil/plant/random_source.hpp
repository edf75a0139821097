// A seeded, portable source of uniform and Gaussian numbers for the plant's noise, wind
// and fault draws. The standard library's distributions are implementation-defined, so
// the same seed could give another flight on another toolchain (the emulated Cortex-M
// build among them); this one gives the same numbers everywhere.
//   uniform: xoshiro256** (Blackman and Vigna, 2018), seeded through splitmix64;
//   normal:  Box-Muller on two uniforms in (0, 1].
#pragma once

#include <cmath>
#include <cstdint>
#include <numbers>

namespace sil {

class RandomSource {
 public:
  explicit RandomSource(std::uint64_t seed = 1) { reseed(seed); }

  void reseed(std::uint64_t seed) {
    std::uint64_t x = seed;
    for (std::uint64_t& word : state_) word = splitmix64(x);
    has_spare_normal_ = false;
  }

  std::uint64_t next_u64() {
    const std::uint64_t result = rotl(state_[1] * 5U, 7) * 9U;
    const std::uint64_t t = state_[1] << 17U;
    state_[2] ^= state_[0];
    state_[3] ^= state_[1];
    state_[1] ^= state_[2];
    state_[0] ^= state_[3];
    state_[2] ^= t;
    state_[3] = rotl(state_[3], 45);
    return result;
  }

  /// Uniform in (0, 1]: 53 random bits, never 0 (Box-Muller takes its logarithm).
  double uniform_open_closed() { return (static_cast<double>(next_u64() >> 11U) + 1.0) * 0x1.0p-53; }

  /// Uniform in [lo, hi).
  double uniform(double lo, double hi) { return lo + (hi - lo) * (uniform_open_closed() - 0x1.0p-53); }

  /// Standard normal N(0, 1).
  double normal() {
    if (has_spare_normal_) {
      has_spare_normal_ = false;
      return spare_normal_;
    }
    const double radius = std::sqrt(-2.0 * std::log(uniform_open_closed()));
    const double angle = 2.0 * std::numbers::pi * uniform_open_closed();
    spare_normal_ = radius * std::sin(angle);
    has_spare_normal_ = true;
    return radius * std::cos(angle);
  }

 private:
  static std::uint64_t rotl(std::uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }
  static std::uint64_t splitmix64(std::uint64_t& x) {
    std::uint64_t z = (x += 0x9E3779B97F4A7C15ULL);
    z = (z ^ (z >> 30U)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27U)) * 0x94D049BB133111EBULL;
    return z ^ (z >> 31U);
  }

  std::uint64_t state_[4]{};
  double spare_normal_ = 0.0;
  bool has_spare_normal_ = false;
};

}  // namespace sil
