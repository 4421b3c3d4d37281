// SPDX-License-Identifier: MIT
#include "dem/dem_particles.hpp"

namespace phistar::engine::dem {

DemParticles particles_from(const HardSphereState& state, PeriodicCell& cell) {
  cell.length = {state.box, state.box, state.box};
  cell.strain_rate = {0.0, 0.0, 0.0};
  DemParticles p;
  const std::size_t n = state.size();
  const auto masses = state.masses();
  p.s.resize(n), p.u = std::vector<Vec3>(state.velocity.begin(), state.velocity.end());
  p.force.assign(n, Vec3{0, 0, 0});
  p.radius.resize(n), p.mass = masses, p.gid = state.id, p.species = state.species;
  for (std::size_t i = 0; i < n; ++i) {
    for (int k = 0; k < 3; ++k) p.s[i][k] = PeriodicCell::wrap(state.position[i][k] / state.box);
    p.radius[i] = 0.5 * state.diameter[i];
  }
  p.owned = n;
  return p;
}

}  // namespace phistar::engine::dem
