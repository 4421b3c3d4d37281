// SPDX-License-Identifier: MIT
#include "dem/exact_sum.hpp"

namespace phistar::engine::dem {

void add_fixed(const double* x, std::size_t n, FixedWords& sum) {
  std::uint64_t high = 0, mid = 0, low = 0;
  std::uint64_t bad = 0;
  // Integer sums are associative, so the vector loop may add in any order; each term's parts are those of
  // to_fixed (out-of-range terms are replaced by 0 for the conversion and reported after the loop).
#pragma omp simd reduction(+ : high, mid, low, bad)
  for (std::size_t k = 0; k < n; ++k) {
    const double a = std::abs(x[k]);
    const bool ok = a < kFixedLimit;
    bad += ok ? 0 : 1;
    const FixedParts v = fixed_parts(ok ? x[k] : 0.0);
    high += static_cast<std::uint64_t>(v.high);
    mid += static_cast<std::uint64_t>(v.low >> 32);  // low = 2³² (low >> 32) + (low & (2³² − 1)) exactly
    low += static_cast<std::uint64_t>(v.low & 0xffffffff);
  }
  if (bad) [[unlikely]]
    for (std::size_t k = 0; k < n; ++k)
      if (!(std::abs(x[k]) < kFixedLimit)) fixed_point_overflow(x[k]);
  sum.high += high, sum.mid += mid, sum.low += low;
}

}  // namespace phistar::engine::dem
