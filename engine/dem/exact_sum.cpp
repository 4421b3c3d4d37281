// SPDX-License-Identifier: MIT
#include "dem/exact_sum.hpp"

#include <algorithm>

namespace phistar::engine::dem {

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
