// SPDX-License-Identifier: MIT
#include "dem/contact_forces.hpp"

#include <algorithm>
#include <cmath>

namespace phistar::engine::dem {

ContactSums compute_contact_forces(DemParticles& p, const PeriodicCell& cell, const NeighbourList& list,
                                   const ContactLaw& law) {
  ContactSums sums;
  const double inv_volume = 1.0 / cell.volume();
  const Vec3 L = cell.length;
  // σ contributions f n ⊗ l = f |l| n ⊗ n are symmetric: accumulate the six independent components.
  double sxx = 0, syy = 0, szz = 0, sxy = 0, sxz = 0, syz = 0, cx = 0, cy = 0, cz = 0;
  for (std::size_t i = 0; i < p.owned; ++i) {
    double fx = 0.0, fy = 0.0, fz = 0.0;
    const Vec3 si = p.s[i];
    const double ri = p.radius[i];
    for (std::size_t k = list.begin(i); k < list.end(i); ++k) {
      const std::uint32_t j = list.partner(k);
      const double lx = PeriodicCell::image(p.s[j][0] - si[0]) * L[0];
      const double ly = PeriodicCell::image(p.s[j][1] - si[1]) * L[1];
      const double lz = PeriodicCell::image(p.s[j][2] - si[2]) * L[2];
      const double dist2 = lx * lx + ly * ly + lz * lz;
      const double contact = ri + p.radius[j];
      if (dist2 >= contact * contact) continue;
      const double dist = std::sqrt(dist2);
      const double h = contact - dist;
      const double inv = 1.0 / dist;
      const double nx = lx * inv, ny = ly * inv, nz = lz * inv;
      const double f = pair_force(p, cell, law, i, j, Vec3{lx, ly, lz}, Vec3{nx, ny, nz}, dist);
      const double r_eff = ri * p.radius[j] / contact;
      fx -= f * nx, fy -= f * ny, fz -= f * nz;
      const double fl = f * dist;
      sxx += fl * nx * nx, syy += fl * ny * ny, szz += fl * nz * nz;
      sxy += fl * nx * ny, sxz += fl * nx * nz, syz += fl * ny * nz;
      const double kc = law.tangent_stiffness(h, r_eff);
      cx += kc * lx * lx * nx * nx, cy += kc * ly * ly * ny * ny, cz += kc * lz * lz * nz * nz;
      ++sums.contacts;
    }
    p.force[i] = {fx, fy, fz};
  }
  const double half = 0.5 * inv_volume;  // each pair is seen from both sides
  sums.stress << sxx, sxy, sxz, sxy, syy, syz, sxz, syz, szz;
  sums.stress *= half;
  sums.stiffness << cx, cy, cz;
  sums.stiffness *= half;
  return sums;
}

Eigen::Matrix3d kinetic_stress(const DemParticles& p, const PeriodicCell& cell) {
  Eigen::Matrix3d k = Eigen::Matrix3d::Zero();
  for (std::size_t i = 0; i < p.owned; ++i)
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) k(a, b) += p.mass[i] * p.u[i][a] * p.u[i][b];
  return k / cell.volume();
}

}  // namespace phistar::engine::dem
