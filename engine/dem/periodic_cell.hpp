// SPDX-License-Identifier: MIT
/// The periodic orthorhombic cell of the DEM stage: h = diag(L1, L2, L3), positions kept in reduced
/// coordinates s ∈ [0, 1)³ (r = h·s), so that deforming the cell moves every grain affinely with no
/// re-wrapping and a rank's slab, stored as fractions of the cell, never needs repartitioning.
/// Relative vectors are taken in reduced coordinates first (minimum image exact in s), then scaled:
/// the same pair gives the same vector whichever rank or image computes it.
#pragma once

#include <cmath>

#include "hard_sphere_state.hpp"  // Vec3

namespace phistar::engine::dem {

struct PeriodicCell {
  Vec3 length{1.0, 1.0, 1.0};       ///< L1, L2, L3
  Vec3 strain_rate{0.0, 0.0, 0.0};  ///< ε̇_a = (dL_a/dt) / L_a, the controller's variables

  double volume() const { return length[0] * length[1] * length[2]; }

  /// Minimum-image real vector from reduced position a to reduced position b.
  Vec3 separation(const Vec3& a, const Vec3& b) const {
    Vec3 r;
    for (int k = 0; k < 3; ++k) {
      r[k] = image(b[k] - a[k]) * length[k];
    }
    return r;
  }

  /// Minimum image of a reduced difference of two coordinates in [0, 1): two compares, no rounding
  /// call, written as selects so that the vectorised force kernel can use it.
  static double image(double ds) { return ds > 0.5 ? ds - 1.0 : (ds < -0.5 ? ds + 1.0 : ds); }

  /// Wraps a reduced coordinate into [0, 1).
  static double wrap(double s) {
    s -= std::floor(s);
    return s >= 1.0 ? 0.0 : s;
  }
};

}  // namespace phistar::engine::dem
