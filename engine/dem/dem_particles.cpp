// SPDX-License-Identifier: MIT
#include "dem/dem_particles.hpp"

#include <cmath>
#include <cstdio>

namespace phistar::engine::dem {

void DemParticles::append(const GrainRecord& g) {
  s.push_back(g.s), u.push_back(g.u), force.push_back(g.force);
  radius.push_back(g.radius), mass.push_back(g.mass), gid.push_back(g.gid),
      species.push_back(g.species);
}

void DemParticles::resize(std::size_t n) {
  s.resize(n), u.resize(n), force.resize(n), radius.resize(n), mass.resize(n), gid.resize(n),
      species.resize(n);
}

std::string non_finite_report(const DemParticles& p, std::size_t limit) {
  std::string out;
  std::size_t found = 0;
  for (std::size_t i = 0; i < p.owned; ++i) {
    bool finite = true;
    for (int a = 0; a < 3; ++a)
      finite = finite && std::isfinite(p.s[i][a]) && std::isfinite(p.u[i][a]) &&
               std::isfinite(p.force[i][a]);
    if (finite) continue;
    if (++found > limit) continue;
    char line[400];
    std::snprintf(line, sizeof line,
                  "gid %lld species %d radius %.17g  s (%.17g %.17g %.17g)  u (%.17g %.17g %.17g)  "
                  "force (%.17g %.17g %.17g)\n",
                  static_cast<long long>(p.gid[i]), p.species[i], p.radius[i], p.s[i][0], p.s[i][1],
                  p.s[i][2], p.u[i][0], p.u[i][1], p.u[i][2], p.force[i][0], p.force[i][1],
                  p.force[i][2]);
    out += line;
  }
  if (found > limit) out += "… and " + std::to_string(found - limit) + " more\n";
  return out;
}

HardSphereState state_of(const std::vector<GrainRecord>& grains, const Vec3& L) {
  HardSphereState st;
  st.box = L[0];
  for (const auto& g : grains) {
    st.position.push_back({g.s[0] * L[0], g.s[1] * L[1], g.s[2] * L[2]});
    st.velocity.push_back(g.u);
    st.diameter.push_back(2.0 * g.radius);
    st.species.push_back(g.species);
    st.id.push_back(g.gid);
  }
  return st;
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
