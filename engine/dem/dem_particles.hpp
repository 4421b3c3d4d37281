// SPDX-License-Identifier: MIT
/// Grains of the DEM stage, structure of arrays: owned grains first, ghosts (copies of other ranks'
/// grains, filled by the Domain; never periodic images, see domain.hpp) after. A grain is named by
/// its 64-bit global id forever; its local index is unstable. Positions are reduced coordinates in
/// the PeriodicCell; velocities u are peculiar (relative to the affine motion of the deforming
/// cell), in real units.
#pragma once

#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "dem/periodic_cell.hpp"
#include "hard_sphere_state.hpp"

namespace phistar::engine::dem {

/// Everything that travels with a grain when it changes owner or is copied as a ghost (trivially
/// copyable, so it goes over MPI as bytes). The force travels too: a restarted system migrates
/// grains before its first step, which needs the saved forces. Per-contact history (friction,
/// later) will travel beside it keyed by partner gid.
struct GrainRecord {
  Vec3 s, u, force;
  double radius, mass;
  std::int64_t gid;
  std::int32_t species;
  std::int32_t unused = 0;  ///< explicit padding, so that no uninitialised byte goes over MPI
};

struct DemParticles {
  std::vector<Vec3> s;  ///< reduced positions in [0, 1)³
  std::vector<Vec3> u;  ///< peculiar velocities
  std::vector<Vec3> force;
  std::vector<double> radius, mass;
  std::vector<std::int64_t> gid;
  std::vector<std::int32_t> species;
  std::size_t owned = 0;  ///< grains [0, owned) are owned, the rest ghosts

  std::size_t size() const { return s.size(); }
  GrainRecord record(std::size_t i) const {
    return {s[i], u[i], force[i], radius[i], mass[i], gid[i], species[i], 0};
  }
  /// Appends a grain; the caller keeps `owned` right.
  void append(const GrainRecord& g);
  /// Keeps the grains for which keep(i) is true, in order, among the owned ones, and drops every
  /// ghost.
  template <typename Keep>
  void retain_owned(Keep keep) {
    std::size_t w = 0;
    for (std::size_t i = 0; i < owned; ++i)
      if (keep(i)) {
        s[w] = s[i], u[w] = u[i], force[w] = force[i], radius[w] = radius[i], mass[w] = mass[i];
        gid[w] = gid[i], species[w] = species[i];
        ++w;
      }
    resize(w);
    owned = w;
  }
  void truncate_to_owned() { resize(owned); }

 private:
  void resize(std::size_t n);
};

/// What a contact law needs of a pair besides its overlap and closing rate; one formula, symmetric
/// in a and b, so every rank and every caller gets the same bits.
struct PairConstants {
  double contact;  ///< r_a + r_b
  double
      root_mass;  ///< √m_eff, m_eff = m_a m_b / (m_a + m_b) (the critical damping is 2 √(m_eff k))
  double radius;  ///< r_eff = r_a r_b / (r_a + r_b)
};
inline PairConstants pair_constants(const DemParticles& p, std::size_t a, std::size_t b) {
  const double ra = p.radius[a], rb = p.radius[b], ma = p.mass[a], mb = p.mass[b];
  const double contact = ra + rb;
  return {contact, std::sqrt(ma * mb / (ma + mb)), ra * rb / contact};
}

/// The owned grains with a non-finite position, velocity or force (gid, species, radius, s, u,
/// force; one line each, at most `limit`), for the diagnostic of a run that blew up; empty when
/// every value is finite.
std::string non_finite_report(const DemParticles& p, std::size_t limit = 50);

/// Grain records as a hard-sphere state in real units (positions s∘L, box = L[0]), in the records'
/// order.
HardSphereState state_of(const std::vector<GrainRecord>& grains, const Vec3& lengths);

/// Owned grains and cubic cell from a seeded hard-sphere state (units of docs/protocol.md §3,
/// masses ∝ d³).
DemParticles particles_from(const HardSphereState& state, PeriodicCell& cell);
/// The same in an orthorhombic cell of the given lengths (positions in [0, L_a) along each axis;
/// state.box unused).
DemParticles particles_from(const HardSphereState& state, const Vec3& lengths, PeriodicCell& cell);

}  // namespace phistar::engine::dem
