// SPDX-License-Identifier: MIT
#include "run_command.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <optional>
#include <span>
#include <sstream>
#include <vector>

#include <nlohmann/json.hpp>

#include "checkpoint.hpp"
#include "communicator.hpp"
#include "dem/dem_system.hpp"
#include "h5md_file.hpp"
#include "job.hpp"
#include "job_error.hpp"
#include "metis_partition.hpp"
#include "mpi_domain.hpp"
#include "partition.hpp"
#include "seed_command.hpp"
#include "state_output.hpp"
#include "statistics_report.hpp"
#include "text_file.hpp"
#include "xdmf.hpp"

namespace phistar::app {

namespace {
constexpr int kBadInput = 2, kNotEquilibrated = 3;
namespace fs = std::filesystem;

/// The partition of the job's choice for a cell of these lengths. METIS weights come from every
/// rank's share of the grains (`mine`: reduced positions in a unit box) and are summed; METIS runs
/// on rank 0 only (its result must be the same everywhere) and is broadcast. The partition decides
/// the speed, never the results.
std::shared_ptr<const decomposition::Partition> make_partition(
    const io::Job& job, const decomposition::Communicator& comm, const engine::Vec3& lengths,
    double max_diameter, const engine::HardSphereState& mine, double min_diameter) {
  if (job.dem.partition == "grid")
    return std::make_shared<decomposition::RankGrid>(
        decomposition::RankGrid::dims_for(comm.size(), lengths));
  const auto blocks = decomposition::block_grid(lengths, max_diameter + job.dem.options.skin);
  std::vector<std::int64_t> work = decomposition::block_work(mine, blocks, min_diameter);
  comm.sum(std::span<std::int64_t>(work));
  std::vector<std::int32_t> owners(work.size(), 0);
  std::int32_t failed = 0;
  if (comm.rank() == 0) {
    try {
      const auto part = decomposition::metis_partition(blocks, work, comm.size());
      std::copy(part.owners().begin(), part.owners().end(), owners.begin());
    } catch (const std::exception& e) {
      std::fprintf(stderr, "error: %s\n", e.what());
      failed = 1;
    }
  }
  comm.broadcast(std::span<std::int32_t>(&failed, 1));
  if (failed) throw std::runtime_error("no partition");
  comm.broadcast(owners);
  return std::make_shared<decomposition::BlockPartition>(
      blocks, std::vector<int>(owners.begin(), owners.end()), comm.size());
}

/// Rank 0's status, on every rank.
int shared_status(const decomposition::Communicator& comm, int status) {
  std::int32_t s = status;
  comm.broadcast(std::span<std::int32_t>(&s, 1));
  return s;
}

/// The diagnostic of a run that blew up (a non-finite state, or an overlap beyond the smaller
/// radius): the offending grains and pairs of this rank go to dir/failure-rank-R.txt (no collective
/// call: after a non-finite value the other ranks are waiting in a reduction); checkpoints are
/// kept.
void report_blow_up(const fs::path& dir, const decomposition::Communicator& comm,
                    const engine::dem::DemSystem& dem, const char* what, const std::string& pairs) {
  const fs::path path = dir / ("failure-rank-" + std::to_string(comm.rank()) + ".txt");
  std::ofstream out(path);
  out << "phistar run: the DEM stage blew up near step " << dem.steps() << " (tau " << dem.time()
      << "): " << what << "\nnon-finite grains owned by rank " << comm.rank() << ":\n"
      << engine::dem::non_finite_report(dem.particles())
      << "pairs overlapping by more than the smaller radius:\n"
      << pairs;
  std::fprintf(
      stderr,
      "error (rank %d): %s near step %llu; the offending grains are listed in %s; the sample's "
      "checkpoints are kept\n",
      comm.rank(), what, static_cast<unsigned long long>(dem.steps()), path.c_str());
}

/// " (continuation from 1000 by 10x)" when the compaction starts softer than the job's κ
/// (DemOptions::continuation_start).
std::string continuation_text(const engine::dem::DemSystem& dem,
                              const engine::dem::DemOptions& options) {
  if (dem.stiffness_stages().front().level == options.law.level()) return "";
  char text[96];
  std::snprintf(text, sizeof text, " (continuation from %g by %gx)",
                dem.stiffness_stages().front().level, options.continuation_factor);
  return text;
}

/// The continuation's stages for result.json: κ and where each began.
nlohmann::ordered_json stages_json(const engine::dem::DemSystem& dem) {
  nlohmann::ordered_json out = nlohmann::ordered_json::array();
  for (const auto& st : dem.stiffness_stages())
    out.push_back({{"kappa", st.level}, {"from_tau", st.time}, {"from_step", st.steps}});
  return out;
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

/// One sample: seeding (rank 0) and scatter — or the latest valid checkpoint of the sample —, DEM
/// to equilibrium with checkpoints, statistics, outputs in `dir` (written by all ranks together).
/// Collective. Returns 0 (equilibrated), 3 (time cap), 2 (bad input) or 1; `result` (rank 0) is
/// what result.json holds.
int run_sample(const io::Job& job, const engine::dem::DemOptions& options, const fs::path& dir,
               std::uint64_t sample, const decomposition::Communicator& comm,
               nlohmann::ordered_json& result) {
  const auto wall0 = std::chrono::steady_clock::now();
  const bool root = comm.rank() == 0;
  int status = 0;
  std::optional<Restart> restart = find_checkpoint(dir, comm, job, sample);
  engine::SeedReport seed;
  SeedSummary summary;
  double wall_before = 0.0;
  if (!restart) {  // the serial LS stage on rank 0
    if (root) {
      status = seed_stage(job, sample, seed);
      if (status == 0) {
        std::printf("phistar run: %s (sample %llu, %d rank%s)\n", job.name.c_str(),
                    static_cast<unsigned long long>(sample), comm.size(),
                    comm.size() > 1 ? "s" : "");
        print_seed_summary(job, seed);
      }
    }
    if ((status = shared_status(comm, status)) != 0) return status;
    summary = {seed.packing_fraction, seed.collisions_per_particle, seed.growth_rate};
  } else {
    summary = restart->seed;
    wall_before = restart->wall_seconds;
    if (root)
      std::printf(
          "phistar run: %s (sample %llu, %d rank%s): continuing from %s (tau %.1f, %llu steps)\n",
          job.name.c_str(), static_cast<unsigned long long>(sample), comm.size(),
          comm.size() > 1 ? "s" : "", fs::path(restart->file).filename().c_str(),
          restart->snapshot.time, static_cast<unsigned long long>(restart->snapshot.steps));
  }

  // The partition, from this rank's share of the grains (all on rank 0 after seeding; a gid block
  // after a restart).
  engine::HardSphereState mine;
  engine::Vec3 lengths{seed.state.box, seed.state.box, seed.state.box};
  if (restart) {
    lengths = restart->snapshot.cell.length;
    mine.box = 1.0;
    for (const auto& g : restart->snapshot.grains)
      mine.position.push_back(g.s), mine.diameter.push_back(2.0 * g.radius);
  } else if (root) {
    mine.box = seed.state.box, mine.position = seed.state.position,
    mine.diameter = seed.state.diameter;
  }
  comm.broadcast(lengths);
  double d_max = 0.0, d_min = INFINITY;
  for (double d : mine.diameter) d_max = std::max(d_max, d), d_min = std::min(d_min, d);
  d_max = comm.max(d_max), d_min = comm.min(d_min);
  std::shared_ptr<const decomposition::Partition> partition;
  try {
    partition = make_partition(job, comm, lengths, d_max, mine, d_min);
  } catch (const std::exception&) {
    return 1;
  }
  mine = {};
  decomposition::MpiDomain domain(comm, partition);
  std::optional<engine::dem::DemSystem> system;
  try {
    if (restart)
      system.emplace(restart->snapshot, options, domain);
    else
      system.emplace(seed.state, options, domain);
  } catch (const std::invalid_argument&
               e) {  // thrown on every rank alike (global quantities): a job problem
    if (root) std::fprintf(stderr, "error: %s: %s\n", job.file.c_str(), e.what());
    return kBadInput;
  }
  engine::dem::DemSystem& dem = *system;
  seed.state = {};  // scattered: rank 0 no longer needs the whole state
  restart.reset();
  const double interval = job.dem.progress_interval, cap = job.dem.max_time;
  if (root) {
    const std::string stages = continuation_text(dem, options);
    std::printf(
        "  dem         %s contacts, kappa = %g%s, dt = %.3g tau, controller tau_c %g (shape "
        "%.3g%s) tau; %s; "
        "progress every %g tau, cap %g tau\n",
        options.law.model() == engine::dem::ContactModel::hertz ? "Hertz" : "linear",
        options.law.level(), stages.c_str(), dem.time_step(), options.relaxation_time,
        dem.shape_relaxation_time(options.law.level()), stages.empty() ? "" : " in the last stage",
        partition->describe().c_str(), interval, cap);
  }
  const auto dem0 = std::chrono::steady_clock::now();
  const double tau0 = dem.time();
  std::optional<TrajectoryWriter> trajectory;
  if (job.output.trajectory_steps > 0) {
    trajectory.emplace((dir / "trajectory.h5").string(), comm, dem, job.to_toml(), dem.steps() > 0);
    dem.set_step_observer(static_cast<std::uint64_t>(job.output.trajectory_steps),
                          [&] { trajectory->frame(); });
  }
  // A restart continues exactly where the checkpoint was taken: between two progress intervals,
  // after a check.
  engine::dem::EquilibriumCheck c;
  try {
    if (dem.steps() == 0) c = dem.check();
  } catch (const engine::dem::BlowUpError& e) {  // every rank alike
    report_blow_up(dir, comm, dem, e.what(), e.pairs());
    return 1;
  }
  auto last_checkpoint = std::chrono::steady_clock::now();
  std::uint64_t last_checkpoint_steps = dem.steps();
  bool settling = dem.settled_since() >= 0.0;
  std::size_t stages = dem.stiffness_stages().size();
  while (!c.equilibrated && dem.time() < cap) {
    try {
      c = dem.run_until(std::min(dem.time() + interval, cap));
    } catch (const std::overflow_error&
                 e) {  // a non-finite value reached the exact sums: this rank alone knows
      report_blow_up(dir, comm, dem, e.what(), "");
      throw;                                       // the caller aborts every rank
    } catch (const engine::dem::BlowUpError& e) {  // every rank alike
      report_blow_up(dir, comm, dem, e.what(), e.pairs());
      return 1;
    }
    const double elapsed = seconds_since(dem0);
    if (root && !settling && dem.settled_since() >= 0.0)
      std::printf(
          "  settling    Phi drift below %g over %g tau at tau %.1f: drag %g / tau on the "
          "fluctuating velocities\n",
          options.settle_drift, options.phi_drift_window, dem.settled_since(),
          options.settle_damping);
    settling = dem.settled_since() >= 0.0;
    if (root && dem.stiffness_stages().size() > stages) {
      const auto& now = dem.stiffness_stages().back();
      std::printf(
          "  stiffness   equilibrated at kappa = %g (tau %.1f, %llu steps): kappa ramps to %g over "
          "%g tau, "
          "dt to %.3g tau\n",
          dem.stiffness_stages()[dem.stiffness_stages().size() - 2].level, now.time,
          static_cast<unsigned long long>(now.steps), now.level, options.continuation_ramp,
          engine::dem::time_step(options.law.at_level(now.level), options.time_step_fraction));
    }
    stages = dem.stiffness_stages().size();
    if (root) {
      std::printf(
          "  tau %8.1f  phi %.6f  stress err %.2e  KE/grain %.2e  max force %.2e  rattlers %zu  "
          "(%.0f s; at most %.0f s more to the cap)\n",
          dem.time(), dem.packing_fraction(), c.stress_error, c.kinetic_per_grain, c.max_force,
          c.rattlers, elapsed, elapsed / (dem.time() - tau0) * (cap - dem.time()));
      std::fflush(stdout);
    }
    if (c.equilibrated || dem.time() >= cap) break;
    // Due by rank 0's clock (the ranks' clocks differ), taken by all.
    const auto& out = job.output;
    int due = (out.checkpoint_minutes > 0.0 &&
               seconds_since(last_checkpoint) >= 60.0 * out.checkpoint_minutes) ||
              (out.checkpoint_steps > 0 && dem.steps() - last_checkpoint_steps >=
                                               static_cast<std::uint64_t>(out.checkpoint_steps));
    if (shared_status(comm, due)) {
      const auto t0 = std::chrono::steady_clock::now();
      const std::string file = write_checkpoint(dir, comm, dem, job, sample, summary,
                                                wall_before + seconds_since(wall0));
      if (root) {
        std::error_code ec;
        const double mb = static_cast<double>(fs::file_size(file, ec)) / 1e6;
        std::printf("  checkpoint  at %llu steps: %s, %.2f MB in %.3f s\n",
                    static_cast<unsigned long long>(dem.steps()), fs::path(file).filename().c_str(),
                    mb, seconds_since(t0));
      }
      last_checkpoint = std::chrono::steady_clock::now();
      last_checkpoint_steps = dem.steps();
    }
  }

  // Stopped by the cap: the state at the cap is kept as a checkpoint (unless [output] turns them
  // off), which a rerun with a larger max_time continues (bitwise the run with that cap from the
  // start). The loop above took at least one step since its last checkpoint (a restart never begins
  // at the cap: find_checkpoint passes those over).
  const bool checkpoints = job.output.checkpoint_minutes > 0.0 || job.output.checkpoint_steps > 0;
  if (!c.equilibrated && checkpoints) {
    const std::string file =
        write_checkpoint(dir, comm, dem, job, sample, summary, wall_before + seconds_since(wall0));
    if (root)
      std::printf(
          "  checkpoint  at %llu steps (the time cap): %s, kept for a rerun with a larger "
          "max_time\n",
          static_cast<unsigned long long>(dem.steps()), fs::path(file).filename().c_str());
  }
  std::vector<double> sensitivity;
  const engine::dem::NetworkStatistics stats = dem.statistics(&sensitivity);
  StateOutput out;
  out.contacts = dem.contacts();
  out.grain_values["volume_sensitivity"] = sensitivity;
  const std::size_t n = dem.grains();
  const auto contact_count =
      static_cast<std::size_t>(comm.sum(static_cast<std::int64_t>(out.contacts.size())));
  const double z = 2.0 * static_cast<double>(contact_count) / static_cast<double>(n);
  const double z_star =
      n > c.rattlers ? 2.0 * static_cast<double>(c.contacts) / static_cast<double>(n - c.rattlers)
                     : 0.0;
  const double rattler_fraction = static_cast<double>(c.rattlers) / static_cast<double>(n);
  const double pressure = dem.stress().trace() / 3.0;

  // The shared part of final.h5, the same on every rank (global values).
  io::StateFile f;
  f.job_text = job.to_toml();
  f.observables = {
      {"packing_fraction", dem.packing_fraction()},
      {"pressure", pressure},
      {"equilibrated", c.equilibrated ? 1.0 : 0.0},
      {"time", dem.time()},
      {"steps", static_cast<double>(dem.steps())},
      {"coordination", z},
      {"coordination_star", z_star},
      {"rattler_fraction", rattler_fraction},
      {"stress_error", c.stress_error},
      {"stiffness_level",
       dem.contact_law().level()},  // κ of the forces (a continuation cut short: softer)
      {"max_unbalanced_force", c.max_force}};
  f.observables.merge(statistics_observables(stats));
  f.observable_arrays["force_histogram"] =
      std::vector<double>(stats.histogram.begin(), stats.histogram.end());
  f.observable_arrays["g_largest_r_over_D"] = stats.g_largest.r;
  f.observable_arrays["g_largest"] = stats.g_largest.g;
  f.ranks = comm.size();
  for (int a = 0; a < 3;
       ++a)  // the cell's last strain rates: they enter the viscous forces (phistar stats)
    f.observables["strain_rate_" + std::to_string(a + 1)] = dem.cell().strain_rate[a];
  // A collective write: a failure on one rank cannot be agreed on without risking a hang, so it
  // propagates and the caller aborts every rank (the sample's checkpoints stay).
  const auto write0 = std::chrono::steady_clock::now();
  write_dem_state((dir / "final.h5").string(), comm, dem, std::move(f), out);
  const double write_seconds = seconds_since(write0);
  if (!root) return c.equilibrated ? 0 : kNotEquilibrated;
  try {  // ParaView opens final.xdmf (the data stay in final.h5)
    io::write_xdmf_sidecar((dir / "final.xdmf").string(), (dir / "final.h5").string(), n,
                           dem.cell().length, {"volume_sensitivity"});
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
  const double wall = wall_before + seconds_since(wall0);
  nlohmann::ordered_json species = nlohmann::ordered_json::array();
  const auto& comp = job.system.composition;
  for (std::size_t k = 0; k < comp.species.size(); ++k)
    species.push_back({{"diameter", comp.species[k].diameter},
                       {"count", comp.species[k].count},
                       {"volume_fraction", comp.volume_fraction(k)}});
  result = {
      {"job", job.name},
      {"sample", sample},
      {"system", {{"grains", comp.total()}, {"species", species}}},
      {"phi_star", dem.packing_fraction()},
      {"z", z},
      {"z_star", z_star},
      {"rattler_fraction", rattler_fraction},
      {"equilibrated", c.equilibrated},
      {"steps", dem.steps()},
      {"tau", dem.time()},
      {"settled_since_tau", dem.settled_since() >= 0.0 ? nlohmann::ordered_json(dem.settled_since())
                                                       : nlohmann::ordered_json(nullptr)},
      {"stiffness_stages", stages_json(dem)},
      {"wall_seconds", wall},
      {"ranks", comm.size()},
      {"partition", partition->describe()},
      {"criteria",
       {{"max_unbalanced_force", c.max_force},
        {"stress_error", c.stress_error},
        {"kinetic_per_grain", c.kinetic_per_grain},
        {"phi_drift", c.phi_drift}}},
      {"seed",
       {{"phi1", summary.phi1},
        {"collisions_per_grain", summary.collisions_per_grain},
        {"growth_rate", summary.growth_rate}}},
      {"statistics", statistics_json(stats)}};
  try {
    io::write_text_atomically((dir / "result.json").string(), result.dump(2) + "\n");
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
  if (c.equilibrated)
    remove_checkpoints(dir);  // the sample is finished: its outputs say everything
  print_statistics(stats);
  std::printf(
      "  result      Phi* = %.6f   z* = %.3f   rattlers = %.2f %%   (%s after %.1f tau, %llu "
      "steps, %.1f s)\n",
      dem.packing_fraction(), z_star, 100.0 * rattler_fraction,
      c.equilibrated ? "equilibrated" : "NOT EQUILIBRATED: time cap reached", dem.time(),
      static_cast<unsigned long long>(dem.steps()), wall);
  std::error_code ec;
  std::printf("  wrote       %s (%.2f MB in %.3f s, %d rank%s; + final.xdmf for ParaView), %s\n",
              (dir / "final.h5").c_str(),
              static_cast<double>(fs::file_size(dir / "final.h5", ec)) / 1e6, write_seconds,
              comm.size(), comm.size() > 1 ? "s" : "", (dir / "result.json").c_str());
  return c.equilibrated ? 0 : kNotEquilibrated;
}

/// What `dir` holds of sample `sample`. Its outputs are complete and consistent when result.json
/// parses, names the sample, holds Φ* and the statistics, and final.h5 reads back with the same Φ*
/// (anything else is redone, from a checkpoint if there is one); such a sample is finished if it
/// equilibrated or ran to a time cap of at least `cap`, and `capped` (continued from its checkpoint
/// at the cap) if a smaller cap stopped it.
enum class SampleState { absent, finished, capped };
SampleState sample_state(const fs::path& dir, std::uint64_t sample, double cap,
                         nlohmann::ordered_json& result) {
  try {
    std::ifstream in(dir / "result.json");
    if (!in) return SampleState::absent;
    result = nlohmann::ordered_json::parse(in);
    if (result.at("sample").get<std::uint64_t>() != sample || !result.contains("statistics"))
      return SampleState::absent;
    const io::StateFile f = io::read_state_file((dir / "final.h5").string());
    if (f.observables.at("packing_fraction") != result.at("phi_star").get<double>())
      return SampleState::absent;
    return result.at("equilibrated").get<bool>() || result.at("tau").get<double>() >= cap
               ? SampleState::finished
               : SampleState::capped;
  } catch (const std::exception&) {
    return SampleState::absent;
  }
}

/// series.csv: one row per sample, then the mean and the sample standard deviation of every number.
std::string series_csv(const std::vector<nlohmann::ordered_json>& results) {
  std::vector<std::string> names;
  std::vector<std::vector<double>> rows;
  for (const auto& r : results) {
    const auto& st = r.at("statistics");
    std::vector<std::pair<std::string, double>> row = {
        {"phi_star", r.at("phi_star")},
        {"z_star", st.at("z_star")},
        {"rattler_fraction", r.at("rattler_fraction")}};
    for (const char* group : {"x0", "z", "F", "F2", "F_rms_over_mean"})
      for (const auto& [k, v] : st.at(group).items())
        row.emplace_back(std::string(group) + "_" + k, v.get<double>());
    row.emplace_back("q6", st.at("q6"));
    row.emplace_back("crystal_like_fraction", st.at("crystal_like_fraction"));
    row.emplace_back("collisions_per_grain", r.at("seed").at("collisions_per_grain"));
    row.emplace_back("steps", r.at("steps"));
    row.emplace_back("tau", r.at("tau"));
    row.emplace_back("wall_seconds", r.at("wall_seconds"));
    if (names.empty())
      for (const auto& [k, v] : row) names.push_back(k);
    std::vector<double> values;
    for (const auto& [k, v] : row) values.push_back(v);
    rows.push_back(values);
  }
  std::string out = "sample,equilibrated";
  for (const auto& n : names) out += "," + n;
  out += "\n";
  char buf[64];
  for (std::size_t k = 0; k < rows.size(); ++k) {
    out += std::to_string(results[k].at("sample").get<std::uint64_t>()) + "," +
           (results[k].at("equilibrated").get<bool>() ? "true" : "false");
    for (double v : rows[k]) std::snprintf(buf, sizeof buf, ",%.17g", v), out += buf;
    out += "\n";
  }
  const std::size_t m = rows.size();
  std::vector<double> mean(names.size(), 0.0), sd(names.size(), 0.0);
  for (std::size_t c = 0; c < names.size(); ++c) {
    for (const auto& r : rows) mean[c] += r[c] / static_cast<double>(m);
    for (const auto& r : rows) sd[c] += (r[c] - mean[c]) * (r[c] - mean[c]);
    sd[c] = m > 1 ? std::sqrt(sd[c] / static_cast<double>(m - 1)) : 0.0;
  }
  out += "mean,";
  for (double v : mean) std::snprintf(buf, sizeof buf, ",%.17g", v), out += buf;
  out += "\nstd,";
  for (double v : sd) std::snprintf(buf, sizeof buf, ",%.17g", v), out += buf;
  return out + "\n";
}
}  // namespace

namespace {
/// Mean and sample standard deviation of one result number over a series.
std::pair<double, double> mean_std(const std::vector<nlohmann::ordered_json>& results,
                                   const char* group, const char* key) {
  double mean = 0.0, var = 0.0;
  auto value = [&](const nlohmann::ordered_json& r) {
    return (group ? r.at(group) : r).at(key).get<double>();
  };
  for (const auto& r : results) mean += value(r) / static_cast<double>(results.size());
  for (const auto& r : results) var += (value(r) - mean) * (value(r) - mean);
  return {mean,
          results.size() > 1 ? std::sqrt(var / static_cast<double>(results.size() - 1)) : 0.0};
}

/// The series of one job in `outdir`: its samples (or `only_sample`), then series.csv. Collective
/// over `world`; `results` (world rank 0) gets every sample's result.json. Returns the exit status
/// of run_command.
int run_series(const io::Job& job, const fs::path& outdir, const decomposition::Communicator& world,
               int per_sample, std::optional<std::uint64_t> only_sample,
               std::optional<std::int64_t> samples_override,
               std::vector<nlohmann::ordered_json>& results) {
  const bool world_root = world.rank() == 0;
  const engine::dem::DemOptions options = job.dem_options();
  int status = 0;
  // Ensemble mode: the ranks form groups of `per_sample`, each running every groups-th sample of
  // the list.
  const int groups = world.size() / per_sample, group = world.rank() / per_sample;
  const decomposition::Communicator comm = groups == 1 ? world : world.split(group);
  const bool root = comm.rank() == 0;
  std::vector<std::uint64_t> list;
  if (only_sample)
    list.push_back(*only_sample);
  else
    for (std::int64_t k = 0; k < samples_override.value_or(job.series.samples); ++k)
      list.push_back(static_cast<std::uint64_t>(k));
  std::string mine;  // this group's results, one JSON document per line (group root)
  int failure = 0;
  for (std::size_t at = 0; at < list.size() && failure == 0; ++at) {
    if (static_cast<int>(at % groups) != group) continue;
    const std::uint64_t k = list[at];
    char name[32];
    std::snprintf(name, sizeof name, "sample-%04llu", static_cast<unsigned long long>(k));
    const fs::path dir = outdir / name;
    nlohmann::ordered_json result;
    std::int32_t done = 0;
    status = 0;
    if (root) {
      const SampleState state = sample_state(dir, k, job.dem.max_time, result);
      done = state == SampleState::finished;
      if (done)
        std::printf(
            "phistar run: %s sample %llu finished before (Phi* = %.6f%s): kept\n", job.name.c_str(),
            static_cast<unsigned long long>(k), result.at("phi_star").get<double>(),
            result.at("equilibrated").get<bool>() ? "" : ", not equilibrated at the time cap");
      else {
        if (state == SampleState::capped)
          std::printf(
              "phistar run: %s sample %llu stopped at the time cap before (tau %.1f): on to "
              "max_time = %g tau, "
              "from its latest checkpoint if one is kept\n",
              job.name.c_str(), static_cast<unsigned long long>(k), result.at("tau").get<double>(),
              job.dem.max_time);
        try {
          std::error_code ec;
          fs::create_directories(dir, ec);
          if (ec)
            throw std::runtime_error(dir.string() +
                                     ": cannot create the output directory: " + ec.message());
          // final.h5 (~190 B/grain) + two checkpoints and one being written (~125 B/grain each) +
          // the trajectory (24 B/grain a frame, frames until the time cap at the job's time step),
          // with a margin
          const auto grains = static_cast<std::uint64_t>(job.system.composition.total());
          std::uint64_t bytes = grains * (190 + 3 * 125);
          if (job.output.trajectory_steps > 0) {
            const double dt = engine::dem::time_step(options.law, options.time_step_fraction);
            bytes +=
                static_cast<std::uint64_t>(24.0 * static_cast<double>(grains) * job.dem.max_time /
                                           dt / static_cast<double>(job.output.trajectory_steps));
          }
          io::check_writable((dir / "final.h5").string(), 2 * bytes + (1u << 20));
          // What a killed write left behind (the names that were being written) is of no use.
          for (const char* stale :
               {"final.h5.tmp", "trajectory.h5.tmp", "result.json.tmp", "final.xdmf.tmp"})
            fs::remove(dir / stale, ec);
          for (const auto& e : fs::directory_iterator(dir, ec))
            if (e.path().extension() == ".tmp" &&
                e.path().filename().string().rfind("checkpoint-", 0) == 0)
              fs::remove(e.path(), ec);
        } catch (const std::exception& e) {
          std::fprintf(stderr, "error: %s\n", e.what());
          status = kBadInput;
        }
      }
    }
    comm.broadcast(std::span<std::int32_t>(&done, 1));
    if ((status = shared_status(comm, status)) != 0) {
      failure = status;
      break;
    }
    if (!done) {
      status = shared_status(
          comm, run_sample(job, options, dir, k, comm, result));  // rank 0's (it writes)
      if (status != 0 && status != kNotEquilibrated) {
        failure = status;
        break;
      }
    }
    if (root) mine += result.dump() + "\n";
  }
  // Every group reaches this point: the worst failure wins, then rank 0 collects the results.
  failure = static_cast<int>(world.max(static_cast<double>(failure)));
  if (failure) return failure;
  const auto gathered = world.gather(
      std::vector<std::byte>(reinterpret_cast<const std::byte*>(mine.data()),
                             reinterpret_cast<const std::byte*>(mine.data()) + mine.size()));
  std::int32_t eq = 1;
  if (world_root) {
    results.clear();
    std::istringstream lines(
        std::string(reinterpret_cast<const char*>(gathered.data()), gathered.size()));
    for (std::string line; std::getline(lines, line);)
      results.push_back(nlohmann::ordered_json::parse(line));
    std::sort(results.begin(), results.end(), [](const auto& a, const auto& b) {
      return a.at("sample").template get<std::uint64_t>() <
             b.at("sample").template get<std::uint64_t>();
    });
    for (const auto& r : results) eq = eq && r.at("equilibrated").get<bool>();
    if (!only_sample) {
      try {
        io::write_text_atomically((outdir / "series.csv").string(), series_csv(results));
      } catch (const std::exception& e) {
        std::fprintf(stderr, "error: %s\n", e.what());
        eq = -1;
      }
      const auto [mean, sd] = mean_std(results, nullptr, "phi_star");
      if (eq >= 0)
        std::printf(
            "phistar run: %s, %zu sample%s (%d group%s of %d rank%s): <Phi*> = %.6f, std %.6f; "
            "wrote %s\n",
            job.name.c_str(), results.size(), results.size() > 1 ? "s" : "", groups,
            groups > 1 ? "s" : "", per_sample, per_sample > 1 ? "s" : "", mean, sd,
            (outdir / "series.csv").c_str());
    }
  }
  world.broadcast(std::span<std::int32_t>(&eq, 1));
  return eq < 0 ? 1 : eq ? 0 : kNotEquilibrated;
}

/// sweep.csv: one row per series of the sweep — its swept values, M, how many equilibrated, mean
/// and standard deviation of Φ*, z*, the rattler fraction, τ and wall time — then the folder.
std::string sweep_csv(const std::vector<io::Job>& jobs,
                      const std::vector<std::vector<nlohmann::ordered_json>>& series) {
  std::string out;
  for (const auto& v : jobs.front().sweep) out += v.key + ",";
  const std::vector<std::pair<const char*, const char*>> numbers = {{nullptr, "phi_star"},
                                                                    {"statistics", "z_star"},
                                                                    {nullptr, "rattler_fraction"},
                                                                    {nullptr, "tau"},
                                                                    {nullptr, "wall_seconds"}};
  out += "samples,equilibrated";
  for (const auto& [g, k] : numbers) out += std::string(",") + k + "_mean," + k + "_std";
  out += ",folder\n";
  char buf[64];
  for (std::size_t j = 0; j < jobs.size(); ++j) {
    for (const auto& v : jobs[j].sweep) out += v.value + ",";
    std::size_t eq = 0;
    for (const auto& r : series[j]) eq += r.at("equilibrated").get<bool>();
    out += std::to_string(series[j].size()) + "," + std::to_string(eq);
    for (const auto& [g, k] : numbers) {
      const auto [m, sd] = mean_std(series[j], g, k);
      std::snprintf(buf, sizeof buf, ",%.17g,%.17g", m, sd);
      out += buf;
    }
    out += "," + jobs[j].sweep_label + "\n";
  }
  return out;
}
}  // namespace

int run_command(const std::string& job_path, const std::string& outdir,
                std::optional<std::uint64_t> only_sample,
                std::optional<std::int64_t> samples_override, std::optional<int> ranks_per_sample,
                bool resume) {
  const auto world = decomposition::Communicator::world();
  const bool world_root = world.rank() == 0;
  // Rank 0 validates the job (every series of a sweep), then hands every rank the resolved jobs.
  std::vector<io::Job> jobs;
  std::vector<std::string> resolved;
  int status = 0;
  const int per_sample = ranks_per_sample.value_or(world.size());
  if (world_root) {
    try {
      if (per_sample < 1 || world.size() % per_sample != 0)
        throw std::runtime_error("--ranks-per-sample " + std::to_string(per_sample) +
                                 " must divide the " + std::to_string(world.size()) +
                                 " ranks of the run");
      jobs = io::load_jobs(job_path);
      if (resume) {
        std::error_code ec;
        const bool something = fs::is_directory(outdir, ec) && !fs::is_empty(outdir, ec);
        if (!something)
          throw std::runtime_error("--resume: " + outdir + " holds no earlier run to continue");
      }
      for (const auto& job : jobs) job.dem_options(), resolved.push_back(job.to_toml());
    } catch (const std::exception& e) {
      std::fprintf(stderr, "error: %s\n", e.what());
      status = kBadInput;
    }
  }
  if ((status = shared_status(world, status)) != 0) return status;
  std::int32_t count = static_cast<std::int32_t>(jobs.size());
  world.broadcast(std::span<std::int32_t>(&count, 1));
  resolved.resize(count);
  std::vector<std::string> labels(
      count);  // the series' folders in a sweep; one empty label for a plain job
  for (std::int32_t j = 0; j < count; ++j) {
    if (world_root) labels[j] = jobs[j].sweep_label;
    world.broadcast(resolved[j]);
    world.broadcast(labels[j]);
  }
  if (!world_root) {
    for (const auto& text : resolved) jobs.push_back(io::parse_job(text, job_path));
  }
  if (labels.front().empty()) {
    std::vector<nlohmann::ordered_json> results;
    return run_series(jobs.front(), outdir, world, per_sample, only_sample, samples_override,
                      results);
  }

  // A sweep: each combination is a series in OUTDIR/<label>/, one after the other (each resumes on
  // its own).
  if (world_root)
    std::printf("phistar run: sweep of %zu series (%s) in %s\n", jobs.size(),
                jobs.front().file.c_str(), outdir.c_str());
  std::vector<std::vector<nlohmann::ordered_json>> series(jobs.size());
  int worst = 0;
  for (std::size_t j = 0; j < jobs.size(); ++j) {
    if (world_root)
      std::printf("phistar run: series %zu/%zu: %s -> %s/\n", j + 1, jobs.size(),
                  jobs[j].name.c_str(), labels[j].c_str());
    status = run_series(jobs[j], fs::path(outdir) / labels[j], world, per_sample, only_sample,
                        samples_override, series[j]);
    if (status != 0 && status != kNotEquilibrated) return status;
    worst = std::max(worst, status);
  }
  if (world_root && !only_sample) {  // one sample redone is not the series: sweep.csv keeps the
                                     // full series' numbers
    try {
      io::write_text_atomically((fs::path(outdir) / "sweep.csv").string(), sweep_csv(jobs, series));
      std::printf("phistar run: sweep of %zu series done; wrote %s\n", jobs.size(),
                  (fs::path(outdir) / "sweep.csv").c_str());
    } catch (const std::exception& e) {
      std::fprintf(stderr, "error: %s\n", e.what());
      worst = 1;
    }
  }
  return shared_status(world, worst);
}

}  // namespace phistar::app
