// SPDX-License-Identifier: MIT
// Test configurations shared by serial and MPI tests.
#pragma once

#include <numbers>
#include <random>

#include "hard_sphere_state.hpp"
#include "ls/placement.hpp"

namespace phistar::testing {

/// FCC of 864 unit spheres at contact with 45 % of the grains deleted at random (seed 5): degrees
/// 0–12 once the cell is shrunk a little, so rattler removal cascades. The same on every rank.
inline engine::HardSphereState diluted_fcc() {
  using namespace engine;
  const HardSphereState fcc =
      place_fcc(binary_composition(864, 3.0, 0.0), std::numbers::pi / (3.0 * std::numbers::sqrt2));
  HardSphereState out;
  out.box = fcc.box;
  std::mt19937_64 rng(5);
  for (std::size_t i = 0; i < fcc.size(); ++i)
    if (std::uniform_real_distribution<double>(0, 1)(rng) > 0.45) {
      out.position.push_back(fcc.position[i]), out.velocity.push_back({0, 0, 0});
      out.diameter.push_back(1.0), out.species.push_back(0), out.id.push_back(fcc.id[i]);
    }
  return out;
}

}  // namespace phistar::testing
