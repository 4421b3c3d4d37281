// SPDX-License-Identifier: MIT
/// Contact forces and the contact part of the stress tensor, for the owned grains of a DemParticles set.
/// Each pair's force is computed once (the NeighbourList's active pair slots: apart pairs left out add ±0; the
/// arithmetic is symmetric, so either side would give the same bits), by a loop vectorised across pairs (`omp
/// simd`; lanes round like scalar code); then each owned grain sums its touching pairs over its active entries, in
/// partner-gid order, so its force is a fixed sequence of floating-point additions whatever the decomposition. The stress σ = (1/V) Σ_c f_c n_c ⊗ l_c
/// (compression positive), the affine stiffness and the affine viscosity are summed over the pairs of owned
/// lower-gid grains a, each pair's term rounded to fixed point (exact_sum.hpp) and added as an integer, so that
/// the totals — which drive the pressure controller — are the same bits for any split of the grains over ranks.
/// The relative velocity of a pair includes the affine part ε̇ ∘ l of the deforming cell.
/// Cost: ~70 flops and two square roots per active pair (touching or not: branches are selects), 12 fixed-point
/// conversions per active pair of an owned a, then one 4-wide add per active full-list entry.
#pragma once

#include <Eigen/Dense>

#include <array>

#include "dem/contact_law.hpp"
#include "dem/exact_sum.hpp"
#include "dem/dem_particles.hpp"
#include "dem/neighbour_list.hpp"

namespace phistar::engine::dem {

/// Fixed-point sums, each pair's (or, for the kinetic part, each grain's) term rounded once; reduced over ranks
/// as integers.
///   [0, 6)   Σ f |l| n⊗n (xx yy zz xy xz yz), each pair once; σ_contact = this / V
///   [6, 9)   affine stiffness Σ k_c l_a² n_a², each pair once: C_a = this / V, the stress change per unit
///            strain if every grain followed the cell; the pressure controller divides by it, so its gain
///            needs no tuning to κ
///   [9, 15)  Σ m u⊗u (kinetic stress × V)
///   [15, 18) affine viscosity Σ c_c l_a² n_a², each pair once: Γ_a = this / V, the dashpots' stress per unit
///            strain rate of the cell; the controller treats that part implicitly (see dem_system.hpp)
struct GrainSums {
  static constexpr int kStress = 0, kStiffness = 6, kKinetic = 9, kViscosity = 15, kSize = 18;
  std::array<FixedPoint, kSize> v{};
  std::size_t contacts = 0;  ///< touching pairs seen from this rank's owned grains (each pair from both sides)
  Eigen::Matrix3d stress(double volume) const;   ///< contact + kinetic
  Eigen::Matrix3d kinetic(double volume) const;
  Eigen::Vector3d stiffness(double volume) const;
  /// Affine viscosity Γ_a = Σ c (l_a n_a)² / V: the dashpots' stress −Γ_a ε̇_a under the cell's strain rate alone.
  Eigen::Vector3d viscosity(double volume) const;
};

/// Normal force of the pair (i, j) (0 when apart), for outputs and statistics: the very kernel the dynamics use,
/// so the reported forces are the same bits as the ones that moved the grains.
double pair_force(const DemParticles& p, const PeriodicCell& cell, const ContactLaw& law, std::uint32_t i,
                  std::uint32_t j);

/// Overwrites p.force for the owned grains and returns this rank's sums (contacts, stiffness and kinetic terms).
GrainSums compute_contact_forces(DemParticles& p, const PeriodicCell& cell, const NeighbourList& list,
                                 const ContactLaw& law);

}  // namespace phistar::engine::dem
