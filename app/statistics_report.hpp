// SPDX-License-Identifier: MIT
/// How the contact-network statistics of a final state are reported: a JSON block for result.json,
/// scalar observables for the H5MD file, and a few summary lines on stdout. Species are labelled
/// from 1 (smallest), so "z_12" is the mean number of contacts of a small grain with large ones, as
/// in the paper.
#pragma once

#include <map>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "dem/statistics.hpp"

namespace phistar::app {

nlohmann::ordered_json statistics_json(const engine::dem::NetworkStatistics& st);
/// z_ij, x0_i, F_ij, F2_ij, F_rms_over_mean_ij, contacts, isostatic_excess, fabric_deviator_norm,
/// q6, crystal_like_fraction as H5MD observables (z* is written by the run as coordination_star).
std::map<std::string, double> statistics_observables(const engine::dem::NetworkStatistics& st);
void print_statistics(const engine::dem::NetworkStatistics& st);
/// The statistics' columns of series.csv, from a statistics_json block: z_star, then x0, z, F, F2
/// and F_rms_over_mean per species or family ("F_12"), q6 and crystal_like_fraction.
std::vector<std::pair<std::string, double>> statistics_series_columns(
    const nlohmann::ordered_json& statistics);

}  // namespace phistar::app
