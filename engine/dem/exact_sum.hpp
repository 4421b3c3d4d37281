// SPDX-License-Identifier: MIT
/// Exact, order-independent sums of doubles for the global quantities that feed back into the dynamics (stress,
/// affine stiffness, kinetic energy): each term is first rounded to a fixed quantum of 2⁻⁶⁴ (truncation of
/// x·2⁶⁴, exact scaling by a power of two, then one deterministic rounding) and then added as a 128-bit
/// integer. Integer addition is associative, so any split of the grains over ranks and any reduction tree gives
/// the same bits — the heart of decomposition-independent trajectories (DESIGN.md §4).
/// Range: |sum| < 2⁶³ ≈ 9.2e18; resolution 5.4e−20 (absolute). A term that is not finite or is out of range
/// throws instead of wrapping silently, so a NaN or an exploding overlap stops the run.
#pragma once

#include <cmath>
#include <stdexcept>
#include <string>

namespace phistar::engine::dem {

__extension__ typedef __int128 FixedPoint;  // GCC/Clang extension: 128-bit integer

inline constexpr double kFixedScale = 18446744073709551616.0;  // 2^64
inline constexpr double kFixedLimit = 9.2e18;                   // < 2^63: head-room for the 128-bit sum

inline FixedPoint to_fixed(double x) {
  if (!(std::abs(x) < kFixedLimit)) throw std::overflow_error("exact sum: term " + std::to_string(x) + " is not finite or too large");
  return static_cast<FixedPoint>(x * kFixedScale);
}

inline double from_fixed(FixedPoint v) { return static_cast<double>(v) / kFixedScale; }

}  // namespace phistar::engine::dem
