// SPDX-License-Identifier: MIT
/// Root finders of the event-driven stage, written so that no root is lost to cancellation.
/// Contact of two growing spheres: |r + v t| = σ0 + a t, i.e. A t² + 2B t + C = 0 with A = v² − a²,
/// B = r·v − σ0 a (the gap closes iff B < 0), C = r² − σ0² (overlap iff C ≤ 0). The first positive
/// root is C / (−B + √(B² − AC)), evaluated in the form that never subtracts nearly equal numbers.
#pragma once

#include <cmath>
#include <limits>

namespace phistar::engine {

inline constexpr double kNever = std::numeric_limits<double>::infinity();

/// Time until two spheres (relative position r, relative velocity v, contact distance σ0 growing at
/// rate a) next collide; 0 for an approaching overlapped (or touching) pair; kNever if they never
/// meet. The readable form, one branch per case: the reference the tests hold collision_time_of
/// (which the event loop uses) to, bit for bit.
inline double collision_time(double rv, double rr, double vv, double sigma, double a) {
  const double B = rv - sigma * a;
  const double C = rr - sigma * sigma;
  const double A = vv - a * a;
  // Overlapped (by round-off) and closing: collide now. Overlapped and opening (B ≥ 0) implies |v|
  // > a, so the pair separates for good.
  if (C <= 0.0) return B < 0.0 ? 0.0 : kNever;
  if (B >= 0.0 && A >= 0.0) return kNever;  // receding and outrunning the growth
  const double D = B * B - A * C;
  if (D < 0.0) return kNever;  // (only possible with A > 0) a near miss
  const double q = std::sqrt(D);
  if (B < 0.0) return C / (q - B);  // q - B > 0, no cancellation
  return (q + B) / (-A);  // A < 0 here; equal to C / (q - B) without the cancellation of q - B
}

/// collision_time() from B = r·v − σ0 a, C = r² − σ0² and A = v² − a², without a branch: the same
/// operations on the same operands, the case chosen by selects, so the same bits for every input —
/// for loops over many pairs whose cases fall at random (a mispredicted branch costs more than the
/// arithmetic of every case).
inline double collision_time_of(double B, double C, double A) {
  const double D = B * B - A * C;
  const double q = std::sqrt(D > 0.0 ? D : 0.0);  // √D where it is used (D ≥ 0)
  const double root = (B < 0.0 ? C : q + B) / (B < 0.0 ? q - B : -A);
  return C <= 0.0 ? (B < 0.0 ? 0.0 : kNever) : ((B >= 0.0 && A >= 0.0) || D < 0.0 ? kNever : root);
}

/// Time until a sphere of radius r0 growing at rate ar, displaced p from its shell centre with
/// velocity v, touches the shell of radius R from inside: |p + v t| = (R − r0) − ar t. Returns 0 if
/// it already does.
inline double shell_exit_time(double pv, double pp, double vv, double room, double ar) {
  const double C = pp - room * room;  // < 0 inside
  if (C >= 0.0) return 0.0;
  const double B = pv + room * ar;
  const double A = vv - ar * ar;
  const double q =
      std::sqrt(B * B - A * C);  // B² − AC ≥ 0 since −AC > 0 when A > 0, and B > 0 when A ≤ 0
  if (B > 0.0) return -C / (B + q);
  if (A > 0.0) return (q - B) / A;
  return kNever;  // no motion and no growth
}

}  // namespace phistar::engine
