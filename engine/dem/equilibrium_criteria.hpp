// SPDX-License-Identifier: MIT
/// The equilibrium criteria of the DEM stage (docs/protocol.md §3), in the units of the stage
/// (stress scale P = 1, d_min = 1, m_min = 1): the largest net force on a non-rattler below
/// force_tolerance · P⟨d⟩², every stress-controlled diagonal stress within stress_tolerance of its
/// target, the kinetic energy per grain below kinetic_tolerance · P d³, and Φ moved by less than
/// phi_drift_tolerance over the last phi_drift_window τ. The values come from the whole system
/// (DemSystem::check, over every rank); the verdict and the drift window are plain data here.
#pragma once

#include <cstddef>
#include <deque>
#include <utility>
#include <vector>

namespace phistar::engine::dem {

/// Which net force on a grain the force criterion bounds (force_balance.hpp).
enum class ForceCriterion {
  total,    ///< the dynamics' net force, the contact dashpots included
  elastic,  ///< the contact forces at zero overlap rate alone: a static equilibrium
};

struct EquilibriumTolerances {
  double force = 1e-4;      ///< max |net force| on a non-rattler / (P ⟨d⟩²)
  double stress = 1e-4;     ///< max |σ_aa / σ*_a − 1|
  double kinetic = 1e-8;    ///< kinetic energy per grain / (P d³)
  double phi_drift = 1e-5;  ///< |ΔΦ| over the last drift window
};

/// What one check of the criteria found.
struct EquilibriumCheck {
  double max_force = 0.0;     ///< over non-rattlers, in P⟨d⟩²
  double stress_error = 0.0;  ///< max_a |σ_aa / σ*_a − 1| over the stress-controlled axes
  double kinetic_per_grain = 0.0;
  double phi_drift = 0.0;  ///< over the window (infinite until a full window has run)
  std::size_t rattlers = 0;
  std::size_t contacts = 0;  ///< force-carrying contacts between non-rattlers
  double max_overlap = 0.0;  ///< largest overlap h / (smaller radius of the pair)
  bool equilibrated = false;
};

/// Whether every criterion holds (strictly below its tolerance).
bool meets(const EquilibriumTolerances& tol, const EquilibriumCheck& c);

/// Φ at each check over the last window: the drift is |Φ(t) − Φ(t0)| with t0 the latest check at
/// least a window before t, kept as the only point before the window (infinite until there is one).
class PhiDriftWindow {
 public:
  explicit PhiDriftWindow(double window) : window_(window) {}
  /// Records Φ at time t (after every earlier record) and returns the drift.
  double record(double t, double phi);
  /// Forgets the history (a new stiffness stage: Φ moves as the stiffer network expands).
  void clear() { history_.clear(); }
  std::vector<std::pair<double, double>> history() const {
    return {history_.begin(), history_.end()};
  }
  void restore(const std::vector<std::pair<double, double>>& h) {
    history_.assign(h.begin(), h.end());
  }
  double window() const { return window_; }

 private:
  double window_;
  std::deque<std::pair<double, double>> history_;  ///< (time, Φ) at each check
};

}  // namespace phistar::engine::dem
