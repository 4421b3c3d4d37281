// SPDX-License-Identifier: MIT
/// Contact forces and the contact part of the stress tensor, for the owned grains of a DemParticles set.
/// Each owned grain sums its own contacts over its full neighbour list, in partner-gid order, so its force is a
/// fixed sequence of floating-point additions whatever the decomposition; each pair therefore adds half of its
/// f n ⊗ l to the stress from each side (σ = (1/V) Σ_c f_c n_c ⊗ l_c, compression positive).
/// The relative velocity of a pair includes the affine part ε̇ ∘ l of the deforming cell.
/// Cost: one pass over the lists; ~60 flops per listed pair, a square root per touching pair.
#pragma once

#include <Eigen/Dense>

#include "dem/contact_law.hpp"
#include "dem/dem_particles.hpp"
#include "dem/neighbour_list.hpp"

namespace phistar::engine::dem {

struct ContactSums {
  Eigen::Matrix3d stress = Eigen::Matrix3d::Zero();  ///< contact stress (1/V) Σ f n ⊗ l of the owned grains' halves
  std::size_t contacts = 0;                          ///< touching pairs seen from owned grains (each pair twice)
  /// Affine stiffness of the network per axis, C_a = (1/V) Σ k_c n_a² l_a²: the stress change per unit strain
  /// if every grain followed the cell. The pressure controller divides by it, so its gain needs no tuning to κ.
  Eigen::Vector3d stiffness = Eigen::Vector3d::Zero();
};

/// Normal force of the touching pair (i, j) with separation l = dist·n (from i to j, dist < r_i + r_j): the one
/// place that turns geometry and velocities into a contact force.
inline double pair_force(const DemParticles& p, const PeriodicCell& cell, const ContactLaw& law, std::size_t i,
                         std::size_t j, const Vec3& l, const Vec3& n, double dist) {
  const double contact = p.radius[i] + p.radius[j];
  double closing = 0.0;  // −(v_j − v_i)·n with v = u + ε̇ ∘ r
  for (int a = 0; a < 3; ++a) closing -= (p.u[j][a] - p.u[i][a] + cell.strain_rate[a] * l[a]) * n[a];
  const double m_eff = p.mass[i] * p.mass[j] / (p.mass[i] + p.mass[j]);
  return law.force(contact - dist, closing, m_eff, p.radius[i] * p.radius[j] / contact);
}

/// Overwrites p.force for the owned grains and returns the sums.
ContactSums compute_contact_forces(DemParticles& p, const PeriodicCell& cell, const NeighbourList& list,
                                   const ContactLaw& law);

/// Kinetic stress (1/V) Σ m u ⊗ u of the owned grains.
Eigen::Matrix3d kinetic_stress(const DemParticles& p, const PeriodicCell& cell);

}  // namespace phistar::engine::dem
