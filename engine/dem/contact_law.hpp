// SPDX-License-Identifier: MIT
/// Frictionless normal contact laws of the DEM stage (PROTOCOL.md §3), as small evaluators: the
/// pair loop lives elsewhere. Elastic part: linear f = k_n h, or Hertz f = (2/3) Ẽ √R_eff h^{3/2}.
/// Viscous part: c·ḣ with c a fraction ζ (default 1, critical) of 2√(m_eff k), k the contact's
/// (tangent) stiffness, so that a binary collision has restitution ≈ 0. Tensile viscous forces: by
/// default (tensile_viscous = true) the viscous term may make the total force attractive while the
/// grains overlap, as in the paper's model: a critically damped binary collision then ends with the
/// overlap decaying to zero and no rebound — restitution 0. Clipping the force at 0 instead (a
/// contact may stop pushing but never pull) lets the pair leave when k h = −c ḣ, with restitution
/// e^{−2} ≈ 0.135 for the linear law at ζ = 1 and ≈ 0.12 for Hertz (both measured in
/// tests/unit/test_dem_contact.cpp). Equilibrium states are unaffected either way: velocities,
/// hence viscous forces, vanish there.
#pragma once

#include <cmath>
#include <numbers>

namespace phistar::engine::dem {

enum class ContactModel { linear, hertz };

struct ContactLaw {
  ContactModel model = ContactModel::linear;
  double stiffness = 1e4;      ///< linear: k_n; Hertz: Ẽ = E/(1 − ν²)
  double damping_ratio = 1.0;  ///< ζ, fraction of the critical damping of the pair
  bool tensile_viscous =
      true;  ///< let the viscous term pull while overlapping (restitution 0 at ζ = 1)

  /// Normal force (positive = repulsive) for overlap h > 0 closing at rate hdot (> 0 when
  /// approaching) of a pair of reduced mass m_eff = root_m² and radius r_eff; `k` receives the
  /// tangent stiffness df/dh and `c` the viscous coefficient. Specialised on the model and the
  /// clip: the DEM force kernel calls it in its inner loop with no branch on the law (and, for the
  /// linear law, √k the same for every pair).
  template <ContactModel Model, bool Tensile>
  static double force_of(double stiffness, double damping_ratio, double h, double hdot,
                         double root_m, double r_eff, double& k, double& c) {
    double elastic;
    if constexpr (Model == ContactModel::linear) {
      elastic = stiffness * h;
      k = stiffness;
    } else {
      const double root = std::sqrt(r_eff * h);
      elastic = (2.0 / 3.0) * stiffness * root * h;
      k = stiffness * root;
    }
    c = damping_ratio * 2.0 * std::sqrt(k) * root_m;
    const double f = elastic + c * hdot;
    if constexpr (Tensile) return f;
    return f > 0.0 ? f : 0.0;
  }

  /// The same, dispatched on this law's model and clip.
  double force(double h, double hdot, double m_eff, double r_eff) const {
    double k, c;
    const double root_m = std::sqrt(m_eff);
    if (model == ContactModel::linear)
      return tensile_viscous ? force_of<ContactModel::linear, true>(stiffness, damping_ratio, h,
                                                                    hdot, root_m, r_eff, k, c)
                             : force_of<ContactModel::linear, false>(stiffness, damping_ratio, h,
                                                                     hdot, root_m, r_eff, k, c);
    return tensile_viscous ? force_of<ContactModel::hertz, true>(stiffness, damping_ratio, h, hdot,
                                                                 root_m, r_eff, k, c)
                           : force_of<ContactModel::hertz, false>(stiffness, damping_ratio, h, hdot,
                                                                  root_m, r_eff, k, c);
  }

  /// The stiffness level κ of PROTOCOL.md §3 (h/d ~ 1/κ at P = 1): k_n for the linear law, Ẽ^{2/3}
  /// for Hertz.
  double level() const {
    return model == ContactModel::linear ? stiffness : std::cbrt(stiffness * stiffness);
  }
  /// The stiffness of this law at level κ.
  double stiffness_at(double level) const {
    return model == ContactModel::linear ? level : std::pow(level, 1.5);
  }

  /// Tangent stiffness df/dh of the elastic part at overlap h.
  double tangent_stiffness(double h, double r_eff) const {
    return model == ContactModel::linear ? stiffness : stiffness * std::sqrt(r_eff * h);
  }

  /// Duration of an undamped binary collision: π √(m_eff / k_n) for the linear law; for Hertz, at
  /// impact speed v, 3.218 (m_eff² / (K² v))^{1/5} with K = (2/3) Ẽ √R_eff (Hertz's result for f =
  /// K h^{3/2}). The DEM time step is a fraction of the shortest of these (small–small pair).
  double contact_duration(double m_eff, double r_eff, double impact_speed) const {
    if (model == ContactModel::linear) return std::numbers::pi * std::sqrt(m_eff / stiffness);
    const double kh = (2.0 / 3.0) * stiffness * std::sqrt(r_eff);  // f = kh h^{3/2}
    return 3.2181 * std::pow(m_eff * m_eff / (kh * kh * impact_speed), 0.2);
  }
};

}  // namespace phistar::engine::dem
