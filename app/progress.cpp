// SPDX-License-Identifier: MIT
#include "progress.hpp"

#include <cstdio>
#include <filesystem>

#include "provenance.hpp"

namespace phistar::app {

void print_sample_header(const io::Job& job, std::uint64_t sample, int ranks,
                         const std::string& continued_from,
                         const engine::dem::DemSystem* restored) {
  std::printf("phistar run: %s (sample %llu, %d rank%s; phistar %s)", job.name.c_str(),
              static_cast<unsigned long long>(sample), ranks, ranks > 1 ? "s" : "",
              io::describe(io::this_build()).c_str());
  if (restored)
    std::printf(": continuing from %s (tau %.1f, %llu steps)",
                std::filesystem::path(continued_from).filename().c_str(), restored->time(),
                static_cast<unsigned long long>(restored->steps()));
  std::printf("\n  build       %s\n", io::this_build().build_flags.c_str());
}

void print_dem_setup(const io::Job& job, const engine::dem::DemSystem& dem,
                     const decomposition::Partition& partition) {
  const auto& o = job.dem.options;
  char stages[96] = "";
  if (dem.stiffness_stages().front().level != o.law.level())
    std::snprintf(stages, sizeof stages, " (continuation from %g by %gx)",
                  dem.stiffness_stages().front().level, o.continuation_factor);
  std::printf(
      "  dem         %s contacts, kappa = %g%s, dt = %.3g tau, controller tau_c %g (shape %.3g%s) "
      "tau; %s; progress every %g tau, cap %g tau\n",
      o.law.model() == engine::dem::ContactModel::hertz ? "Hertz" : "linear", o.law.level(), stages,
      dem.time_step(), o.relaxation_time, dem.shape_relaxation_time(o.law.level()),
      stages[0] ? " in the last stage" : "", partition.describe().c_str(),
      job.dem.progress_interval, job.dem.max_time);
  if (dem.stress_scale() != 1.0)
    std::printf("  stresses    in units of P = %g (the smallest prescribed stress)\n",
                dem.stress_scale());
}

ProgressReport::ProgressReport(const io::Job& job, const engine::dem::DemSystem& dem)
    : job_(job),
      start_(std::chrono::steady_clock::now()),
      last_line_(start_),
      tau0_(dem.time()),
      settling_(dem.settled_since() >= 0.0),
      stages_(dem.stiffness_stages().size()) {}

void ProgressReport::after_interval(const engine::dem::DemSystem& dem,
                                    const engine::dem::EquilibriumCheck& c) {
  const auto& o = job_.dem.options;
  if (!settling_ && dem.settled_since() >= 0.0)
    std::printf(
        "  settling    Phi drift below %g over %g tau at tau %.1f: drag %g / tau on the "
        "fluctuating velocities\n",
        o.settle_drift, o.phi_drift_window, dem.settled_since(), o.settle_damping);
  settling_ = dem.settled_since() >= 0.0;
  const auto& stages = dem.stiffness_stages();
  if (stages.size() > stages_) {
    const auto& now = stages.back();
    std::printf(
        "  stiffness   equilibrated at kappa = %g (tau %.1f, %llu steps): kappa ramps to %g over "
        "%g tau, dt to %.3g tau\n",
        stages[stages.size() - 2].level, now.time, static_cast<unsigned long long>(now.steps),
        now.level, o.continuation_ramp,
        engine::dem::time_step(o.law.at_level(now.level), o.time_step_fraction));
  }
  stages_ = stages.size();
  line(dem, c);
}

void ProgressReport::heartbeat(const engine::dem::DemSystem& dem) {
  if (dem.has_check() &&
      std::chrono::duration<double>(std::chrono::steady_clock::now() - last_line_).count() >=
          job_.output.progress_seconds)
    line(dem, dem.last_check());
}

void ProgressReport::line(const engine::dem::DemSystem& dem,
                          const engine::dem::EquilibriumCheck& c) {
  last_line_ = std::chrono::steady_clock::now();
  const double elapsed = std::chrono::duration<double>(last_line_ - start_).count();
  std::printf(
      "  tau %8.1f  phi %.6f  stress err %.2e  KE/grain %.2e  max force %.2e  rattlers %zu  "
      "(%.0f s; at most %.0f s more to the cap)\n",
      dem.time(), dem.packing_fraction(), c.stress_error, c.kinetic_per_grain, c.max_force,
      c.rattlers, elapsed,
      dem.time() > tau0_ ? elapsed / (dem.time() - tau0_) * (job_.dem.max_time - dem.time()) : 0.0);
  std::fflush(stdout);
}

}  // namespace phistar::app
