// SPDX-License-Identifier: MIT
/// The lines `phistar run` prints while a sample runs (rank 0 only): the header with the code's
/// provenance, the DEM set-up, a line per progress interval with the quantities a user watches,
/// the settling and stiffness events, checkpoints and the result.
#pragma once

#include <chrono>
#include <cstdint>
#include <string>

#include "dem/dem_system.hpp"
#include "job.hpp"
#include "partition.hpp"

namespace phistar::app {

/// "phistar run: NAME (sample k, R ranks; phistar 0.1.0, git …)" and, when continuing, where from.
void print_sample_header(const io::Job& job, std::uint64_t sample, int ranks,
                         const std::string& continued_from, const engine::dem::DemSystem* restored);

/// The DEM stage's settings: law, κ (and continuation), dt, the controller's τ, the partition.
void print_dem_setup(const io::Job& job, const engine::dem::DemSystem& dem,
                     const decomposition::Partition& partition);

/// Watches a running DemSystem between progress intervals and prints what changed.
class ProgressReport {
 public:
  ProgressReport(const io::Job& job, const engine::dem::DemSystem& dem);
  /// After a run_until: the settling and stiffness events since the last call, then the line of
  /// Φ, the criteria and the time.
  void after_interval(const engine::dem::DemSystem& dem, const engine::dem::EquilibriumCheck& c);
  /// Between intervals (a step observer): the same line, with the last check's criteria, once
  /// `[output] progress_seconds` have passed without a line — a long interval still shows life.
  void heartbeat(const engine::dem::DemSystem& dem);

 private:
  void line(const engine::dem::DemSystem& dem, const engine::dem::EquilibriumCheck& c);

  const io::Job& job_;
  std::chrono::steady_clock::time_point start_, last_line_;
  double tau0_;
  bool settling_;
  std::size_t stages_;
};

}  // namespace phistar::app
