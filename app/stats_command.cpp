// SPDX-License-Identifier: MIT
#include "stats_command.hpp"

#include <cstdio>
#include <fstream>
#include <memory>

#include "communicator.hpp"
#include "dem/dem_system.hpp"
#include "h5md_file.hpp"
#include "job.hpp"
#include "mpi_domain.hpp"
#include "partition.hpp"
#include "statistics_report.hpp"
#include "text_file.hpp"

namespace phistar::app {

int stats_command(const std::string& state_path, const std::string& json_path) {
  const auto comm = decomposition::Communicator::world();
  const bool root = comm.rank() == 0;
  io::StateFile f;
  engine::dem::DemOptions options;
  std::string job_text;
  std::int32_t status = 0;
  std::array<double, 3> edges{0, 0, 0};
  std::array<double, 3> rate{0, 0, 0};
  double level = 0.0;
  bool seed = false;
  if (root) {
    try {
      f = io::read_state_file(state_path);
      if (!f.checkpoint_values.empty())
        throw std::runtime_error(state_path +
                                 ": a checkpoint, not a final state: `phistar run` continues it");
      // A seed file (a hard-sphere state) has no contacts: its order parameters still mean
      // something (crystallisation along an LS growth, docs/protocol.md §4).
      seed = f.observables.count("equilibrated") == 0;
      job_text = seed ? std::string() : f.job_text;
      if (!seed)
        options = io::parse_stored_job(job_text, state_path + ":/parameters/job").dem_options();
      edges = f.edges;
      for (int a = 0; a < 3; ++a)
        if (auto it = f.observables.find("strain_rate_" + std::to_string(a + 1));
            it != f.observables.end())
          rate[a] = it->second;
      if (!json_path.empty()) io::check_writable(json_path);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "error: %s\n", e.what());
      status = 2;
    }
  }
  comm.broadcast(std::span<std::int32_t>(&status, 1));
  if (status) return status;
  comm.broadcast(job_text);
  comm.broadcast(edges);
  comm.broadcast(rate);
  // A hard-sphere state has no contacts: the engine's default law serves (its job, e.g. that of
  // `phistar seed`, need not have a [dem] table).
  if (!root && !job_text.empty())
    options = io::parse_stored_job(job_text, state_path + ":/parameters/job").dem_options();
  options.initial_velocity_scale = 1.0;  // the stored velocities as they are
  // The forces at the stiffness the state was left at (a stiffness continuation cut short by the
  // cap ends softer than the job's κ), without a continuation of its own.
  if (auto it = f.observables.find("stiffness_level"); root && it != f.observables.end())
    level = it->second;
  comm.broadcast(std::span<double>(&level, 1));
  if (level > 0.0) options.law = options.law.at_level(level);
  options.continuation_start = 0.0;
  auto partition = std::make_shared<decomposition::RankGrid>(
      decomposition::RankGrid::dims_for(comm.size(), edges));
  decomposition::MpiDomain domain(comm, partition);
  engine::dem::DemSystem dem(f.state, options, domain, edges);
  dem.set_strain_rate(rate);
  const engine::dem::NetworkStatistics st = dem.statistics();
  if (!root) return 0;
  std::printf("phistar stats: %s (%zu grains, Phi = %.6f, %d rank%s)\n", state_path.c_str(),
              dem.grains(), dem.packing_fraction(), comm.size(), comm.size() > 1 ? "s" : "");
  if (seed)
    std::printf(
        "  a hard-sphere state (no /observables/equilibrated): no contacts, so only the order "
        "parameters and g(r) below mean something\n");
  print_statistics(st);
  if (!json_path.empty()) {
    const nlohmann::ordered_json j = {{"file", state_path},
                                      {"phi", dem.packing_fraction()},
                                      {"hard_sphere_state", seed},
                                      {"statistics", statistics_json(st)}};
    try {
      io::write_text_atomically(json_path, j.dump(2) + "\n");
    } catch (const std::exception& e) {
      std::fprintf(stderr, "error: %s\n", e.what());
      return 2;
    }
    std::printf("  wrote       %s\n", json_path.c_str());
  }
  return 0;
}

}  // namespace phistar::app
