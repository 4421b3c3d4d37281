// SPDX-License-Identifier: MIT
/// Checks on a hard-sphere configuration that need no dynamics: the smallest surface gap (overlap
/// test of docs/protocol.md §8) and the distances to the nearest neighbours, by a cell grid in
/// O(N).
#pragma once

#include <vector>

#include "hard_sphere_state.hpp"

namespace phistar::engine {

/// min over pairs of (|r_ij| − (d_i + d_j)/2) / d_min; +∞ for pairs farther apart than the largest
/// diameter.
double min_gap(const HardSphereState& s);

/// Centre-to-centre distances from grain i to every grain within cutoff (minimum image), ascending.
std::vector<double> neighbour_distances(const HardSphereState& s, std::size_t i, double cutoff);

}  // namespace phistar::engine
