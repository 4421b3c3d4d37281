// SPDX-License-Identifier: MIT
/// DEM throughput (issue #3 benchmark), in particle-steps per second, under `mpirun -np K` or
/// alone. Configuration: the dense binary packing of the issue — N = 2916, p = 0.5, D/d = 3, LS
/// seed to Φ = 0.68, then
/// `--warmup` DEM steps under the pressure controller (κ = 1e4, linear, critical damping) so that
/// the grains are in contact — optionally replicated a×b×c times before the DEM (`--replicate 2 2
/// 3` gives N = 34 992). Then the cell is held fixed and `--steps` steps are timed (wall clock,
/// rank 0, after a barrier-like reduction).
/// `--lammps-data FILE` writes the timed starting configuration (atom_style sphere, with
/// velocities) so that bench/lammps/ can run LAMMPS on exactly the same grains. Also times the
/// contact statistics of the final state (DemSystem::statistics), in units of steps.
/// `--chunks C` times the steps in C parts between barriers and also prints the best, median and
/// worst part's rate (on a shared machine the best part is the least disturbed). Usage: bench_dem
/// [--replicate a b c] [--warmup W] [--steps S] [--kappa K] [--metis] [--lammps-data FILE]
///                  [--skin D] [--active-skin D]   (DemOptions::skin, active_skin; statistics
///                  skipped below skin 0.2)
///                  [--chunks C]
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <fstream>
#include <memory>
#include <numbers>
#include <string>

#include "communicator.hpp"
#include "dem/dem_system.hpp"
#include "gather.hpp"
#include "ls/seeding.hpp"
#include "metis_partition.hpp"
#include "mpi_domain.hpp"
#include "partition.hpp"

using namespace phistar;

namespace {
/// a×b×c copies of a state whose cell is `L` (real positions), with fresh ids.
engine::HardSphereState replicate(const engine::HardSphereState& s, const engine::Vec3& L,
                                  std::array<int, 3> r) {
  engine::HardSphereState out;
  std::int64_t id = 0;
  for (int a = 0; a < r[0]; ++a)
    for (int b = 0; b < r[1]; ++b)
      for (int c = 0; c < r[2]; ++c)
        for (std::size_t i = 0; i < s.size(); ++i) {
          out.position.push_back({s.position[i][0] + a * L[0], s.position[i][1] + b * L[1],
                                  s.position[i][2] + c * L[2]});
          out.velocity.push_back(s.velocity[i]);
          out.diameter.push_back(s.diameter[i]);
          out.species.push_back(s.species[i]);
          out.id.push_back(id++);
        }
  return out;
}

void write_lammps_data(const std::string& path, const engine::HardSphereState& s,
                       const engine::Vec3& L) {
  std::ofstream out(path);
  out.precision(17);
  out << "phistar bench_dem configuration (d_min = 1, m = d^3, P = 1 units)\n\n"
      << s.size() << " atoms\n2 atom types\n\n";
  out << "0 " << L[0] << " xlo xhi\n0 " << L[1] << " ylo yhi\n0 " << L[2]
      << " zlo zhi\n\nAtoms # sphere\n\n";
  const double density = 6.0 / std::numbers::pi;  // m = ρ π d³ / 6 = d³
  for (std::size_t i = 0; i < s.size(); ++i)
    out << s.id[i] + 1 << ' ' << s.species[i] + 1 << ' ' << s.diameter[i] << ' ' << density << ' '
        << s.position[i][0] << ' ' << s.position[i][1] << ' ' << s.position[i][2] << '\n';
  out << "\nVelocities\n\n";
  for (std::size_t i = 0; i < s.size(); ++i)
    out << s.id[i] + 1 << ' ' << s.velocity[i][0] << ' ' << s.velocity[i][1] << ' '
        << s.velocity[i][2] << " 0 0 0\n";
}
}  // namespace

