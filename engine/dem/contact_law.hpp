// SPDX-License-Identifier: MIT
/// Frictionless normal contact laws of the DEM stage (docs/protocol.md §3), as small evaluators:
/// the pair loop lives elsewhere. Elastic part: linear f = k_n h, or Hertz f = (2/3) Ẽ √R_eff
/// h^{3/2}. Viscous part: c·ḣ with c a fraction ζ (default 1, critical) of 2√(m_eff k), k the
/// contact's (tangent) stiffness, so that a binary collision has restitution ≈ 0. Tensile viscous
/// forces: by default (tensile_viscous = true) the viscous term may make the total force attractive
/// while the grains overlap, as in the paper's model: a critically damped binary collision then
/// ends with the overlap decaying to zero and no rebound — restitution 0. Clipping the force at 0
/// instead (a contact may stop pushing but never pull) lets the pair leave when k h = −c ḣ, with
/// restitution e^{−2} ≈ 0.135 for the linear law at ζ = 1 and ≈ 0.12 for Hertz (both measured in
/// tests/unit/test_dem_contact.cpp). Equilibrium states are unaffected either way: velocities,
/// hence viscous forces, vanish there.
#pragma once

#include <cmath>
#include <numbers>

namespace phistar::engine::dem {

enum class ContactModel { linear, hertz };

/// The law and its parameters. The stiffness is given once, as the level κ of the protocol (h/d ~
/// 1/κ at the stress scale P): the law converts it to its own constant — k_n = κ P d (linear) or Ẽ
/// = κ^{3/2} P (Hertz) — and nothing else converts between the two.
class ContactLaw {
 public:
  ContactLaw() = default;  ///< linear, κ = 1e4, critical damping, tensile viscous forces
  ContactLaw(ContactModel model, double level, double damping_ratio = 1.0,
             bool tensile_viscous = true)
      : model_(model),
        level_(level),
        stiffness_(stiffness_of(model, level)),
        damping_ratio_(damping_ratio),
        tensile_viscous_(tensile_viscous) {}

  ContactModel model() const { return model_; }
  /// The stiffness level κ, as given.
  double level() const { return level_; }
  /// The law's constant at that level: k_n (linear) or Ẽ = E/(1 − ν²) (Hertz), in units of P, d.
  double stiffness() const { return stiffness_; }
  double damping_ratio() const { return damping_ratio_; }  ///< ζ, fraction of critical damping
  /// Whether the viscous term may pull while overlapping (restitution 0 at ζ = 1).
  bool tensile_viscous() const { return tensile_viscous_; }

  /// The same law at another stiffness level (a stage of a stiffness continuation).
  ContactLaw at_level(double level) const {
    ContactLaw law = *this;
    law.level_ = level, law.stiffness_ = stiffness_of(model_, level);
    return law;
  }
  ContactLaw with_model(ContactModel model) const {
    return ContactLaw(model, level_, damping_ratio_, tensile_viscous_);
  }
  ContactLaw with_damping(double damping_ratio, bool tensile_viscous) const {
    return ContactLaw(model_, level_, damping_ratio, tensile_viscous);
  }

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
    if (model_ == ContactModel::linear)
      return tensile_viscous_ ? force_of<ContactModel::linear, true>(stiffness_, damping_ratio_, h,
                                                                     hdot, root_m, r_eff, k, c)
                              : force_of<ContactModel::linear, false>(stiffness_, damping_ratio_, h,
                                                                      hdot, root_m, r_eff, k, c);
    return tensile_viscous_ ? force_of<ContactModel::hertz, true>(stiffness_, damping_ratio_, h,
                                                                  hdot, root_m, r_eff, k, c)
                            : force_of<ContactModel::hertz, false>(stiffness_, damping_ratio_, h,
                                                                   hdot, root_m, r_eff, k, c);
  }

  /// Tangent stiffness df/dh of the elastic part at overlap h.
  double tangent_stiffness(double h, double r_eff) const {
    return model_ == ContactModel::linear ? stiffness_ : stiffness_ * std::sqrt(r_eff * h);
  }

  /// Duration of an undamped binary collision: π √(m_eff / k_n) for the linear law; for Hertz, at
  /// impact speed v, 3.218 (m_eff² / (K² v))^{1/5} with K = (2/3) Ẽ √R_eff (Hertz's result for f =
  /// K h^{3/2}). The DEM time step is a fraction of the shortest of these (small–small pair).
  double contact_duration(double m_eff, double r_eff, double impact_speed) const {
    if (model_ == ContactModel::linear) return std::numbers::pi * std::sqrt(m_eff / stiffness_);
    const double kh = (2.0 / 3.0) * stiffness_ * std::sqrt(r_eff);  // f = kh h^{3/2}
    return 3.2181 * std::pow(m_eff * m_eff / (kh * kh * impact_speed), 0.2);
  }

  /// The stiffness of a contact of two of the smallest grains (radius r_min), whose duration sets
  /// the DEM time step: k_n, or for Hertz the tangent stiffness at the typical deflection d_min /
  /// κ.
  double small_pair_stiffness(double r_min) const {
    return model_ == ContactModel::linear ? stiffness_
                                          : tangent_stiffness(2.0 * r_min / level_, 0.5 * r_min);
  }

 private:
  static double stiffness_of(ContactModel model, double level) {
    return model == ContactModel::linear ? level : std::pow(level, 1.5);
  }
  ContactModel model_ = ContactModel::linear;
  double level_ = 1e4;
  double stiffness_ = 1e4;
  double damping_ratio_ = 1.0;
  bool tensile_viscous_ = true;
};

}  // namespace phistar::engine::dem
