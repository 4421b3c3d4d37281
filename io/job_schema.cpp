// SPDX-License-Identifier: MIT
#include "job_schema.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <numbers>
#include <sstream>

#include "dem/dem_system.hpp"
#include "dem/stiffness_schedule.hpp"
#include "job.hpp"
#include "job_error.hpp"

namespace phistar::io {

namespace {

using engine::AgitationMode;
using engine::PlacementKind;
using engine::dem::ContactModel;

const double kFccMax = std::numbers::pi / (3.0 * std::numbers::sqrt2);

std::string fmt(double v) { return format_number(v); }

struct Range {
  double lo, hi;
  bool lo_open, hi_open;
};
Range closed(double lo, double hi) { return {lo, hi, false, false}; }
Range above(double lo, double hi) { return {lo, hi, true, false}; }  ///< (lo, hi]
Range below(double lo, double hi) { return {lo, hi, false, true}; }  ///< [lo, hi)
Range inside(double lo, double hi) { return {lo, hi, true, true}; }  ///< (lo, hi)

/// What a key needs beyond its type, range and meaning.
struct Extra {
  std::string default_text{};
  std::function<bool(const Job&)> shown{};
  bool trajectory = true;
};

template <typename T>
using Field = T& (*)(Job&);

template <typename T>
KeySpec bound(KeySpec k, Field<T> field, const Extra& x) {
  k.get = [field](const Job& j) -> KeyValue { return field(const_cast<Job&>(j)); };
  k.set = [field](Job& j, const KeyValue& v) { field(j) = std::get<T>(v); };
  k.default_text = x.default_text, k.shown = x.shown, k.trajectory = x.trajectory;
  return k;
}

KeySpec number(std::string name, Field<double> field, Range r, std::string unit,
               std::string meaning, const Extra& x = {}) {
  KeySpec k{std::move(name), KeyType::number, std::move(unit), std::move(meaning)};
  k.lo = r.lo, k.hi = r.hi, k.lo_open = r.lo_open, k.hi_open = r.hi_open;
  return bound(std::move(k), field, x);
}

KeySpec integer(std::string name, Field<std::int64_t> field, double lo, double hi, std::string unit,
                std::string meaning, const Extra& x = {}) {
  KeySpec k{std::move(name), KeyType::integer, std::move(unit), std::move(meaning)};
  k.lo = lo, k.hi = hi;
  return bound(std::move(k), field, x);
}

KeySpec text(std::string name, Field<std::string> field, std::string meaning, const Extra& x = {}) {
  return bound(KeySpec{std::move(name), KeyType::text, "", std::move(meaning)}, field, x);
}

/// A choice between named values of an enumeration (or a plain string when E is std::string).
template <typename E>
KeySpec choice(std::string name, std::vector<std::pair<std::string, E>> options, E& (*field)(Job&),
               std::string meaning, const Extra& x = {}) {
  KeySpec k{std::move(name), KeyType::choice, "", std::move(meaning)};
  for (const auto& o : options) k.choices.push_back(o.first);
  k.get = [field, options](const Job& j) -> KeyValue {
    for (const auto& [text, value] : options)
      if (value == field(const_cast<Job&>(j))) return text;
    return options.front().first;
  };
  k.set = [field, options](Job& j, const KeyValue& v) {
    for (const auto& [text, value] : options)
      if (text == std::get<std::string>(v)) {
        field(j) = value;
        return;
      }
  };
  k.default_text = x.default_text, k.shown = x.shown, k.trajectory = x.trajectory;
  return k;
}

bool growing(const Job& j) { return j.agitation.mode == AgitationMode::grow; }
bool helper(const Job& j) { return !j.system.explicit_species; }
const Extra kOutputOnly{"", nullptr, false};

// ---- [job]
TableSpec job_table() {
  TableSpec t{"job", "The job's name, description and random seed", false, ""};
  t.keys = {
      text("name", +[](Job& j) -> std::string& { return j.name; },
           "the job's name in outputs (a sweep's series add \":\" and their folder)",
           {"the file name without its extension", nullptr, false}),
      text("description", +[](Job& j) -> std::string& { return j.description; }, "free text",
           {"none", [](const Job& j) { return !j.description.empty(); }, false}),
  };
  KeySpec seed{"seed", KeyType::integer, "", "random seed of the job; sample k uses stream k"};
  seed.lo = 0, seed.hi = static_cast<double>(INT64_MAX);
  seed.get = [](const Job& j) -> KeyValue { return static_cast<std::int64_t>(j.seed); };
  seed.set = [](Job& j, const KeyValue& v) {
    j.seed = static_cast<std::uint64_t>(std::get<std::int64_t>(v));
  };
  t.keys.push_back(seed);
  return t;
}

// ---- [system]
void system_rules(Job& job, const RuleContext& c) {
  auto& sys = job.system;
  if (sys.explicit_species) {
    for (const char* key : {"n", "size_ratio", "large_fraction", "n_large"})
      if (c.given(key))
        c.fail(key,
               "give either [[system.species]] or the binary helper (n, size_ratio, "
               "large_fraction), not both");
    auto& list = sys.composition.species;
    std::sort(list.begin(), list.end(),
              [](const auto& a, const auto& b) { return a.diameter < b.diameter; });
    for (std::size_t k = 1; k < list.size(); ++k)
      if (list[k].diameter == list[k - 1].diameter)
        c.fail("species", "two species share the diameter " + fmt(list[k].diameter));
    const double d0 = list.front().diameter;
    for (auto& sp : list) sp.diameter /= d0;  // the smallest diameter is the length unit
    sys.n = sys.composition.total();
    sys.size_ratio = list.back().diameter;
    sys.large_fraction = list.size() > 1 ? sys.composition.volume_fraction(list.size() - 1) : 0.0;
    return;
  }
  if (!c.given("n")) c.fail("n", "required: the number of grains (or list [[system.species]])");
  if (sys.large_fraction > 0.0 && sys.size_ratio == 1.0)
    c.fail("size_ratio", "must exceed 1 when large_fraction > 0");
  try {
    sys.composition = engine::binary_composition(sys.n, sys.size_ratio, sys.large_fraction);
  } catch (const std::invalid_argument& e) {  // the three keys together: name them all
    c.fail(c.given("size_ratio") ? "size_ratio" : "large_fraction",
           std::string(e.what()) + " for n = " + std::to_string(sys.n) + ", size_ratio = " +
               fmt(sys.size_ratio) + ", large_fraction = " + fmt(sys.large_fraction) +
               ": lower size_ratio or large_fraction, or raise n");
  }
  if (sys.large_fraction > 0.0 && sys.composition.species.size() < 2)
    c.fail(c.given("size_ratio") ? "size_ratio" : "large_fraction",
           "N2 = pN / (p + (1 - p)(D/d)^3) rounds to no large grain for n = " +
               std::to_string(sys.n) + ", size_ratio = " + fmt(sys.size_ratio) +
               ", large_fraction = " + fmt(sys.large_fraction) +
               ": raise n or large_fraction, or lower size_ratio");
  const std::int64_t got =
      sys.composition.species.size() > 1 ? sys.composition.species[1].count : 0;
  if (sys.n_large && *sys.n_large != got)
    c.fail("n_large", "inconsistent with n, size_ratio and large_fraction, which give N2 = " +
                          std::to_string(got));
}

TableSpec system_table() {
  TableSpec t{"system",
              "The grains: a binary mixture by its helper (n, size_ratio, large_fraction), or a "
              "list of species",
              true, "give n, or [[system.species]]"};
  KeySpec species{"species", KeyType::species, "",
                  "explicit species, [[system.species]] tables of diameter (any length unit: the "
                  "smallest is the unit d) and count, instead of the binary helper"};
  species.default_text = "none (the binary helper)";
  species.get = [](const Job& j) -> KeyValue { return j.system.composition.species; };
  species.set = [](Job& j, const KeyValue& v) {
    j.system.composition.species = std::get<std::vector<engine::Species>>(v);
    j.system.explicit_species = true;
  };
  species.shown = [](const Job& j) { return j.system.explicit_species; };
  KeySpec n_large{"n_large", KeyType::integer, "",
                  "expected N2, checked against the rounding of the helper"};
  n_large.lo = 0, n_large.hi = 1e8;
  n_large.default_text = "not checked (the resolved job writes the helper's N2)";
  n_large.get = [](const Job& j) -> KeyValue {
    const auto& s = j.system.composition.species;
    return std::int64_t{s.size() > 1 ? s[1].count : 0};
  };
  n_large.set = [](Job& j, const KeyValue& v) { j.system.n_large = std::get<std::int64_t>(v); };
  n_large.shown = helper;
  t.keys = {
      species,
      integer("n", +[](Job& j) -> std::int64_t& { return j.system.n; }, 2, 1e8, "",
              "total number of grains", {"required (or [[system.species]])", helper}),
      number("size_ratio", +[](Job& j) -> double& { return j.system.size_ratio; }, closed(1, 100),
             "", "D/d of the binary mixture", {"", helper}),
      number("large_fraction", +[](Job& j) -> double& { return j.system.large_fraction; },
             below(0, 1), "", "solid volume fraction p of the large grains", {"", helper}),
      n_large,
  };
  t.rules = system_rules;
  return t;
}

// ---- [placement]
void placement_rules(Job& job, const RuleContext& c) {
  const auto& pl = job.placement;
  if (!c.given("phi")) c.fail("phi", "required: the initial packing fraction Φ0");
  if (pl.kind == PlacementKind::random && pl.phi > 0.45)
    c.fail("phi",
           "random sequential addition cannot reach Φ0 > 0.45 (it jams near 0.38 for one size); "
           "use kind = \"fcc\" or a lower phi");
  if (pl.kind == PlacementKind::fcc) {
    if (job.system.composition.species.size() != 1)
      c.fail("kind", "an FCC lattice needs a single species (large_fraction = 0)");
    const std::int64_t n = job.system.n;
    const auto cells = std::llround(std::cbrt(static_cast<double>(n) / 4.0));
    if (4 * cells * cells * cells != n)
      c.fail("kind", "an FCC lattice needs system.n = 4·k³ (e.g. 500, 1372, 2916, 4000); n = " +
                         std::to_string(n));
  }
}

TableSpec placement_table() {
  TableSpec t{"placement", "The initial placement of the grains (stage 1)", true, "kind, phi"};
  t.keys = {
      choice<PlacementKind>(
          "kind", {{"random", PlacementKind::random}, {"fcc", PlacementKind::fcc}},
          +[](Job& j) -> PlacementKind& { return j.placement.kind; },
          "random sequential addition (large grains first) or an FCC lattice (N = 4k³, one "
          "species)"),
      number("phi", +[](Job& j) -> double& { return j.placement.phi; }, above(0, kFccMax), "",
             "initial packing fraction Φ0", {"required"}),
      integer(
          "max_failures", +[](Job& j) -> std::int64_t& { return j.placement.max_failures; }, 1,
          1e12, "", "consecutive failed random tries per grain before giving up"),
  };
  t.rules = placement_rules;
  return t;
}

// ---- [agitation]
void agitation_rules(Job& job, const RuleContext& c) {
  const auto& ag = job.agitation;
  if (ag.mode == AgitationMode::mix) {
    if (c.given("phi"))
      c.fail("phi",
             "mixing runs at the placement's packing fraction; remove phi or use mode = \"grow\"");
    if (c.given("growth_rate")) c.fail("growth_rate", "only meaningful with mode = \"grow\"");
    if (c.given("growth_constant"))
      c.fail("growth_constant", "only meaningful with mode = \"grow\"");
    if (!c.given("collisions_per_grain"))
      c.fail("collisions_per_grain", "required with mode = \"mix\": the length of the mixing run");
    return;
  }
  if (!c.given("phi"))
    c.fail("phi", "required with mode = \"grow\": the final packing fraction Φ1");
  if (ag.phi <= job.placement.phi)
    c.fail("phi", "must exceed placement.phi = " + fmt(job.placement.phi) + " for a growth");
  const bool rate = c.given("growth_rate"), target = c.given("collisions_per_grain");
  if (rate && target)
    c.fail("collisions_per_grain",
           "give growth_rate or collisions_per_grain (a target for choosing the rate), not both");
  if (!rate && !target)
    c.fail("growth_rate", "give growth_rate, or collisions_per_grain as a target");
  if (c.given("growth_constant") && !target)
    c.fail("growth_constant",
           "guides the search for a rate that hits collisions_per_grain; with a fixed "
           "growth_rate there is none");
}

TableSpec agitation_table() {
  TableSpec t{"agitation", "The event-driven hard-sphere agitation (stage 2)", true,
              "mode = \"grow\" or \"mix\""};
  t.keys = {
      choice<AgitationMode>(
          "mode", {{"grow", AgitationMode::grow}, {"mix", AgitationMode::mix}},
          +[](Job& j) -> AgitationMode& { return j.agitation.mode; },
          "Lubachevsky–Stillinger growth from Φ0 to Φ1, or elastic mixing at fixed Φ0"),
      number("phi", +[](Job& j) -> double& { return j.agitation.phi; }, inside(0, kFccMax), "",
             "final packing fraction Φ1 of the growth", {"required with mode = \"grow\"", growing}),
      number("growth_rate", +[](Job& j) -> double& { return j.agitation.growth_rate; },
             above(0, 10), "", "γ = (d d_min/dt) / sqrt(kT/m_min)",
             {"chosen for collisions_per_grain",
              [](const Job& j) { return j.agitation.growth_rate > 0.0; }}),
      number("collisions_per_grain",
             +[](Job& j) -> double& { return j.agitation.collisions_per_grain; }, above(0, 1e9), "",
             "collisions / N: the length of a mixing run, or a growth's target",
             {"required with mode = \"mix\" (or growth_rate)",
              [](const Job& j) { return j.agitation.collisions_per_grain > 0.0; }}),
      number("growth_constant", +[](Job& j) -> double& { return j.agitation.growth_constant; },
             above(0, 1e3), "",
             "first guess of c = γ · collisions_per_grain, where the rate search starts",
             {"", [](const Job& j) { return growing(j) && j.agitation.growth_rate == 0.0; }}),
      number(
          "target_tolerance", +[](Job& j) -> double& { return j.agitation.target_tolerance; },
          inside(0, 1), "", "relative tolerance on the collision target"),
      integer(
          "max_iterations", +[](Job& j) -> std::int64_t& { return j.agitation.max_iterations; }, 1,
          50, "", "growth runs allowed to hit the collision target"),
      choice<std::string>(
          "target_miss", {{"warn", "warn"}, {"fail", "fail"}},
          +[](Job& j) -> std::string& { return j.agitation.target_miss; },
          "when no run lands within target_tolerance: keep the closest run and say so (warn), or "
          "stop the sample with exit 1 (fail)",
          {"", [](const Job& j) { return growing(j) && j.agitation.growth_rate == 0.0; }, false}),
      number(
          "skin", +[](Job& j) -> double& { return j.agitation.skin; }, above(0, 5), "d_min",
          "neighbour-shell thickness in smallest diameters"),
      number(
          "dilute_skin", +[](Job& j) -> double& { return j.agitation.dilute_skin; }, closed(0, 5),
          "d_min", "extra shell thickness × Φ at low density"),
      number(
          "temperature_tolerance",
          +[](Job& j) -> double& { return j.agitation.temperature_tolerance; }, inside(0, 1), "",
          "relative temperature drift before rescaling"),
      number(
          "max_reduced_pressure",
          +[](Job& j) -> double& { return j.agitation.max_reduced_pressure; }, closed(10, 1e12), "",
          "Z = PV/NkT at which a growth counts as jammed"),
      [] {
        KeySpec k = choice<engine::MassLaw>(
            "masses", {{"volume", engine::MassLaw::volume}, {"equal", engine::MassLaw::equal}},
            +[](Job& j) -> engine::MassLaw& { return j.agitation.masses; },
            "the grains' masses in this stage: ∝ d³ as in the DEM stage, or all equal (common in "
            "LS codes: the large grains move as fast as the small ones)");
        k.legacy = "volume";
        return k;
      }(),
  };
  t.rules = agitation_rules;
  return t;
}

// ---- [dem]
void dem_rules(Job& job, const RuleContext& c) {
  auto& d = job.dem;
  auto& o = d.options;
  if (o.active_skin > o.skin) c.fail("active_skin", "must be in (0, skin = " + fmt(o.skin) + "]");
  const double level = o.law.level();
  if (!c.given("continuation_start"))
    o.continuation_start = engine::dem::default_continuation_start(level);
  if (o.continuation_start > 0.0 && (o.continuation_start < 10.0 || o.continuation_start > level))
    c.fail("continuation_start",
           "must be 0 (no continuation) or in [10, stiffness = " + fmt(level) + "]");
  if (d.max_time <= o.phi_drift_window)
    c.fail("max_time", "must exceed phi_drift_window = " + fmt(o.phi_drift_window) + " τ");
  // The DEM's masses are ∝ d³: velocities drawn and collided with equal masses would start it with
  // a net momentum and the large grains 27× too hot.
  if (o.initial_velocity_scale > 0.0 && job.agitation.masses == engine::MassLaw::equal)
    c.fail("initial_velocity_scale",
           "must be 0 with [agitation] masses = \"equal\": the seed's velocities belong to equal "
           "masses, the DEM's masses are ∝ d³");
}

TableSpec dem_table() {
  using engine::dem::ContactLaw;
  TableSpec t{"dem", "The DEM compaction to equilibrium (stage 3; needed by `phistar run`)", false,
              ""};
  t.present = &Job::has_dem;
  KeySpec contact{"contact", KeyType::choice, "", "the normal contact law"};
  contact.choices = {"linear", "hertz"};
  contact.get = [](const Job& j) -> KeyValue {
    return std::string(j.dem.options.law.model() == ContactModel::hertz ? "hertz" : "linear");
  };
  contact.set = [](Job& j, const KeyValue& v) {
    auto& law = j.dem.options.law;
    law = law.with_model(std::get<std::string>(v) == "hertz" ? ContactModel::hertz
                                                             : ContactModel::linear);
  };
  KeySpec stiffness{"stiffness", KeyType::number, "",
                    "stiffness level κ = k_n/(P d), or (Ẽ/P)^(2/3) for Hertz"};
  stiffness.lo = 10, stiffness.hi = 1e9;
  stiffness.get = [](const Job& j) -> KeyValue { return j.dem.options.law.level(); };
  stiffness.set = [](Job& j, const KeyValue& v) {
    j.dem.options.law = j.dem.options.law.at_level(std::get<double>(v));
  };
  KeySpec damping{"damping_ratio", KeyType::number, "",
                  "fraction of the critical damping of each pair"};
  damping.lo = 0, damping.hi = 10;
  damping.get = [](const Job& j) -> KeyValue { return j.dem.options.law.damping_ratio(); };
  damping.set = [](Job& j, const KeyValue& v) {
    auto& law = j.dem.options.law;
    law = law.with_damping(std::get<double>(v), law.tensile_viscous());
  };
  KeySpec tensile{"tensile_viscous", KeyType::boolean, "",
                  "whether the viscous force may pull while the grains overlap (restitution 0)"};
  tensile.get = [](const Job& j) -> KeyValue { return j.dem.options.law.tensile_viscous(); };
  tensile.set = [](Job& j, const KeyValue& v) {
    auto& law = j.dem.options.law;
    law = law.with_damping(law.damping_ratio(), std::get<bool>(v));
  };
  KeySpec stress{"stress", KeyType::stresses, "any",
                 "prescribed σ11, σ22, σ33; the smallest is the stress scale P, the unit of every "
                 "stress, force and tolerance"};
  stress.get = [](const Job& j) -> KeyValue { return j.dem.options.target_stress; };
  stress.set = [](Job& j, const KeyValue& v) {
    j.dem.options.target_stress = std::get<engine::Vec3>(v);
  };
  t.keys = {
      contact,
      stiffness,
      damping,
      tensile,
      stress,
      number(
          "time_step_fraction", +[](Job& j) -> double& { return j.dem.options.time_step_fraction; },
          above(0, 0.1), "",
          "time step / small–small contact duration (at 0.14 the explicit dashpots of a dense "
          "network go unstable: the demo never settles)"),
      number(
          "skin", +[](Job& j) -> double& { return j.dem.options.skin; }, closed(0.2, 5), "d_min",
          "neighbour-list skin (≥ 0.2: the bond-order statistics use the lists)"),
      number(
          "active_skin", +[](Job& j) -> double& { return j.dem.options.active_skin; }, above(0, 5),
          "d_min",
          "gap below which a listed pair enters the force kernel (speed only: the same bits for "
          "any value)",
          kOutputOnly),
      number(
          "relaxation_time", +[](Job& j) -> double& { return j.dem.options.relaxation_time; },
          above(0, 1e3), "τ", "stress-controller time τ_c"),
      number(
          "deviatoric_relaxation_time",
          +[](Job& j) -> double& { return j.dem.options.deviatoric_relaxation_time; },
          closed(0, 1e3), "τ",
          "controller τ for the deviatoric part of the stress error (0: relaxation_time, in a "
          "continuation's stiffer stages relaxation_time · κ0/κ)"),
      number(
          "max_strain_rate", +[](Job& j) -> double& { return j.dem.options.max_strain_rate; },
          above(0, 1), "1/τ", "cap of |ε̇|"),
      number(
          "initial_velocity_scale",
          +[](Job& j) -> double& { return j.dem.options.initial_velocity_scale; }, closed(0, 10),
          "",
          "the seed's thermal velocities × this at the start "
          "(0: from rest; the paper does not say)"),
      number(
          "force_tolerance", +[](Job& j) -> double& { return j.dem.options.tolerances.force; },
          above(0, 1), "P⟨d⟩²", "max net force on a non-rattler"),
      [] {
        KeySpec k = choice<engine::dem::ForceCriterion>(
            "force_criterion",
            {{"elastic", engine::dem::ForceCriterion::elastic},
             {"total", engine::dem::ForceCriterion::total}},
            +[](Job& j) -> engine::dem::ForceCriterion& { return j.dem.options.force_criterion; },
            "the net force that force_tolerance bounds: the elastic contact forces alone (a "
            "static equilibrium) or the dynamics' net force, dashpots included (phistar's "
            "criterion before 2026-12-20, which files written without this key used)");
        k.legacy = "total";
        return k;
      }(),
      number(
          "stress_tolerance", +[](Job& j) -> double& { return j.dem.options.tolerances.stress; },
          above(0, 1), "", "max |σ_aa/σ*_a − 1|"),
      number(
          "kinetic_tolerance", +[](Job& j) -> double& { return j.dem.options.tolerances.kinetic; },
          above(0, 1), "P d³", "kinetic energy per grain"),
      number(
          "phi_drift_tolerance",
          +[](Job& j) -> double& { return j.dem.options.tolerances.phi_drift; }, above(0, 1), "",
          "max |ΔΦ| over phi_drift_window"),
      number(
          "phi_drift_window", +[](Job& j) -> double& { return j.dem.options.phi_drift_window; },
          above(0, 1e6), "τ", "the window of the Φ drift criterion"),
      number(
          "settle_damping", +[](Job& j) -> double& { return j.dem.options.settle_damping; },
          closed(0, 1e3), "1/τ",
          "drag rate on the fluctuating velocities once Φ has settled (0: none)"),
      number(
          "settle_drift", +[](Job& j) -> double& { return j.dem.options.settle_drift; },
          above(0, 1), "", "|ΔΦ| over phi_drift_window below which the settling drag switches on"),
      number("continuation_start",
             +[](Job& j) -> double& { return j.dem.options.continuation_start; }, closed(0, 1e9),
             "", "stiffness level κ of the first continuation stage (0: none)",
             {"1e4 when stiffness > 1e4, else 0"}),
      number(
          "continuation_factor",
          +[](Job& j) -> double& { return j.dem.options.continuation_factor; }, above(1, 1e3), "",
          "κ ratio between continuation stages"),
      number(
          "continuation_ramp", +[](Job& j) -> double& { return j.dem.options.continuation_ramp; },
          closed(0, 1e3), "τ", "time over which κ rises from one stage to the next"),
      number(
          "max_time", +[](Job& j) -> double& { return j.dem.max_time; }, above(0, 1e9), "τ",
          "cap of the compaction time (a sample stopped there is not equilibrated)", kOutputOnly),
      number(
          "progress_interval", +[](Job& j) -> double& { return j.dem.progress_interval; },
          above(0, 1e9), "τ", "time between progress lines", kOutputOnly),
      choice<std::string>(
          "partition", {{"grid", "grid"}, {"metis", "metis"}},
          +[](Job& j) -> std::string& { return j.dem.partition; },
          "the MPI split of the cell: a rank grid or METIS blocks (results identical, speed "
          "differs)",
          kOutputOnly),
  };
  t.rules = dem_rules;
  return t;
}

// ---- [loading]
/// The keys of each path: a key of the other path is refused, not ignored.
const std::vector<std::string> kStressStepKeys = {"ratio_step", "max_ratio", "refinements",
                                                  "step_max_time", "step_max_strain"};
const std::vector<std::string> kStrainRateKeys = {"inertial_number", "max_strain", "sample_strain",
                                                  "steady_strain"};

void loading_rules(Job& job, const RuleContext& c) {
  const auto& l = job.loading;
  if (!job.has_loading) return;  // (the rules of every table run)
  if (!job.has_dem) c.fail("path", "needs a [dem] table: the path starts from its equilibrium");
  const engine::Vec3& s = job.dem.options.target_stress;
  if (s[0] != s[1] || s[1] != s[2])
    c.fail("path",
           "starts from an isotropic equilibrium: [dem] stress must be three equal numbers, not [" +
               fmt(s[0]) + ", " + fmt(s[1]) + ", " + fmt(s[2]) + "]");
  const bool steps = l.stress_steps();
  for (const std::string& k : steps ? kStrainRateKeys : kStressStepKeys)
    if (c.given(k))
      c.fail(k, std::string("belongs to path = \"") + (steps ? "strain_rate" : "stress_steps") +
                    "\": one path, stress- or strain-controlled, drives the axis");
  if (!steps) {
    const engine::dem::StrainPathOptions& o = l.strain;
    if (o.sample_strain > o.max_strain)
      c.fail("sample_strain", "must be at most max_strain = " + fmt(o.max_strain));
    // The rows are at k Δε, k ≤ floor(ε_max / Δε): the critical state needs one at ε_steady or
    // past.
    const double last = engine::dem::StrainSchedule(o, 0.0, 1.0).samples() * o.sample_strain;
    if (std::abs(last - o.max_strain) > 1e-9 * o.max_strain) {
      char near[64];  // (%.12g: k Δε without the round-off of its product)
      std::snprintf(near, sizeof near, "%.12g or %.12g", last, last + o.sample_strain);
      c.fail("max_strain", (c.given("max_strain") ? "" : "(default " + fmt(o.max_strain) + ") ") +
                               std::string("must be a whole number of sample_strain = ") +
                               fmt(o.sample_strain) + " (the path ends on a row: " + near + ")");
    }
    if (o.steady_strain > last * (1.0 + 1e-9))
      c.fail("steady_strain", "must be at most the last row's strain " + fmt(last) +
                                  " (the critical state is averaged from it to the end)");
    // A row per check interval at most: rows at one time would repeat a state.
    if (o.sample_strain / o.inertial_number < engine::dem::DemSystem::kCheckInterval)
      c.fail("sample_strain",
             "must be at least inertial_number · " + fmt(engine::dem::DemSystem::kCheckInterval) +
                 " τ = " + fmt(o.inertial_number * engine::dem::DemSystem::kCheckInterval) +
                 " (a row per check interval at most)");
    // The lateral axes move at about I/2 or faster: within the controller's cap.
    if (o.inertial_number > 0.5 * job.dem.options.max_strain_rate)
      c.fail("inertial_number", "must be at most [dem] max_strain_rate / 2 = " +
                                    fmt(0.5 * job.dem.options.max_strain_rate) +
                                    " (the lateral axes follow at about I/2 within that cap)");
    return;
  }
  // (the plan's slack: max_ratio = 1 + ΔR as written is tried despite round-off)
  if (l.steps.max_ratio * (1.0 + 1e-12) < 1.0 + l.steps.ratio_step)
    c.fail("max_ratio", "must be at least 1 + ratio_step = " + fmt(1.0 + l.steps.ratio_step));
  // Each step restarts the Φ drift window: a shorter step could never be stable.
  if (l.steps.step_max_time <= job.dem.options.phi_drift_window)
    c.fail("step_max_time",
           "must exceed [dem] phi_drift_window = " + fmt(job.dem.options.phi_drift_window) + " τ");
}

TableSpec loading_table() {
  TableSpec t{"loading",
              "A deviatoric loading path after the isotropic equilibrium (docs/protocol.md §6): "
              "the major stress raised in steps to the loss of stability, or the axis compressed "
              "at a constant strain rate to the critical state",
              false, ""};
  t.present = &Job::has_loading;
  const auto on_steps = [](const Job& j) { return j.loading.stress_steps(); };
  const auto on_rate = [](const Job& j) { return !j.loading.stress_steps(); };
  t.keys = {
      choice<std::string>(
          "path", {{"stress_steps", "stress_steps"}, {"strain_rate", "strain_rate"}},
          +[](Job& j) -> std::string& { return j.loading.path; },
          "stress_steps: σ_axis = R·P, the other two at P, R raised by ratio_step, each step to "
          "equilibrium; strain_rate: the axis compressed at a constant rate, the other two at P"),
      integer(
          "axis", +[](Job& j) -> std::int64_t& { return j.loading.axis; }, 1, 3, "",
          "the major principal axis (1, 2, 3: x, y, z)"),
      number(
          "ratio_step", +[](Job& j) -> double& { return j.loading.steps.ratio_step; }, above(0, 1),
          "", "stress_steps: ΔR, the rise of R = σ_axis / P per step"),
      number(
          "max_ratio", +[](Job& j) -> double& { return j.loading.steps.max_ratio; }, above(1, 100),
          "", "stress_steps: the largest R tried (a path stable there ends without a bracket)"),
      integer(
          "refinements", +[](Job& j) -> std::int64_t& { return j.loading.refinements; }, 0, 30, "",
          "stress_steps: bisections of [last stable R, first unstable R], each from the last "
          "stable state"),
      number(
          "step_max_time", +[](Job& j) -> double& { return j.loading.steps.step_max_time; },
          above(0, 1e6), "τ",
          "stress_steps: a step not in equilibrium after this long is unstable"),
      number(
          "step_max_strain", +[](Job& j) -> double& { return j.loading.steps.step_max_strain; },
          above(0, 1), "",
          "stress_steps: a step whose strain along the axis grows past this (from the step's "
          "start) is unstable: the sample flows"),
      number(
          "inertial_number", +[](Job& j) -> double& { return j.loading.strain.inertial_number; },
          above(0, 1), "",
          "strain_rate: I = |ε̇| τ, τ = sqrt(m/(d P)) of the smallest grains: the compression rate"),
      number(
          "max_strain", +[](Job& j) -> double& { return j.loading.strain.max_strain; }, above(0, 2),
          "",
          "strain_rate: the axis's strain −ln(L/L0) at the end, a whole number of sample_strain"),
      number(
          "sample_strain", +[](Job& j) -> double& { return j.loading.strain.sample_strain; },
          above(0, 2), "", "strain_rate: the strain between two rows of path.csv"),
      number(
          "steady_strain", +[](Job& j) -> double& { return j.loading.strain.steady_strain; },
          above(0, 2), "",
          "strain_rate: the critical state is averaged over the rows from this strain on"),
  };
  for (KeySpec& k : t.keys) {
    const auto in = [&](const std::vector<std::string>& v) {
      return std::find(v.begin(), v.end(), k.name) != v.end();
    };
    if (in(kStressStepKeys)) k.shown = on_steps;
    if (in(kStrainRateKeys)) k.shown = on_rate;
  }
  t.rules = loading_rules;
  return t;
}

TableSpec series_table() {
  TableSpec t{"series", "How many independent samples `phistar run` makes", false, ""};
  t.keys = {integer(
      "samples", +[](Job& j) -> std::int64_t& { return j.series.samples; }, 1, 1e6, "",
      "number of independent samples M", kOutputOnly)};
  return t;
}

TableSpec output_table() {
  TableSpec t{"output", "Checkpoints, trajectory and progress lines", false, ""};
  t.keys = {
      number(
          "checkpoint_minutes", +[](Job& j) -> double& { return j.output.checkpoint_minutes; },
          closed(0, 1e6), "min", "wall-clock minutes between checkpoints, 0: none", kOutputOnly),
      integer(
          "checkpoint_steps", +[](Job& j) -> std::int64_t& { return j.output.checkpoint_steps; }, 0,
          static_cast<double>(INT64_MAX), "steps", "DEM steps between checkpoints, 0: none",
          kOutputOnly),
      integer(
          "trajectory_steps", +[](Job& j) -> std::int64_t& { return j.output.trajectory_steps; }, 0,
          static_cast<double>(INT64_MAX), "steps",
          "DEM steps between trajectory frames, 0: no trajectory", kOutputOnly),
      number(
          "progress_seconds", +[](Job& j) -> double& { return j.output.progress_seconds; },
          closed(1, 86400), "s",
          "longest wall-clock time between two progress lines of the seeding and DEM stages",
          kOutputOnly),
  };
  return t;
}

std::string type_name(const KeySpec& k) {
  switch (k.type) {
    case KeyType::number:
      return "number";
    case KeyType::integer:
      return "integer";
    case KeyType::boolean:
      return "boolean";
    case KeyType::text:
      return "string";
    case KeyType::choice:
      return "string";
    case KeyType::stresses:
      return "3 numbers";
    case KeyType::species:
      return "array of tables";
  }
  return "";
}

/// A Markdown table cell: its '|' escaped (|σ/σ* − 1| would split the row).
std::string cell(std::string text) {
  for (std::size_t at = 0; (at = text.find('|', at)) != std::string::npos; at += 2)
    text.replace(at, 1, "\\|");
  return text;
}

std::string value_text(const KeyValue& v) {
  if (const double* d = std::get_if<double>(&v)) return fmt(*d);
  if (const auto* i = std::get_if<std::int64_t>(&v)) return std::to_string(*i);
  if (const bool* b = std::get_if<bool>(&v)) return *b ? "true" : "false";
  if (const auto* s = std::get_if<std::string>(&v)) return "\"" + *s + "\"";
  if (const auto* a = std::get_if<engine::Vec3>(&v))
    return "[" + fmt((*a)[0]) + ", " + fmt((*a)[1]) + ", " + fmt((*a)[2]) + "]";
  return "";
}

}  // namespace

const std::vector<TableSpec>& job_schema() {
  static const std::vector<TableSpec> tables = {
      job_table(), system_table(),  placement_table(), agitation_table(),
      dem_table(), loading_table(), series_table(),    output_table()};
  return tables;
}

std::string allowed_text(const KeySpec& k) {
  switch (k.type) {
    case KeyType::number:
      return std::string(k.lo_open ? "(" : "[") + fmt(k.lo) + ", " + fmt(k.hi) +
             (k.hi_open ? ")" : "]");
    case KeyType::integer:
      return "[" + std::to_string(static_cast<std::int64_t>(k.lo)) + ", " +
             (k.hi >= static_cast<double>(INT64_MAX)
                  ? std::string("2^63 − 1")
                  : std::to_string(static_cast<std::int64_t>(k.hi))) +
             "]";
    case KeyType::boolean:
      return "true, false";
    case KeyType::text:
      return "any";
    case KeyType::choice: {
      std::string list;
      for (const auto& c : k.choices) list += (list.empty() ? "" : ", ") + ("\"" + c + "\"");
      return list;
    }
    case KeyType::stresses:
      return "three positive numbers";
    case KeyType::species:
      return "diameter > 0, count ≥ 1 per species";
  }
  return "";
}

std::string job_keys_markdown() {
  const Job defaults;
  std::ostringstream out;
  out << "# Job keys\n\n"
         "Every key a job file takes, generated from the program's own table of keys (`phistar "
         "keys`; a test fails when this file and the program differ). A key not listed here is "
         "an error, as is a value outside its allowed range. `phistar check JOB.toml` prints a "
         "job with every default filled in. Keys marked *no* under *trajectory* do not change a "
         "sample's trajectory: a checkpoint continues under a job that differs only in them.\n"
         "Units: d_min is the smallest diameter, P the stress scale (the smallest prescribed "
         "stress), τ = √(m_min / (d_min P)); see docs/protocol.md.\n";
  for (const TableSpec& t : job_schema()) {
    out << "\n## [" << t.name << "]" << (t.required ? " (required)" : "") << "\n\n"
        << t.meaning << ".\n\n"
        << "| key | type | default | unit | allowed | trajectory | meaning |\n"
        << "|---|---|---|---|---|---|---|\n";
    for (const KeySpec& k : t.keys) {
      std::string def = k.default_text;
      if (def.empty()) def = "`" + value_text(k.get(defaults)) + "`";
      out << "| `" << k.name << "` | " << type_name(k) << " | " << cell(def) << " | "
          << (k.unit.empty() ? "–" : cell(k.unit)) << " | " << cell(allowed_text(k)) << " | "
          << (k.trajectory ? "yes" : "no") << " | " << cell(k.meaning) << " |\n";
    }
  }
  out << "\n## [sweep]\n\n"
         "Dotted job keys with lists of values, e.g. `\"system.n\" = [352, 704]`: every "
         "combination (the first key varying slowest) is a series of its own, in "
         "`OUTDIR/<key>=<value>_…/` (docs/user-guide.md).\n";
  return out.str();
}

}  // namespace phistar::io
