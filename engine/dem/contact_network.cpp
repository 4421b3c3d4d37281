// SPDX-License-Identifier: MIT
#include "dem/contact_network.hpp"

namespace phistar::engine::dem {

ContactNetwork find_contact_network(const DemParticles& p, const PeriodicCell& cell,
                                    const NeighbourList& list, Domain& domain) {
  ContactNetwork net;
  const std::size_t n = p.owned;
  net.offset.assign(n + 1, 0);
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t k = list.begin(i); k < list.end(i); ++k) {
      const std::uint32_t j = list.partner(k);
      const Vec3 l = cell.separation(p.s[i], p.s[j]);
      const double contact = p.radius[i] + p.radius[j];
      if (l[0] * l[0] + l[1] * l[1] + l[2] * l[2] < contact * contact) net.partner.push_back(j);
    }
    net.offset[i + 1] = net.partner.size();
  }
  net.rattler.assign(p.size(), 0);
  for (bool changed = true; changed;) {
    bool local = false;
    for (std::size_t i = 0; i < n; ++i) {
      if (net.rattler[i]) continue;
      int degree = 0;
      for (std::size_t k = net.begin(i); k < net.end(i); ++k)
        degree += !net.rattler[net.partner[k]];
      if (degree < 4) net.rattler[i] = 1, local = true;
    }
    domain.forward(net.rattler);
    changed = domain.any(local);
  }
  return net;
}

}  // namespace phistar::engine::dem