int main(int argc, char** argv) {
  decomposition::MpiSession mpi(&argc, &argv);
  const auto comm = decomposition::Communicator::world();
  std::array<int, 3> rep{1, 1, 1};
  long warmup = 20000, steps = 5000, chunks = 1;
  double kappa = 1e4, skin = engine::dem::DemOptions{}.skin,
         active_skin = engine::dem::DemOptions{}.active_skin;
  bool metis = false;
  std::string lammps;
  for (int k = 1; k < argc; ++k) {
    const std::string a = argv[k];
    if (a == "--replicate" && k + 3 < argc)
      rep = {std::atoi(argv[k + 1]), std::atoi(argv[k + 2]), std::atoi(argv[k + 3])}, k += 3;
    else if (a == "--warmup" && k + 1 < argc)
      warmup = std::atol(argv[++k]);
    else if (a == "--steps" && k + 1 < argc)
      steps = std::atol(argv[++k]);
    else if (a == "--chunks" && k + 1 < argc)
      chunks = std::max(1L, std::atol(argv[++k]));
    else if (a == "--kappa" && k + 1 < argc)
      kappa = std::atof(argv[++k]);
    else if (a == "--metis")
      metis = true;
    else if (a == "--skin" && k + 1 < argc)
      skin = std::atof(argv[++k]);
    else if (a == "--active-skin" && k + 1 < argc)
      active_skin = std::atof(argv[++k]);
    else if (a == "--lammps-data" && k + 1 < argc)
      lammps = argv[++k];
    else {
      if (comm.rank() == 0)
        std::fprintf(stderr,
                     "usage: bench_dem [--replicate a b c] [--warmup W] [--steps S] [--kappa K] "
                     "[--metis] [--lammps-data FILE] [--skin D] [--active-skin D] [--chunks C]\n");
      return 2;
    }
  }
  engine::HardSphereState seed;
  if (comm.rank() == 0) {
    engine::SeedSpec spec;
    spec.composition = engine::binary_composition(2916, 3.0, 0.5);
    spec.phi0 = 0.05, spec.phi1 = 0.68, spec.growth_rate = 0.05;
    seed = engine::run_seeding(spec).state;
  }
  engine::dem::DemOptions options;
  options.law = options.law.at_level(kappa);
  options.skin = skin, options.active_skin = active_skin;
  options.initial_velocity_scale = 0.1;
  auto partition_for =
      [&](const engine::Vec3& lengths,
          const engine::HardSphereState& state) -> std::shared_ptr<const decomposition::Partition> {
    if (!metis)
      return std::make_shared<decomposition::RankGrid>(
          decomposition::RankGrid::dims_for(comm.size(), lengths));
    const auto blocks = decomposition::block_grid(lengths, 3.0 + options.skin);
    std::vector<std::int32_t> owners(static_cast<std::size_t>(blocks[0]) * blocks[1] * blocks[2]);
    if (comm.rank() == 0) {
      engine::HardSphereState unit =
          state;  // block_work bins in a cubic box: use reduced positions
      for (auto& p : unit.position) p = {p[0] / lengths[0], p[1] / lengths[1], p[2] / lengths[2]};
      unit.box = 1.0;
      const auto part = decomposition::metis_partition(
          blocks, decomposition::block_work(unit, blocks), comm.size());
      std::copy(part.owners().begin(), part.owners().end(), owners.begin());
    }
    comm.broadcast(owners);
    return std::make_shared<decomposition::BlockPartition>(
        blocks, std::vector<int>(owners.begin(), owners.end()), comm.size());
  };
  // Warm-up into contact on the N = 2916 cell, then the (replicated) timed system in a fixed cell.
  std::array<double, 1> box{seed.box};
  comm.broadcast(box);
  engine::HardSphereState packed;
  engine::Vec3 cell0{};
  {
    decomposition::MpiDomain domain(comm, partition_for({box[0], box[0], box[0]}, seed));
    engine::dem::DemSystem warm(seed, options, domain);
    for (long k = 0; k < warmup; ++k) warm.step();
    packed = decomposition::gather_state(comm, warm);
    cell0 = warm.cell().length;
  }
  const engine::Vec3 lengths{cell0[0] * rep[0], cell0[1] * rep[1], cell0[2] * rep[2]};
  if (comm.rank() == 0) packed = replicate(packed, cell0, rep);
  options.initial_velocity_scale = 1.0;  // keep the warm-up's velocities
  const auto partition = partition_for(lengths, packed);
  decomposition::MpiDomain domain(comm, partition);
  engine::dem::DemSystem dem(packed, options, domain, lengths);
  packed = {};
  dem.fix_cell(true);
  if (!lammps.empty()) {
    const auto all = decomposition::gather_state(comm, dem);
    if (comm.rank() == 0) write_lammps_data(lammps, all, dem.cell().length);
  }
  const auto builds0 = dem.neighbours().builds(), sorts0 = dem.neighbours().activations();
  const auto measures0 = dem.neighbours().measures();
  comm.barrier();
  const auto t0 = std::chrono::steady_clock::now();
  const std::clock_t c0 = std::clock();
  // The timed steps in `chunks` parts, each timed between barriers: on a noisy machine the best
  // part estimates what the code can do, the median what a run gets (the whole run's rate is
  // printed as before).
  std::vector<double> chunk_rate;
  for (long c = 0; c < chunks; ++c) {
    const long n = steps / chunks + (c < steps % chunks ? 1 : 0);
    const auto c_start = std::chrono::steady_clock::now();
    for (long k = 0; k < n; ++k) dem.step();
    if (chunks > 1) comm.barrier();
    const double t =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - c_start).count();
    chunk_rate.push_back(static_cast<double>(dem.grains()) * static_cast<double>(n) / t);
  }
  const double cpu = static_cast<double>(std::clock() - c0) /
                     CLOCKS_PER_SEC;  // rank 0's CPU time: less noisy on a shared machine
  comm.barrier();
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const auto pairs = comm.sum(static_cast<std::int64_t>(dem.neighbours().pairs()));
  const auto active = comm.sum(static_cast<std::int64_t>(dem.neighbours().active().entry.size()));
  const auto ghosts =
      comm.sum(static_cast<std::int64_t>(dem.particles().size() - dem.particles().owned));
  // Load balance: the pair slots each rank computes (its owned pairs and those with a ghost a), max
  // over mean.
  const auto slots = static_cast<double>(dem.neighbours().active().size());
  const double imbalance =
      comm.max(slots) /
      (static_cast<double>(comm.sum(static_cast<std::int64_t>(slots))) / comm.size());
  // Cost of the final-state statistics (issue #4: < 5 % of the DEM run that made the state).
  comm.barrier();
  const auto s0 = std::chrono::steady_clock::now();
  const auto stats = skin >= 0.2 ? dem.statistics() : engine::dem::NetworkStatistics{};
  comm.barrier();
  const double stats_wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - s0).count();
  if (comm.rank() == 0 && skin >= 0.2)  // the bond order needs lists of skin ≥ 0.2
    std::printf("statistics: %.3f s = the cost of %.0f steps (z* = %.3f, Q6 = %.4f)\n", stats_wall,
                stats_wall / (wall / static_cast<double>(steps)), stats.z_star(), stats.order.q6);
  if (comm.rank() == 0 && chunks > 1) {
    std::sort(chunk_rate.begin(), chunk_rate.end());
    std::printf("chunks: %ld of ~%ld steps, particle-steps/s best %.3e median %.3e worst %.3e\n",
                chunks, steps / chunks, chunk_rate.back(), chunk_rate[chunk_rate.size() / 2],
                chunk_rate.front());
  }
  if (comm.rank() == 0)
    std::printf(
        "bench_dem N=%zu ranks=%d (%s) kappa=%g phi=%.4f steps=%ld wall=%.3f s  %.3e "
        "particle-steps/s  "
        "(%.3e per rank)  cpu=%.3f s (rank 0: %.3e per CPU-second)  list entries/grain %.1f "
        "(active %.1f)  "
        "ghosts/grain %.2f  pair slots max/mean %.3f  rebuilds %llu  active re-sorts %llu  "
        "displacement passes %llu\n",
        dem.grains(), comm.size(), partition->describe().c_str(), kappa, dem.packing_fraction(),
        steps, wall, static_cast<double>(dem.grains()) * steps / wall,
        static_cast<double>(dem.grains()) * steps / wall / comm.size(), cpu,
        static_cast<double>(dem.particles().owned) * steps / cpu,
        static_cast<double>(pairs) / dem.grains(), static_cast<double>(active) / dem.grains(),
        static_cast<double>(ghosts) / dem.grains(), imbalance,
        static_cast<unsigned long long>(dem.neighbours().builds() - builds0),
        static_cast<unsigned long long>(dem.neighbours().activations() - sorts0),
        static_cast<unsigned long long>(dem.neighbours().measures() - measures0));
  return 0;
}
