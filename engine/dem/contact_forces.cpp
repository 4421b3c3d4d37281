// SPDX-License-Identifier: MIT
#include "dem/contact_forces.hpp"

#include <algorithm>
#include <cmath>

namespace phistar::engine::dem {

GrainSums compute_contact_forces(DemParticles& p, const PeriodicCell& cell, const NeighbourList& list,
                                 const ContactLaw& law) {
  GrainSums sums;
  auto& v = sums.v;
  const Vec3 L = cell.length;
  for (std::size_t i = 0; i < p.owned; ++i) {
    double fx = 0.0, fy = 0.0, fz = 0.0;
    // f n ⊗ l = f |l| n ⊗ n is symmetric: six components.
    double sxx = 0, syy = 0, szz = 0, sxy = 0, sxz = 0, syz = 0, cx = 0, cy = 0, cz = 0;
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
      const double fl = 0.5 * f * dist;  // half: the partner adds the other half
      sxx += fl * nx * nx, syy += fl * ny * ny, szz += fl * nz * nz;
      sxy += fl * nx * ny, sxz += fl * nx * nz, syz += fl * ny * nz;
      const double kc = 0.5 * law.tangent_stiffness(h, r_eff);
      cx += kc * lx * lx * nx * nx, cy += kc * ly * ly * ny * ny, cz += kc * lz * lz * nz * nz;
      ++sums.contacts;
    }
    p.force[i] = {fx, fy, fz};
    const double m = p.mass[i];
    const Vec3& u = p.u[i];
    const double terms[GrainSums::kSize] = {sxx, syy, szz, sxy, sxz, syz, cx, cy, cz,
                                            m * u[0] * u[0], m * u[1] * u[1], m * u[2] * u[2],
                                            m * u[0] * u[1], m * u[0] * u[2], m * u[1] * u[2]};
    for (int c = 0; c < GrainSums::kSize; ++c) v[c] += to_fixed(terms[c]);
  }
  return sums;
}

namespace {
Eigen::Matrix3d symmetric(const std::array<FixedPoint, GrainSums::kSize>& v, int at, double scale) {
  const double xx = from_fixed(v[at]), yy = from_fixed(v[at + 1]), zz = from_fixed(v[at + 2]);
  const double xy = from_fixed(v[at + 3]), xz = from_fixed(v[at + 4]), yz = from_fixed(v[at + 5]);
  Eigen::Matrix3d m;
  m << xx, xy, xz, xy, yy, yz, xz, yz, zz;
  return m * scale;
}
}  // namespace

Eigen::Matrix3d GrainSums::stress(double volume) const {
  return symmetric(v, kStress, 1.0 / volume) + kinetic(volume);
}

Eigen::Matrix3d GrainSums::kinetic(double volume) const { return symmetric(v, kKinetic, 1.0 / volume); }

Eigen::Vector3d GrainSums::stiffness(double volume) const {
  return Eigen::Vector3d(from_fixed(v[kStiffness]), from_fixed(v[kStiffness + 1]), from_fixed(v[kStiffness + 2])) /
         volume;
}

}  // namespace phistar::engine::dem
