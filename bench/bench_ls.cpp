// SPDX-License-Identifier: MIT
/// Collisions per CPU-second of the seeding stage on one core (issue #2 benchmark), for the three
/// cases:
///   mono-growth:   N = 4000 one size, LS 0.05 → 0.60, ~1000 collisions per grain
///   binary-growth: N = 2916, p = 0.5, D/d = 3, LS 0.05 → 0.68, ~860 collisions per grain
///   mono-elastic:  N = 4000 one size at Φ = 0.45 (from FCC), 200 collisions per grain (collisions
///   / N)
/// Usage: bench_ls [case ...] [--skin S] [--dilute-skin S] [--gamma G] [--repeat R]. Prints one
/// line per case; the figure is collisions / CPU time of the agitation alone (placement excluded).
#include <cstdio>
#include <cstring>
#include <ctime>
#include <string>
#include <vector>

#include "ls/event_driven.hpp"
#include "ls/seeding.hpp"

using namespace phistar::engine;

namespace {
double cpu_seconds() { return static_cast<double>(std::clock()) / CLOCKS_PER_SEC; }

void run_case(const std::string& name, double skin, double dilute, double gamma_override,
              int repeat) {
  SeedSpec spec;
  spec.edmd.skin = skin;
  spec.edmd.dilute_skin = dilute;
  double gamma = 0.0;
  if (name == "mono-growth") {
    spec.composition = binary_composition(4000, 3.0, 0.0);
    spec.phi0 = 0.05, spec.phi1 = 0.60, gamma = 0.0049;
  } else if (name == "binary-growth") {
    spec.composition = binary_composition(2916, 3.0, 0.5);
    spec.phi0 = 0.05, spec.phi1 = 0.68, gamma = 0.0045;
  } else if (name == "mono-elastic") {
    spec.composition = binary_composition(4000, 3.0, 0.0);
    spec.placement = PlacementKind::fcc, spec.phi0 = 0.45, spec.mode = AgitationMode::mix;
  } else {
    std::fprintf(stderr, "unknown case %s\n", name.c_str());
    return;
  }
  if (gamma_override > 0) gamma = gamma_override;
  for (int r = 0; r < repeat; ++r) {
    spec.seed = 1000 + r;
    const HardSphereState start = place(spec);
    EventDrivenMd md(start, spec.edmd);
    const double t0 = cpu_seconds();
    if (spec.mode == AgitationMode::mix) {
      md.run_collisions(static_cast<std::uint64_t>(200.0 * 4000));
    } else {
      md.set_growth_rate(gamma);
      md.grow_to(spec.phi1);
    }
    const double cpu = cpu_seconds() - t0;
    const auto& c = md.counters();
    std::printf(
        "%-14s N=%zu skin=%.3f gamma=%.4g phi=%.6f coll/grain=%.1f collisions=%llu cpu=%.3fs "
        "rate=%.3f M/s shell/coll=%.3f stale/coll=%.3f rescales=%llu nbr=%.1f\n",
        name.c_str(), start.size(), skin, gamma, md.packing_fraction(),
        md.collisions_per_particle(), static_cast<unsigned long long>(c.collisions), cpu,
        c.collisions / cpu / 1e6, static_cast<double>(c.shell_rebuilds) / c.collisions,
        static_cast<double>(c.stale_events) / c.collisions,
        static_cast<unsigned long long>(c.rescales), md.mean_neighbours());
  }
}
}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> cases;
  double skin = EdmdOptions{}.skin, dilute = EdmdOptions{}.dilute_skin, gamma = 0.0;
  int repeat = 1;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--skin") && i + 1 < argc)
      skin = std::stod(argv[++i]);
    else if (!std::strcmp(argv[i], "--dilute-skin") && i + 1 < argc)
      dilute = std::stod(argv[++i]);
    else if (!std::strcmp(argv[i], "--gamma") && i + 1 < argc)
      gamma = std::stod(argv[++i]);
    else if (!std::strcmp(argv[i], "--repeat") && i + 1 < argc)
      repeat = std::stoi(argv[++i]);
    else
      cases.emplace_back(argv[i]);
  }
  if (cases.empty()) cases = {"mono-growth", "binary-growth", "mono-elastic"};
  for (const auto& c : cases) run_case(c, skin, dilute, gamma, repeat);
}
