// SPDX-License-Identifier: MIT
/// Random numbers with the same stream on every platform: std::mt19937_64 bits turned into doubles
/// by our own code (the standard distributions are implementation-defined). Every stream is seeded
/// from the job seed and a stream tag (e.g. the sample index), so runs are reproducible and samples
/// independent.
#pragma once

#include <cmath>
#include <cstdint>
#include <numbers>
#include <random>

namespace phistar::engine {

class Rng {
 public:
  Rng(std::uint64_t seed, std::uint64_t stream)
      : gen_(mix(seed) ^ mix(stream + 0x9e3779b97f4a7c15ULL)) {}

  /// Uniform in [0, 1) with 53 random bits.
  double uniform() { return static_cast<double>(gen_() >> 11) * 0x1.0p-53; }

  /// Standard normal deviate (Box–Muller, both values used).
  double normal() {
    if (has_spare_) {
      has_spare_ = false;
      return spare_;
    }
    const double u1 = 1.0 - uniform();  // (0, 1]
    const double u2 = uniform();
    const double r = std::sqrt(-2.0 * std::log(u1));
    spare_ = r * std::sin(2.0 * std::numbers::pi * u2);
    has_spare_ = true;
    return r * std::cos(2.0 * std::numbers::pi * u2);
  }

 private:
  static std::uint64_t mix(std::uint64_t z) {  // splitmix64 finaliser: decorrelates nearby seeds
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
  }
  std::mt19937_64 gen_;
  double spare_ = 0.0;
  bool has_spare_ = false;
};

}  // namespace phistar::engine
