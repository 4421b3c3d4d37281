// SPDX-License-Identifier: MIT
/// Contact forces and the contact part of the stress tensor, for the owned grains of a DemParticles
/// set. Each pair's force is computed once (the NeighbourList's active pair slots: apart pairs left
/// out add ±0; the arithmetic is symmetric, so either side would give the same bits), by a loop
/// vectorised across pairs (`omp simd`; lanes round like scalar code); then each owned grain sums
/// its touching pairs over its active entries, in partner-gid order, so its force is a fixed
/// sequence of floating-point additions whatever the decomposition. The stress σ = (1/V) Σ_c f_c
/// n_c ⊗ l_c (compression positive), the affine stiffness and the affine viscosity are summed over
/// the pairs of owned lower-gid grains a, each pair's term truncated to its group's quantum
/// (SumScales, exact_sum.hpp: add_scaled) and added as an integer, so that the totals — which drive
/// the pressure controller — are the same bits for any split of the grains over ranks. The relative
/// velocity of a pair includes the affine part ε̇ ∘ l of the deforming cell. Cost: ~70 flops and two
/// square roots per active pair (touching or not: branches are selects), 12 one-word fixed-point
/// conversions per active pair of an owned a, then one 4-wide add per active full-list entry.
#pragma once

#include <Eigen/Dense>

#include <array>
#include <functional>

#include "dem/contact_law.hpp"
#include "dem/dem_particles.hpp"
#include "dem/exact_sum.hpp"
#include "dem/neighbour_list.hpp"

namespace phistar::engine::dem {

/// Fixed-point sums, each pair's (or, for the kinetic part, each grain's) term rounded once;
/// reduced over ranks as integers.
///   [0, 6)   Σ f |l| n⊗n (xx yy zz xy xz yz), each pair once; σ_contact = this / V
///   [6, 9)   affine stiffness Σ k_c l_a² n_a², each pair once: C_a = this / V, the stress change
///   per unit
///            strain if every grain followed the cell; the pressure controller divides by it, so
///            its gain needs no tuning to κ
///   [9, 15)  Σ m u⊗u (kinetic stress × V)
///   [15, 18) affine viscosity Σ c_c l_a² n_a², each pair once: Γ_a = this / V, the dashpots'
///   stress per unit
///            strain rate of the cell; the controller treats that part implicitly (see
///            dem_system.hpp)
struct GrainSums {
  static constexpr int kStress = 0, kStiffness = 6, kKinetic = 9, kViscosity = 15, kSize = 18;
  std::array<FixedPoint, kSize> v{};
  std::size_t contacts =
      0;  ///< touching pairs seen from this rank's owned grains (each pair from both sides)
  /// Pairs and grains with a term beyond its group's range (SumScales; only zero or not matters):
  /// the sums are then wrong and must be recomputed coarser.
  std::uint64_t overflow = 0;
  Eigen::Matrix3d stress(double volume) const;  ///< contact + kinetic
  Eigen::Matrix3d kinetic(double volume) const;
  Eigen::Vector3d stiffness(double volume) const;
  /// Affine viscosity Γ_a = Σ c (l_a n_a)² / V: the dashpots' stress −Γ_a ε̇_a under the cell's
  /// strain rate alone.
  Eigen::Vector3d viscosity(double volume) const;
};

/// Quanta 2⁻ᵉ of the columns (add_scaled), one exponent per group: stress [0, 6), affine stiffness
/// [6, 9), kinetic [9, 15) (one term per grain), affine viscosity [15, 18).
struct SumScales {
  int stress = 40, stiffness = 40, viscosity = 40, kinetic = 40;
  /// From the previous step's totals R of each group (the same on every rank, and saved in a
  /// checkpoint): a term may reach 2⁸ R (a term is at most its group's total but for tensile
  /// dashpots and off-diagonal stresses), so e = 46 − ⌊log₂ R⌋, within [kScaledMinExponent,
  /// kScaledMaxExponent]; resolution 2⁻⁴⁶ R or finer per term.
  static SumScales from(const GrainSums& previous);
  /// Every group 16 bits coarser (a term overflowed); false when one is already at the coarsest.
  bool coarsen();
};

/// Normal force of the pair (i, j) (0 when apart), for outputs and statistics: the very kernel the
/// dynamics use, so the reported forces are the same bits as the ones that moved the grains.
double pair_force(const DemParticles& p, const PeriodicCell& cell, const ContactLaw& law,
                  std::uint32_t i, std::uint32_t j);

/// Overwrites p.force for the owned grains and returns this rank's sums (contacts, stiffness and
/// kinetic terms), every column at its group's quantum in `scales` (the default, 2⁻⁴⁰, holds terms
/// below 2¹⁵; check `overflow`).
GrainSums compute_contact_forces(DemParticles& p, const PeriodicCell& cell,
                                 const NeighbourList& list, const ContactLaw& law,
                                 const SumScales& scales = {});

/// compute_contact_forces in two parts, so that a decomposition can refresh the ghosts in between:
/// owned_pairs() computes the active pairs of two owned grains (they read no ghost), finish() the
/// others, the kinetic terms and the per-grain sums, and returns the sums — the same bits as
/// compute_contact_forces, since a pair's force does not depend on when it is computed and the sums
/// are integers. Between the two calls the list, the cell and the owned grains must not change; the
/// ghosts may. One object per step and thread (they share the pair scratch).
class ContactForces {
 public:
  ContactForces(DemParticles& p, const PeriodicCell& cell, const NeighbourList& list,
                const ContactLaw& law, const SumScales& scales);
  /// `progress` (optional) is called every few hundred pairs: a decomposition's chance to advance
  /// its messages.
  void owned_pairs(const std::function<void()>& progress = {});
  GrainSums finish();  ///< runs owned_pairs() first if it was not called

 private:
  DemParticles& p_;
  const PeriodicCell& cell_;
  const NeighbourList& list_;
  const ContactLaw& law_;
  SumScales scales_;
  GrainSums sums_;
  bool owned_done_ = false;
};

}  // namespace phistar::engine::dem
