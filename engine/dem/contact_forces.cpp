// SPDX-License-Identifier: MIT
#include "dem/contact_forces.hpp"

#include <algorithm>
#include <cmath>

namespace phistar::engine::dem {

namespace {
/// The pair loop, specialised on the contact model and the tensile clip so that the inner loop has no branch
/// on the law (the same arithmetic as ContactLaw::force, in the same order).
template <ContactModel Model, bool Tensile>
GrainSums forces(DemParticles& p, const PeriodicCell& cell, const NeighbourList& list, const ContactLaw& law) {
  GrainSums sums;
  auto& v = sums.v;
  const Vec3 L = cell.length, rate = cell.strain_rate;
  const double E = law.stiffness;
  for (std::size_t i = 0; i < p.owned; ++i) {
    double fx = 0.0, fy = 0.0, fz = 0.0;
    // f n ⊗ l = f |l| n ⊗ n is symmetric: six components.
    double sxx = 0, syy = 0, szz = 0, sxy = 0, sxz = 0, syz = 0, cx = 0, cy = 0, cz = 0;
    const Vec3 si = p.s[i], ui = p.u[i];
    const double ri = p.radius[i], mi = p.mass[i];
    for (std::size_t k = list.begin(i); k < list.end(i); ++k) {
      const std::uint32_t j = list.partner(k);
      const double lx = PeriodicCell::image(p.s[j][0] - si[0]) * L[0];
      const double ly = PeriodicCell::image(p.s[j][1] - si[1]) * L[1];
      const double lz = PeriodicCell::image(p.s[j][2] - si[2]) * L[2];
      const double dist2 = lx * lx + ly * ly + lz * lz;
      const double rj = p.radius[j];
      const double contact = ri + rj;
      if (dist2 >= contact * contact) continue;
      const double dist = std::sqrt(dist2);
      const double h = contact - dist;
      const double inv = 1.0 / dist;
      const double nx = lx * inv, ny = ly * inv, nz = lz * inv;
      const Vec3& uj = p.u[j];
      double closing = 0.0;  // −(v_j − v_i)·n with v = u + ε̇ ∘ r
      closing -= (uj[0] - ui[0] + rate[0] * lx) * nx;
      closing -= (uj[1] - ui[1] + rate[1] * ly) * ny;
      closing -= (uj[2] - ui[2] + rate[2] * lz) * nz;
      const double mj = p.mass[j];
      const double m_eff = mi * mj / (mi + mj);
      const double r_eff = ri * rj / contact;
      double elastic, kn;
      if constexpr (Model == ContactModel::linear) {
        elastic = E * h, kn = E;
      } else {
        const double root = std::sqrt(r_eff * h);
        elastic = (2.0 / 3.0) * E * root * h, kn = E * root;
      }
      double f = elastic + law.damping_ratio * 2.0 * std::sqrt(m_eff * kn) * closing;
      if constexpr (!Tensile) f = f > 0.0 ? f : 0.0;
      fx -= f * nx, fy -= f * ny, fz -= f * nz;
      const double fl = 0.5 * f * dist;  // half: the partner adds the other half
      sxx += fl * nx * nx, syy += fl * ny * ny, szz += fl * nz * nz;
      sxy += fl * nx * ny, sxz += fl * nx * nz, syz += fl * ny * nz;
      const double kc = 0.5 * kn;
      cx += kc * lx * lx * nx * nx, cy += kc * ly * ly * ny * ny, cz += kc * lz * lz * nz * nz;
      ++sums.contacts;
    }
    p.force[i] = {fx, fy, fz};
    const double terms[GrainSums::kSize] = {sxx, syy, szz, sxy, sxz, syz, cx, cy, cz,
                                            mi * ui[0] * ui[0], mi * ui[1] * ui[1], mi * ui[2] * ui[2],
                                            mi * ui[0] * ui[1], mi * ui[0] * ui[2], mi * ui[1] * ui[2]};
    for (int c = 0; c < GrainSums::kSize; ++c) v[c] += to_fixed(terms[c]);
  }
  return sums;
}
}  // namespace

GrainSums compute_contact_forces(DemParticles& p, const PeriodicCell& cell, const NeighbourList& list,
                                 const ContactLaw& law) {
  if (law.model == ContactModel::linear)
    return law.tensile_viscous ? forces<ContactModel::linear, true>(p, cell, list, law)
                               : forces<ContactModel::linear, false>(p, cell, list, law);
  return law.tensile_viscous ? forces<ContactModel::hertz, true>(p, cell, list, law)
                             : forces<ContactModel::hertz, false>(p, cell, list, law);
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
