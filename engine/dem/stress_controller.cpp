// SPDX-License-Identifier: MIT
#include "dem/stress_controller.hpp"

#include <algorithm>
#include <cmath>

namespace phistar::engine::dem {

AxisTargets stress_targets(const Vec3& stress) {
  AxisTargets t;
  for (int a = 0; a < 3; ++a) t[a] = {AxisMode::stress, stress[a]};
  return t;
}

Vec3 StressController::strain_rates(const Eigen::Matrix3d& stress, const Eigen::Vector3d& stiffness,
                                    const Eigen::Vector3d& viscosity, const Vec3& current,
                                    double shape_relaxation_time) const {
  const double tau_mean = relaxation_time_, tau_shape = shape_relaxation_time;
  // errors; with the dashpots' response taken out; its mean over the stress-controlled axes
  double error[3], held[3], mean = 0.0;
  int controlled = 0;
  for (int a = 0; a < 3; ++a) controlled += targets_[a].mode == AxisMode::stress;
  for (int a = 0; a < 3; ++a) {
    if (targets_[a].mode != AxisMode::stress) continue;
    error[a] = stress(a, a) - targets_[a].value;
    held[a] = error[a] + viscosity[a] * current[a];
    mean += held[a] / static_cast<double>(controlled);
  }
  Vec3 rates;
  for (int a = 0; a < 3; ++a) {
    if (targets_[a].mode == AxisMode::strain_rate) {
      rates[a] = targets_[a].value;
      continue;
    }
    const double c = stiffness[a], gamma = viscosity[a];
    // One τ for both parts: the single-τ expression, which a split with τ_s = τ rounds otherwise.
    double rate = !(c > 0.0) ? (error[a] > 0.0 ? 1.0 : -1.0)
                  : tau_shape == tau_mean
                      ? held[a] / (c * tau_mean + gamma)
                      : mean / (c * tau_mean + gamma) + (held[a] - mean) / (c * tau_shape + gamma);
    rates[a] = std::clamp(rate, -max_strain_rate_, max_strain_rate_);
  }
  return rates;
}

double StressController::stress_error(const Eigen::Matrix3d& stress) const {
  double worst = 0.0;
  for (int a = 0; a < 3; ++a)
    if (targets_[a].mode == AxisMode::stress)
      worst = std::max(worst, std::abs(stress(a, a) / targets_[a].value - 1.0));
  return worst;
}

}  // namespace phistar::engine::dem
