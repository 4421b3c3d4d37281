// SPDX-License-Identifier: MIT
#include "dem/exact_sum.hpp"

#include <algorithm>

namespace phistar::engine::dem {

void add_fixed(const double* x, std::size_t n, FixedWords& sum) {
  std::uint64_t high = 0, mid = 0, low = 0;
  double largest = 0.0;
  // Integer sums are associative, so the vector loop may add in any order; each term's parts are those of
  // to_fixed. Magnitudes are clamped to kFixedLimit first (a NaN's too: the comparison is false), so that the
  // conversions stay defined; only a term out of range reaches the limit, and then the call throws.
#pragma omp simd reduction(+ : high, mid, low) reduction(max : largest)
  for (std::size_t k = 0; k < n; ++k) {
    const double a = std::abs(x[k]);
    const double m = a < kFixedLimit ? a : kFixedLimit;
    largest = largest > m ? largest : m;
    const FixedParts v = fixed_parts(std::copysign(m, x[k]));
    high += static_cast<std::uint64_t>(v.high);
    mid += static_cast<std::uint64_t>(v.low >> 32);  // low = 2³² (low >> 32) + (low & (2³² − 1)) exactly
    low += static_cast<std::uint64_t>(v.low & 0xffffffff);
  }
  if (largest >= kFixedLimit) [[unlikely]]
    for (std::size_t k = 0; k < n; ++k)
      if (!(std::abs(x[k]) < kFixedLimit)) fixed_point_overflow(x[k]);
  sum.high += high, sum.mid += mid, sum.low += low;
}

void add_scaled(const double* x, std::size_t n, int e, FixedPoint& sum, std::uint64_t& over) {
  const double scale = std::ldexp(1.0, e);
  const FixedPoint unit = scaled_unit(e);
  for (std::size_t k0 = 0; k0 < n; k0 += 128) {  // ≤ 128 terms of ≤ 2⁵⁵ per 64-bit block sum
    const std::size_t k1 = std::min(n, k0 + 128);
    std::int64_t block = 0, out = 0;
#pragma omp simd reduction(+ : block, out)
    for (std::size_t k = k0; k < k1; ++k) {
      const double t = scaled_term(x[k], scale);
      out += std::abs(t) >= kScaledLimit;
      block += static_cast<std::int64_t>(t);  // truncated
    }
    over += static_cast<std::uint64_t>(out);
    sum += static_cast<FixedPoint>(block) * unit;
  }
}

}  // namespace phistar::engine::dem
