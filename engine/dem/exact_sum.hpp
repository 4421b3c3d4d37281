// SPDX-License-Identifier: MIT
/// Exact, order-independent sums of doubles for the global quantities: the ones that feed back into
/// the dynamics (stress, affine stiffness and viscosity, kinetic stress) by add_scaled's steps
/// below, the check's and the statistics' by to_fixed: each term is first rounded to a fixed
/// quantum of 2⁻⁶³ (its integer part and its fraction truncated at 2⁻⁶³, both exact operations but
/// the one truncation) and then added as a 128-bit integer. Integer addition is associative, so any
/// split of the grains over ranks and any reduction tree gives the same bits — the heart of
/// decomposition-independent trajectories (ARCHITECTURE.md). to_fixed's range: |term|, |sum| < 2⁶³
/// ≈ 9.2e18; resolution 1.1e−19 (absolute); two hardware conversions per term (the compiler's
/// generic double →
/// __int128 conversion is a library call). A term that is not finite or is out of range throws
/// instead of wrapping silently, so a NaN or an exploding overlap stops the run.
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>

namespace phistar::engine::dem {

// GCC/Clang extension: 128-bit integers. The sums are kept unsigned, so that their arithmetic is
// modulo 2¹²⁸ (signed overflow would be undefined behaviour): a two's-complement sum whose final
// value is in range is exact even where a partial sum or a block's product wrapped, and from_fixed
// reads the bits back as signed (a modular conversion since C++20).
__extension__ typedef unsigned __int128 FixedPoint;
__extension__ typedef __int128 SignedFixedPoint;

inline constexpr double kFixedScale = 18446744073709551616.0;  // 2^64: one unit of the integer part
inline constexpr double kFractionScale = 9223372036854775808.0;  // 2^63
inline constexpr double kFixedLimit = 9.2e18;                    // < 2^63

[[noreturn, gnu::noinline, gnu::cold]] inline void fixed_point_overflow(double x) {
  throw std::overflow_error("exact sum: term " + std::to_string(x) + " is not finite or too large");
}

/// The two parts of an in-range x: to_fixed(x) = 2⁶⁴ high + 2 low.
struct FixedParts {
  std::int64_t high, low;
};
inline FixedParts fixed_parts(double x) {
  const auto high =
      static_cast<std::int64_t>(x);  // truncation (one instruction; std::trunc is a libm call)
  return {high, static_cast<std::int64_t>((x - static_cast<double>(high)) *
                                          kFractionScale)};  // exact difference
}

inline FixedPoint to_fixed(double x) {
  if (!(std::abs(x) < kFixedLimit)) [[unlikely]]
    fixed_point_overflow(x);
  const FixedParts v = fixed_parts(x);
  return static_cast<FixedPoint>(v.high) * (static_cast<FixedPoint>(1) << 64) +
         static_cast<FixedPoint>(v.low) * 2;
}

inline double from_fixed(FixedPoint v) {
  return static_cast<double>(static_cast<SignedFixedPoint>(v)) / kFixedScale;
}

/// A coarser exact sum for columns whose scale is known beforehand (the per-pair terms of the DEM
/// kernel): each term is truncated to the quantum 2⁻ᵉ (one conversion to a 64-bit integer instead
/// of two), the integers are added, and the block's sum enters a FixedPoint (quantum 2⁻⁶⁴) exactly,
/// as e ≤ 64. The result is still an integer function of the terms alone, independent of order and
/// of how the terms are split over blocks or ranks. A term must be below 2⁵⁵ quanta (kScaledBits),
/// so that up to 128 terms cannot overflow the 64-bit block sum; larger ones (or NaN) are clamped
/// to that limit and counted in `over` (the caller then recomputes with a coarser quantum).
inline constexpr int kScaledBits = 55;
inline constexpr int kScaledMinExponent = -7;  // 2^(55 + 7) = 2^62: the range of to_fixed
inline constexpr int kScaledMaxExponent = 64;
inline constexpr double kScaledLimit = static_cast<double>(std::int64_t{1} << kScaledBits);
void add_scaled(const double* x, std::size_t n, int e, FixedPoint& sum, std::uint64_t& over);

/// add_scaled's two steps. scaled_term: x · scale (scale = 2ᵉ, so the product is exact) clamped to
/// ±kScaledLimit with its sign — a NaN clamps too (the comparison is false); the block sum adds its
/// truncation to int64, and a term with |scaled_term| ≥ kScaledLimit is out of range. scaled_unit:
/// one unit of such a block sum in quanta of 2⁻⁶⁴. (The DEM force kernel sums its columns in its
/// own loop with the same truncation of the terms in range — the same integers — but adds 0 for a
/// term out of range and counts its pair: such sums are discarded anyway.)
[[gnu::always_inline]] inline double scaled_term(double x, double scale) {
  const double y = x * scale, a = std::abs(y);
  return std::copysign(a < kScaledLimit ? a : kScaledLimit, y);
}
inline FixedPoint scaled_unit(int e) {
  return static_cast<FixedPoint>(1) << (kScaledMaxExponent - e);
}

}  // namespace phistar::engine::dem
