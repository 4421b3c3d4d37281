// SPDX-License-Identifier: MIT
#include "dem/force_balance.hpp"

#include <algorithm>
#include <cmath>

namespace phistar::engine::dem {

double max_elastic_imbalance(const DemParticles& p, const PeriodicCell& cell,
                             const ContactNetwork& net, const ContactLaw& law) {
  double worst = 0.0;
  for (std::size_t i = 0; i < p.owned; ++i) {
    if (net.rattler[i]) continue;
    Vec3 sum{0.0, 0.0, 0.0};
    for (std::size_t k = net.begin(i); k < net.end(i); ++k) {
      const std::uint32_t j = net.partner[k];
      const Vec3 l = cell.separation(p.s[i], p.s[j]);  // from i to j
      const double dist = std::sqrt(l[0] * l[0] + l[1] * l[1] + l[2] * l[2]);
      const double h = p.radius[i] + p.radius[j] - dist;
      if (h <= 0.0) continue;
      const double r_eff = p.radius[i] * p.radius[j] / (p.radius[i] + p.radius[j]);
      const double f = law.force(h, 0.0, 1.0, r_eff);         // (no rate: the mass does not enter)
      for (int a = 0; a < 3; ++a) sum[a] -= f * l[a] / dist;  // pushes i away from j
    }
    worst = std::max(worst, std::sqrt(sum[0] * sum[0] + sum[1] * sum[1] + sum[2] * sum[2]));
  }
  return worst;
}

}  // namespace phistar::engine::dem
