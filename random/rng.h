#pragma once
// Seeded random numbers that are identical on every platform and standard library: the bit
// generator is std::mt19937_64 (fully specified by the standard) and the distributions are written
// here, because std::uniform_real_distribution and std::normal_distribution are not.

#include <cmath>
#include <cstdint>
#include <numbers>
#include <random>

namespace hbmpc::random {

class Rng {
 public:
  explicit Rng(uint64_t seed) : engine_(seed) {}

  // Uniform on [0, 1) with 53 random bits.
  double Uniform() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }

  // Uniform on [lo, hi).
  double Uniform(double lo, double hi) { return lo + (hi - lo) * Uniform(); }

  // Standard normal (Box–Muller; one draw per call, the second value is discarded so that a
  // draw never depends on how many were taken before by other callers).
  double Normal() {
    double u1 = Uniform();
    while (u1 <= 0.0) u1 = Uniform();
    const double u2 = Uniform();
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
  }

  uint64_t Bits() { return engine_(); }

 private:
  std::mt19937_64 engine_;
};

// Derives independent stream seeds (e.g. one per sampling candidate) from one user seed, so that
// results do not depend on the order in which threads draw (splitmix64 finaliser).
inline uint64_t DeriveSeed(uint64_t seed, uint64_t stream) {
  uint64_t z = seed + 0x9E3779B97F4A7C15ull * (stream + 1);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

}  // namespace hbmpc::random
