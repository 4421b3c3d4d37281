// SPDX-License-Identifier: MIT
#include "seed_command.hpp"

#include <cstdio>
#include <exception>
#include <vector>

#include "exit_status.hpp"
#include "h5md_file.hpp"
#include "job.hpp"
#include "job_error.hpp"
#include "ls/placement.hpp"
#include "ls/seeding.hpp"
#include "memory_budget.hpp"

namespace phistar::app {

namespace {
constexpr int kBadInput = code(ExitStatus::bad_input);
}

int seed_stage(const io::Job& job, std::uint64_t sample, engine::SeedReport& r) {
  // Failures of the stage that trace back to one job key are reported against that key's line.
  auto blame = [&](const std::string& key, const std::string& value, const char* what) {
    std::fprintf(stderr, "error: %s\n",
                 io::JobError(job.file, job.line_of(key), key, value, what).what());
    return kBadInput;
  };
  engine::SeedSpec spec = job.seed_spec(sample);
  spec.progress_seconds = job.output.progress_seconds;
  spec.progress = [](const engine::SeedProgress& p) {  // a line every progress_seconds
    if (p.run == 0)
      std::printf("  ... placement: %llu grains placed, %llu failed tries, %.0f s\n",
                  static_cast<unsigned long long>(p.done), static_cast<unsigned long long>(p.tries),
                  p.seconds);
    else
      std::printf("  ... %s run %d: phi = %.6f, %llu collisions, %.0f s\n", p.phase, p.run, p.phi,
                  static_cast<unsigned long long>(p.done), p.seconds);
    std::fflush(stdout);
  };
  try {
    r = engine::run_seeding(spec);
  } catch (const engine::PlacementError& e) {
    return blame("placement.phi", io::format_number(job.placement.phi), e.what());
  } catch (const engine::JammedError& e) {
    return blame("agitation.phi", io::format_number(job.agitation.phi), e.what());
  } catch (const std::invalid_argument& e) {
    return blame("system.n", std::to_string(job.system.n), e.what());
  }
  if (r.target_missed && job.agitation.target_miss == "fail") {
    std::fprintf(stderr,
                 "error: %s: the collision target %g per grain (± %g %%) was missed in %d runs: "
                 "the closest had %.1f per grain ([agitation] target_miss = \"fail\")\n",
                 job.file.c_str(), job.agitation.collisions_per_grain,
                 100.0 * job.agitation.target_tolerance, r.iterations, r.collisions_per_particle);
    return code(ExitStatus::failure);
  }
  return 0;
}

void print_seed_summary(const io::Job& job, const engine::SeedReport& r) {
  const auto& c = job.system.composition;
  const std::int64_t n2 = c.species.size() > 1 ? c.species.back().count : 0;
  std::printf("  grains      N = %lld (N2 = %lld large, D/d = %g, p = %.4f)\n",
              static_cast<long long>(c.total()), static_cast<long long>(n2), c.max_diameter(),
              job.system.large_fraction);
  std::printf("  placement   %s at phi0 = %g\n",
              job.placement.kind == engine::PlacementKind::fcc ? "FCC" : "random",
              job.placement.phi);
  if (job.agitation.mode == engine::AgitationMode::mix)
    std::printf("  agitation   elastic mixing at phi = %.12f\n", r.packing_fraction);
  else if (r.target_missed)
    std::printf(
        "  agitation   LS growth to phi1 = %.12f at gamma = %.5g (%d runs: the collision target "
        "%g ± %g %% was MISSED; kept the closest run)\n",
        r.packing_fraction, r.growth_rate, r.iterations, job.agitation.collisions_per_grain,
        100.0 * job.agitation.target_tolerance);
  else
    std::printf("  agitation   LS growth to phi1 = %.12f at gamma = %.5g (%d run%s)\n",
                r.packing_fraction, r.growth_rate, r.iterations,
                r.iterations > 1 ? "s to hit the collision target" : "");
  std::printf("  collisions  %.1f per grain (%llu in all) in %.2f s (%.2f M/s)\n",
              r.collisions_per_particle, static_cast<unsigned long long>(r.counters.collisions),
              r.agitation_seconds, r.counters.collisions / r.agitation_seconds / 1e6);
  std::printf("  pressure    Z = PV/NkT = %.4f\n", r.reduced_pressure);
}

int check_command(const std::string& job_path) {
  try {
    const std::vector<io::Job> jobs = io::load_jobs(job_path);
    if (jobs.size() == 1 && jobs.front().sweep.empty()) {
      std::fputs(jobs.front().to_toml().c_str(), stdout);
      return 0;
    }
    std::printf("# %s: a sweep of %zu series, each run by `phistar run` in OUTDIR/<folder>/\n",
                job_path.c_str(), jobs.size());
    for (const auto& job : jobs) std::printf("#   %s\n", job.sweep_label.c_str());
    for (const auto& job : jobs)
      std::printf("\n# ---- series %s (folder %s)\n%s", job.name.c_str(), job.sweep_label.c_str(),
                  job.to_toml().c_str());
    return 0;
  } catch (const io::JobError& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return kBadInput;
  }
}

int seed_command(const std::string& job_path, const std::string& output, std::uint64_t sample) {
  io::Job job;
  try {
    job = io::load_job(job_path);
    check_seeding_memory(job);
    // Before the work: ~70 B a grain (positions, velocities, diameter, species, id), a margin.
    io::check_writable(
        output, 100 * static_cast<std::uint64_t>(job.system.composition.total()) + (1u << 20));
  } catch (const std::runtime_error& e) {  // JobError, or an unwritable output path
    std::fprintf(stderr, "error: %s\n", e.what());
    return kBadInput;
  }
  engine::SeedReport r;
  if (const int status = seed_stage(job, sample, r); status != 0) return status;
  io::StateFile f;
  f.state = std::move(r.state);
  f.job_text = job.to_toml();
  f.observables = {{"packing_fraction", r.packing_fraction},
                   {"collisions_per_particle", r.collisions_per_particle},
                   {"reduced_pressure", r.reduced_pressure},
                   {"growth_rate", r.growth_rate},
                   {"collisions", static_cast<double>(r.counters.collisions)},
                   {"agitation_runs", static_cast<double>(r.iterations)}};
  try {
    io::write_state_file(output, f);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
  std::printf("phistar seed: %s (sample %llu)\n", job.name.c_str(),
              static_cast<unsigned long long>(sample));
  print_seed_summary(job, r);
  std::printf("  wrote       %s\n", output.c_str());
  return 0;
}

}  // namespace phistar::app
