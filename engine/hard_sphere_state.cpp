// SPDX-License-Identifier: MIT
#include "hard_sphere_state.hpp"

#include <algorithm>
#include <numbers>

namespace phistar::engine {

double HardSphereState::packing_fraction() const {
  double v = 0.0;
  for (double d : diameter) v += d * d * d;
  return v * std::numbers::pi / 6.0 / (box * box * box);
}

std::vector<double> HardSphereState::masses(MassLaw law) const {
  if (diameter.empty()) return {};  // a rank that starts with no grains
  if (law == MassLaw::equal) return std::vector<double>(diameter.size(), 1.0);
  const double dmin = *std::min_element(diameter.begin(), diameter.end());
  std::vector<double> m(diameter.size());
  for (std::size_t i = 0; i < m.size(); ++i) {
    const double r = diameter[i] / dmin;
    m[i] = r * r * r;
  }
  return m;
}

void HardSphereState::scale_lengths(double f) {
  box *= f;
  for (auto& p : position)
    for (double& c : p) c *= f;
  for (double& d : diameter) d *= f;
}

}  // namespace phistar::engine
