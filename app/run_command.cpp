// SPDX-License-Identifier: MIT
#include "run_command.hpp"

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>

#include <nlohmann/json.hpp>

#include "dem/dem_system.hpp"
#include "h5md_file.hpp"
#include "job.hpp"
#include "job_error.hpp"
#include "seed_command.hpp"

namespace phistar::app {

namespace {
constexpr int kBadInput = 2, kNotEquilibrated = 3;
namespace fs = std::filesystem;

void write_text_atomically(const fs::path& path, const std::string& text) {
  const fs::path tmp = path.string() + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary);
    out << text;
    if (!out.flush()) throw std::runtime_error(tmp.string() + ": cannot write");
  }
  fs::rename(tmp, path);
}

/// A run started under mpirun with several ranks would have every rank redo the same sample into the same files.
int ranks_from_launcher() {
  for (const char* var : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE"})
    if (const char* v = std::getenv(var)) return std::atoi(v);
  return 1;
}
}  // namespace

int run_command(const std::string& job_path, const std::string& outdir, std::uint64_t sample) {
  const auto wall0 = std::chrono::steady_clock::now();
  if (ranks_from_launcher() > 1) {
    std::fprintf(stderr, "error: phistar run has no MPI decomposition yet (issue #3): run it on one rank\n");
    return kBadInput;
  }
  io::Job job;
  engine::dem::DemOptions options;
  char name[32];
  std::snprintf(name, sizeof name, "sample-%04llu", static_cast<unsigned long long>(sample));
  const fs::path dir = fs::path(outdir) / name;
  try {
    job = io::load_job(job_path);
    options = job.dem_options();
    std::error_code ec;
    fs::create_directories(dir, ec);
    if (ec) throw std::runtime_error(dir.string() + ": cannot create the output directory: " + ec.message());
    io::check_writable((dir / "final.h5").string());
  } catch (const std::runtime_error& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return kBadInput;
  }

  engine::SeedReport seed;
  if (const int status = seed_stage(job, sample, seed); status != 0) return status;
  std::printf("phistar run: %s (sample %llu)\n", job.name.c_str(), static_cast<unsigned long long>(sample));
  print_seed_summary(job, seed);

  engine::dem::DemSystem dem(seed.state, options);
  const double interval = job.dem.progress_interval, cap = job.dem.max_time;
  std::printf("  dem         %s contacts, kappa = %g, dt = %.3g tau; progress every %g tau, cap %g tau\n",
              options.law.model == engine::dem::ContactModel::hertz ? "Hertz" : "linear", job.dem.stiffness_level,
              dem.time_step(), interval, cap);
  const auto dem0 = std::chrono::steady_clock::now();
  engine::dem::EquilibriumCheck c = dem.check();
  while (!c.equilibrated && dem.time() < cap) {
    const auto target = dem.steps() + static_cast<std::uint64_t>(std::ceil(std::min(interval, cap - dem.time()) / dem.time_step()));
    c = dem.run_to_equilibrium(target);
    const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - dem0).count();
    std::printf("  tau %8.1f  phi %.6f  stress err %.2e  KE/grain %.2e  max force %.2e  rattlers %zu  "
                "(%.0f s; at most %.0f s more to the cap)\n",
                dem.time(), dem.packing_fraction(), c.stress_error, c.kinetic_per_grain, c.max_force, c.rattlers,
                elapsed, elapsed / dem.time() * (cap - dem.time()));
    std::fflush(stdout);
  }

  const auto contacts = dem.contacts();
  const auto& p = dem.particles();
  const std::size_t n = p.owned;
  const double z = 2.0 * static_cast<double>(contacts.size()) / static_cast<double>(n);
  const double z_star = n > c.rattlers ? 2.0 * static_cast<double>(c.contacts) / static_cast<double>(n - c.rattlers) : 0.0;
  const double rattler_fraction = static_cast<double>(c.rattlers) / static_cast<double>(n);
  const double pressure = dem.stress().trace() / 3.0;

  io::StateFile f;
  auto& st = f.state;
  const auto& cell = dem.cell();
  f.edges = cell.length;
  st.box = cell.length[0];
  st.position.resize(n), st.velocity = p.u, st.diameter.resize(n), st.species = p.species, st.id = p.gid;
  for (std::size_t i = 0; i < n; ++i) {
    for (int a = 0; a < 3; ++a) st.position[i][a] = p.s[i][a] * cell.length[a];
    st.diameter[i] = 2.0 * p.radius[i];
  }
  for (const auto& k : contacts) f.contact_pairs.push_back({k.a, k.b}), f.contact_force.push_back(k.force);
  f.job_text = job.to_toml();
  f.observables = {{"packing_fraction", dem.packing_fraction()}, {"pressure", pressure},
                   {"equilibrated", c.equilibrated ? 1.0 : 0.0}, {"time", dem.time()},
                   {"steps", static_cast<double>(dem.steps())}, {"coordination", z}, {"coordination_star", z_star},
                   {"rattler_fraction", rattler_fraction}, {"stress_error", c.stress_error},
                   {"max_unbalanced_force", c.max_force}};
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  nlohmann::ordered_json result = {
      {"job", job.name},
      {"sample", sample},
      {"phi_star", dem.packing_fraction()},
      {"z", z},
      {"z_star", z_star},
      {"rattler_fraction", rattler_fraction},
      {"equilibrated", c.equilibrated},
      {"steps", dem.steps()},
      {"tau", dem.time()},
      {"wall_seconds", wall},
      {"ranks", 1},
      {"criteria",
       {{"max_unbalanced_force", c.max_force}, {"stress_error", c.stress_error},
        {"kinetic_per_grain", c.kinetic_per_grain}, {"phi_drift", c.phi_drift}}},
      {"seed",
       {{"phi1", seed.packing_fraction}, {"collisions_per_grain", seed.collisions_per_particle},
        {"growth_rate", seed.growth_rate}}}};
  try {
    io::write_state_file((dir / "final.h5").string(), f);
    write_text_atomically(dir / "result.json", result.dump(2) + "\n");
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
  std::printf("  result      Phi* = %.6f   z* = %.3f   rattlers = %.2f %%   (%s after %.1f tau, %llu steps, %.1f s)\n",
              dem.packing_fraction(), z_star, 100.0 * rattler_fraction,
              c.equilibrated ? "equilibrated" : "NOT EQUILIBRATED: time cap reached", dem.time(),
              static_cast<unsigned long long>(dem.steps()), wall);
  std::printf("  wrote       %s, %s\n", (dir / "final.h5").c_str(), (dir / "result.json").c_str());
  return c.equilibrated ? 0 : kNotEquilibrated;
}

}  // namespace phistar::app
