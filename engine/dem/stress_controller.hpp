// SPDX-License-Identifier: MIT
/// How the periodic cell's lengths move (docs/protocol.md §3): along each axis either toward a
/// prescribed stress (the controller) or at a prescribed strain rate. Units of the DEM stage: the
/// stress scale P = 1, τ = sqrt(m_min / (d_min P)).
///
/// Controller, for the stress-controlled axes: ε̇_a = (e_a + Γ_a ε̇_a^old) / (C_a τ + Γ_a), capped at
/// ±max_strain_rate, where e_a = σ_aa − σ*_a is the stress error, C_a the network's affine
/// stiffness along a and Γ_a its affine viscosity (the dashpots' stress per unit strain rate).
/// Dividing by C makes the error relax in about τ whatever the contact stiffness — no per-run
/// tuning. The stress was computed at the old rate and holds the dashpots' response −Γ ε̇^old: taken
/// out and put back at the new rate (implicitly), else the loop ε̇ → σ → ε̇ has gain −Γ/(C τ) and
/// chatters between the caps when large-grain contacts dominate. With a separate τ_s for the shape,
/// the error's mean over the stress-controlled axes relaxes on τ and each axis's departure from it
/// on τ_s. Without contacts (C = 0) an axis moves at the cap toward its target.
#pragma once

#include <Eigen/Dense>

#include <array>

#include "dem/periodic_cell.hpp"

namespace phistar::engine::dem {

enum class AxisMode { stress, strain_rate };

/// What drives one axis of the cell: a stress σ_aa (in units of P) or a strain rate ε̇_a (1/τ).
struct AxisTarget {
  AxisMode mode = AxisMode::stress;
  double value = 1.0;
  bool operator==(const AxisTarget&) const = default;
};
using AxisTargets = std::array<AxisTarget, 3>;

/// Three stress-controlled axes at these stresses.
AxisTargets stress_targets(const Vec3& stress);

class StressController {
 public:
  StressController(double relaxation_time, double max_strain_rate)
      : relaxation_time_(relaxation_time), max_strain_rate_(max_strain_rate) {}

  void set_targets(const AxisTargets& targets) { targets_ = targets; }
  const AxisTargets& targets() const { return targets_; }
  double relaxation_time() const { return relaxation_time_; }

  /// The strain rates of the next step from this step's stress (computed at the strain rates
  /// `current`), the affine stiffness and viscosity along each axis and the shape's τ_s (equal to
  /// the relaxation time: the single-τ controller).
  Vec3 strain_rates(const Eigen::Matrix3d& stress, const Eigen::Vector3d& stiffness,
                    const Eigen::Vector3d& viscosity, const Vec3& current,
                    double shape_relaxation_time) const;

  /// max |σ_aa / σ*_a − 1| over the stress-controlled axes (0 when there is none).
  double stress_error(const Eigen::Matrix3d& stress) const;

 private:
  double relaxation_time_, max_strain_rate_;
  AxisTargets targets_{};
};

}  // namespace phistar::engine::dem
