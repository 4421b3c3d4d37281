// SPDX-License-Identifier: MIT
#include "dem/dem_particles.hpp"

namespace phistar::engine::dem {

void DemParticles::append(const GrainRecord& g) {
  s.push_back(g.s), u.push_back(g.u), force.push_back(g.force);
  radius.push_back(g.radius), mass.push_back(g.mass), gid.push_back(g.gid), species.push_back(g.species);
}

void DemParticles::resize(std::size_t n) {
  s.resize(n), u.resize(n), force.resize(n), radius.resize(n), mass.resize(n), gid.resize(n), species.resize(n);
}

DemParticles particles_from(const HardSphereState& state, PeriodicCell& cell) {
  return particles_from(state, Vec3{state.box, state.box, state.box}, cell);
}

DemParticles particles_from(const HardSphereState& state, const Vec3& lengths, PeriodicCell& cell) {
  cell.length = lengths;
  cell.strain_rate = {0.0, 0.0, 0.0};
  DemParticles p;
  const std::size_t n = state.size();
  const auto masses = state.masses();
  p.s.resize(n), p.u = std::vector<Vec3>(state.velocity.begin(), state.velocity.end());
  p.force.assign(n, Vec3{0, 0, 0});
  p.radius.resize(n), p.mass = masses, p.gid = state.id, p.species = state.species;
  for (std::size_t i = 0; i < n; ++i) {
    for (int k = 0; k < 3; ++k) p.s[i][k] = PeriodicCell::wrap(state.position[i][k] / lengths[k]);
    p.radius[i] = 0.5 * state.diameter[i];
  }
  p.owned = n;
  return p;
}

}  // namespace phistar::engine::dem
