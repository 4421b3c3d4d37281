// SPDX-License-Identifier: MIT
#include "dem/equilibrium_criteria.hpp"

#include <cmath>

namespace phistar::engine::dem {

bool meets(const EquilibriumTolerances& tol, const EquilibriumCheck& c) {
  return c.max_force < tol.force && c.stress_error < tol.stress &&
         c.kinetic_per_grain < tol.kinetic && c.phi_drift < tol.phi_drift;
}

double PhiDriftWindow::record(double t, double phi) {
  history_.emplace_back(t, phi);
  while (history_.size() > 2 && history_[1].first <= t - window_) history_.pop_front();
  return history_.front().first <= t - window_ ? std::abs(phi - history_.front().second) : INFINITY;
}

}  // namespace phistar::engine::dem
