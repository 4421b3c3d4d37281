// SPDX-License-Identifier: MIT
#include "dem/contact_forces.hpp"

#include <algorithm>
#include <cmath>

namespace phistar::engine::dem {

ContactSums compute_contact_forces(DemParticles& p, const PeriodicCell& cell, const NeighbourList& list,
                                   const ContactLaw& law) {
  ContactSums sums;
  const double inv_volume = 1.0 / cell.volume();
  for (std::size_t i = 0; i < p.owned; ++i) {
    Vec3 f_i{0.0, 0.0, 0.0};
    Eigen::Matrix3d sigma_i = Eigen::Matrix3d::Zero();
    Eigen::Vector3d stiff_i = Eigen::Vector3d::Zero();
    for (std::size_t k = list.begin(i); k < list.end(i); ++k) {
      const std::uint32_t j = list.partner(k);
      const Vec3 l = cell.separation(p.s[i], p.s[j]);
      const double dist2 = l[0] * l[0] + l[1] * l[1] + l[2] * l[2];
      const double contact = p.radius[i] + p.radius[j];
      if (dist2 >= contact * contact) continue;
      const double dist = std::sqrt(dist2);
      const double h = contact - dist;
      const Vec3 n{l[0] / dist, l[1] / dist, l[2] / dist};
      double closing = 0.0;  // −(v_j − v_i)·n with v = u + ε̇ ∘ r
      for (int a = 0; a < 3; ++a) closing -= (p.u[j][a] - p.u[i][a] + cell.strain_rate[a] * l[a]) * n[a];
      const double m_eff = p.mass[i] * p.mass[j] / (p.mass[i] + p.mass[j]);
      const double r_eff = p.radius[i] * p.radius[j] / contact;
      const double f = law.force(h, closing, m_eff, r_eff);
      const double kc = law.tangent_stiffness(h, r_eff);
      for (int a = 0; a < 3; ++a) {
        f_i[a] -= f * n[a];
        for (int b = 0; b < 3; ++b) sigma_i(a, b) += f * n[a] * l[b];
        stiff_i[a] += kc * n[a] * n[a] * l[a] * l[a];
      }
      ++sums.contacts;
      sums.max_overlap = std::max(sums.max_overlap, h / (2.0 * std::min(p.radius[i], p.radius[j])));
    }
    p.force[i] = f_i;
    sums.stress += 0.5 * inv_volume * sigma_i;
    sums.stiffness += 0.5 * inv_volume * stiff_i;
  }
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
