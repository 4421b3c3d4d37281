// SPDX-License-Identifier: MIT
#include "job.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <numbers>
#include <set>
#include <sstream>
#include <vector>

#include <toml++/toml.h>

#include "job_error.hpp"

namespace phistar::io {

namespace {

const double kFccMax = std::numbers::pi / (3.0 * std::numbers::sqrt2);
/// Stiffness level above which a job's compaction starts with a stiffness continuation from this
/// level by default.
constexpr double kDirectStiffnessLimit = 1e4;

std::string fmt(double v) { return format_number(v); }

/// A value as the user wrote it, for messages.
std::string render(const toml::node& n) {
  if (n.is_table()) return "{table}";
  if (auto f = n.value_exact<double>()) return fmt(*f);
  if (auto s = n.value_exact<std::string>()) return "\"" + *s + "\"";
  std::ostringstream out;
  if (auto a = n.as_array())
    out << *a;
  else
    n.visit([&](auto&& v) { out << v; });
  return out.str();
}

/// One TOML table under validation: typed getters that record which keys were read, then reject the
/// rest.
class Section {
 public:
  Section(const toml::table* t, std::string prefix, Job& job, long line)
      : t_(t), prefix_(std::move(prefix)), job_(job), line_(line) {}

  bool present() const { return t_ != nullptr; }
  bool has(const std::string& key) const { return t_ && t_->contains(key); }
  std::string dotted(const std::string& key) const {
    return prefix_.empty() ? key : prefix_ + "." + key;
  }
  long line() const { return line_; }

  const toml::node* take(const std::string& key) {
    allowed_.push_back(key);
    if (!t_) return nullptr;
    const toml::node* n = t_->get(key);
    if (n) {
      seen_.insert(key);
      if (n->source().begin.line > 0)
        job_.lines[dotted(key)] = static_cast<long>(n->source().begin.line);
    }
    return n;
  }

  [[noreturn]] void fail(const std::string& key, const toml::node* n,
                         const std::string& allowed) const {
    throw JobError(job_.file, n ? line_of(key, *n) : line_, dotted(key),
                   n ? render(*n) : std::string(), allowed);
  }

  /// A node's line; a value put in place by a sweep has none, and the sweep's line was recorded for
  /// it instead.
  long line_of(const std::string& key, const toml::node& n) const {
    if (n.source().begin.line > 0) return static_cast<long>(n.source().begin.line);
    const auto it = job_.lines.find(dotted(key));
    return it != job_.lines.end() ? it->second : line_;
  }

  /// A float key (integers accepted) within [lo, hi] with open/closed ends.
  std::optional<double> number(const std::string& key, double lo, double hi, bool lo_open,
                               bool hi_open, const std::string& what) {
    const toml::node* n = take(key);
    if (!n) return std::nullopt;
    double v;
    if (auto f = n->value_exact<double>())
      v = *f;
    else if (auto i = n->value_exact<std::int64_t>())
      v = static_cast<double>(*i);
    else
      fail(key, n, "must be a number (" + what + ")");
    const bool ok =
        std::isfinite(v) && (lo_open ? v > lo : v >= lo) && (hi_open ? v < hi : v <= hi);
    if (!ok)
      fail(key, n,
           "must be in " + std::string(lo_open ? "(" : "[") + fmt(lo) + ", " + fmt(hi) +
               (hi_open ? ")" : "]") + " (" + what + ")");
    return v;
  }

  std::optional<std::int64_t> integer(const std::string& key, std::int64_t lo, std::int64_t hi,
                                      const std::string& what) {
    const toml::node* n = take(key);
    if (!n) return std::nullopt;
    auto i = n->value_exact<std::int64_t>();
    if (!i) fail(key, n, "must be an integer (" + what + ")");
    if (*i < lo || *i > hi)
      fail(key, n,
           "must be an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "] (" +
               what + ")");
    return *i;
  }

  std::optional<std::string> text(const std::string& key) {
    const toml::node* n = take(key);
    if (!n) return std::nullopt;
    auto s = n->value_exact<std::string>();
    if (!s) fail(key, n, "must be a string");
    return *s;
  }

  std::optional<std::string> choice(const std::string& key,
                                    const std::vector<std::string>& options) {
    const toml::node* n = take(key);
    if (!n) return std::nullopt;
    auto s = n->value_exact<std::string>();
    std::string list;
    for (const auto& o : options) list += (list.empty() ? "" : ", ") + ("\"" + o + "\"");
    if (!s || std::find(options.begin(), options.end(), *s) == options.end())
      fail(key, n, "must be one of " + list);
    return *s;
  }

  /// Rejects every key that no getter asked for.
  void reject_unknown() const {
    if (!t_) return;
    for (auto&& [k, v] : *t_) {
      const std::string key(k.str());
      if (seen_.count(key)) continue;
      std::string list;
      for (const auto& a : allowed_) list += (list.empty() ? "" : ", ") + a;
      long line = static_cast<long>(k.source().begin.line);
      if (line == 0)  // a key put in place by a sweep: the sweep's line
        if (const auto it = job_.lines.find(dotted(key)); it != job_.lines.end()) line = it->second;
      throw JobError(
          job_.file, line, dotted(key), render(v),
          "unknown key" +
              (list.empty() ? std::string() : " (allowed in [" + prefix_ + "]: " + list + ")"));
    }
  }

 private:
  const toml::table* t_;
  std::string prefix_;
  Job& job_;
  long line_;
  std::set<std::string> seen_;
  std::vector<std::string> allowed_;
};

Section section(const toml::table& root, const std::string& name, Job& job) {
  const toml::node* n = root.get(name);
  if (!n) return Section(nullptr, name, job, 1);
  const long line = static_cast<long>(n->source().begin.line);
  if (!n->is_table())
    throw JobError(job.file, line, name, render(*n), "must be a table [" + name + "]");
  job.lines[name] = line;
  return Section(n->as_table(), name, job, line);
}

Section required_section(const toml::table& root, const std::string& name, Job& job,
                         const std::string& hint) {
  Section s = section(root, name, job);
  if (!s.present())
    throw JobError(job.file, 1, name, "", "missing table [" + name + "] (" + hint + ")");
  return s;
}

void read_system(const toml::table& root, Job& job) {
  Section s = required_section(root, "system", job, "give n, or [[system.species]]");
  auto& sys = job.system;
  const toml::node* species = s.take("species");
  const auto n = s.integer("n", 2, 100000000, "total number of grains");
  const auto ratio = s.number("size_ratio", 1.0, 100.0, false, false, "D/d of the binary mixture");
  const auto p = s.number("large_fraction", 0.0, 1.0, false, true,
                          "solid volume fraction p of the large grains");
  const auto n_large =
      s.integer("n_large", 0, 100000000, "expected N2, checked against the rounding of the helper");
  s.reject_unknown();
  if (species) {
    for (const char* helper : {"n", "size_ratio", "large_fraction", "n_large"})
      if (s.has(helper))
        s.fail(helper, s.take(helper),
               "give either [[system.species]] or the binary helper (n, size_ratio, "
               "large_fraction), not both");
    const toml::array* arr = species->as_array();
    if (!arr || arr->empty() || !arr->is_array_of_tables())
      s.fail("species", species,
             "must be a non-empty array of tables [[system.species]] with diameter and count");
    sys.explicit_species = true;
    int index = 0;
    for (const toml::node& item : *arr) {
      Section sp(item.as_table(), "system.species[" + std::to_string(index++) + "]", job,
                 static_cast<long>(item.source().begin.line));
      const auto d =
          sp.number("diameter", 0.0, 1e6, true, false, "grain diameter, any length unit");
      const auto c = sp.integer("count", 1, 100000000, "number of grains of this species");
      sp.reject_unknown();
      if (!d || !c)
        sp.fail(d ? "count" : "diameter", nullptr, "required in every [[system.species]]");
      sys.composition.species.push_back({*d, *c});
    }
    auto& list = sys.composition.species;
    std::sort(list.begin(), list.end(),
              [](const auto& a, const auto& b) { return a.diameter < b.diameter; });
    for (std::size_t k = 1; k < list.size(); ++k)
      if (list[k].diameter == list[k - 1].diameter)
        s.fail("species", species, "two species share the diameter " + fmt(list[k].diameter));
    const double d0 = list.front().diameter;
    for (auto& sp : list) sp.diameter /= d0;  // the smallest diameter is the length unit
    sys.n = sys.composition.total();
    sys.size_ratio = list.back().diameter;
    sys.large_fraction = list.size() > 1 ? sys.composition.volume_fraction(list.size() - 1) : 0.0;
    return;
  }
  if (!n) s.fail("n", nullptr, "required: the number of grains (or list [[system.species]])");
  sys.n = *n;
  if (ratio) sys.size_ratio = *ratio;
  if (p) sys.large_fraction = *p;
  if (sys.large_fraction > 0.0 && sys.size_ratio == 1.0)
    s.fail("size_ratio", s.take("size_ratio"), "must exceed 1 when large_fraction > 0");
  try {
    sys.composition = engine::binary_composition(sys.n, sys.size_ratio, sys.large_fraction);
  } catch (const std::invalid_argument& e) {
    s.fail("large_fraction", s.take("large_fraction"), e.what());
  }
  if (sys.large_fraction > 0.0 && sys.composition.species.size() < 2)
    s.fail("large_fraction", s.take("large_fraction"),
           "rounds to no large grain for n = " + std::to_string(sys.n));
  if (n_large) {
    const std::int64_t got =
        sys.composition.species.size() > 1 ? sys.composition.species[1].count : 0;
    if (got != *n_large)
      s.fail("n_large", s.take("n_large"),
             "inconsistent with n, size_ratio and large_fraction, which give N2 = " +
                 std::to_string(got));
  }
}

void read_placement(const toml::table& root, Job& job) {
  Section s = required_section(root, "placement", job, "kind, phi");
  auto& pl = job.placement;
  const auto kind = s.choice("kind", {"random", "fcc"});
  if (kind) pl.kind = *kind == "fcc" ? engine::PlacementKind::fcc : engine::PlacementKind::random;
  const auto phi = s.number("phi", 0.0, kFccMax, true, false, "initial packing fraction Φ0");
  const auto failures = s.integer("max_failures", 1, 1000000000000,
                                  "consecutive failed random tries per grain before giving up");
  s.reject_unknown();
  if (!phi) s.fail("phi", nullptr, "required: the initial packing fraction Φ0");
  pl.phi = *phi;
  if (failures) pl.max_failures = *failures;
  if (pl.kind == engine::PlacementKind::random && pl.phi > 0.45)
    s.fail("phi", s.take("phi"),
           "random sequential addition cannot reach Φ0 > 0.45 (it jams near 0.38 for one size); "
           "use kind = \"fcc\" or a lower phi");
  if (pl.kind == engine::PlacementKind::fcc) {
    if (job.system.composition.species.size() != 1)
      s.fail("kind", s.take("kind"), "an FCC lattice needs a single species (large_fraction = 0)");
    const std::int64_t n = job.system.n;
    const auto cells = std::llround(std::cbrt(static_cast<double>(n) / 4.0));
    if (4 * cells * cells * cells != n)
      s.fail("kind", s.take("kind"),
             "an FCC lattice needs system.n = 4·k³ (e.g. 500, 1372, 2916, 4000); n = " +
                 std::to_string(n));
  }
}

void read_agitation(const toml::table& root, Job& job) {
  Section s = required_section(root, "agitation", job, "mode = \"grow\" or \"mix\"");
  auto& ag = job.agitation;
  const auto mode = s.choice("mode", {"grow", "mix"});
  if (mode) ag.mode = *mode == "mix" ? engine::AgitationMode::mix : engine::AgitationMode::grow;
  const auto phi =
      s.number("phi", 0.0, kFccMax, true, true, "final packing fraction Φ1 of the growth");
  const auto rate =
      s.number("growth_rate", 0.0, 10.0, true, false, "γ = (d d_min/dt) / sqrt(kT/m_min)");
  const auto ncoll = s.number("collisions_per_grain", 0.0, 1e9, true, false, "collisions / N");
  const auto guess =
      s.number("growth_constant", 0.0, 1e3, true, false,
               "first guess of c = γ · collisions_per_grain, where the rate search starts");
  const auto tol = s.number("target_tolerance", 0.0, 1.0, true, true,
                            "relative tolerance on the collision target");
  const auto iters =
      s.integer("max_iterations", 1, 50, "growth runs allowed to hit the collision target");
  const auto skin =
      s.number("skin", 0.0, 5.0, true, false, "neighbour-shell thickness in smallest diameters");
  const auto dilute =
      s.number("dilute_skin", 0.0, 5.0, false, false, "extra shell thickness × Φ at low density");
  const auto ttol = s.number("temperature_tolerance", 0.0, 1.0, true, true,
                             "relative temperature drift before rescaling");
  const auto zmax = s.number("max_reduced_pressure", 10.0, 1e12, false, false,
                             "Z = PV/NkT at which a growth counts as jammed");
  s.reject_unknown();
  if (zmax) ag.max_reduced_pressure = *zmax;
  if (tol) ag.target_tolerance = *tol;
  if (iters) ag.max_iterations = *iters;
  if (skin) ag.skin = *skin;
  if (dilute) ag.dilute_skin = *dilute;
  if (ttol) ag.temperature_tolerance = *ttol;
  if (ag.mode == engine::AgitationMode::mix) {
    if (phi)
      s.fail("phi", s.take("phi"),
             "mixing runs at the placement's packing fraction; remove phi or use mode = \"grow\"");
    if (rate) s.fail("growth_rate", s.take("growth_rate"), "only meaningful with mode = \"grow\"");
    if (guess)
      s.fail("growth_constant", s.take("growth_constant"), "only meaningful with mode = \"grow\"");
    if (!ncoll)
      s.fail("collisions_per_grain", nullptr,
             "required with mode = \"mix\": the length of the mixing run");
    ag.collisions_per_grain = *ncoll;
    return;
  }
  if (!phi) s.fail("phi", nullptr, "required with mode = \"grow\": the final packing fraction Φ1");
  ag.phi = *phi;
  if (ag.phi <= job.placement.phi)
    s.fail("phi", s.take("phi"),
           "must exceed placement.phi = " + fmt(job.placement.phi) + " for a growth");
  if (rate && ncoll)
    s.fail("collisions_per_grain", s.take("collisions_per_grain"),
           "give growth_rate or collisions_per_grain (a target for choosing the rate), not both");
  if (!rate && !ncoll)
    s.fail("growth_rate", nullptr, "give growth_rate, or collisions_per_grain as a target");
  if (guess && !ncoll)
    s.fail("growth_constant", s.take("growth_constant"),
           "guides the search for a rate that hits collisions_per_grain; with a fixed growth_rate "
           "there is none");
  if (rate) ag.growth_rate = *rate;
  if (ncoll) ag.collisions_per_grain = *ncoll;
  if (guess) ag.growth_constant = *guess;
}

void read_dem(const toml::table& root, Job& job) {
  Section s = section(root, "dem", job);
  if (!s.present()) return;
  job.has_dem = true;
  auto& d = job.dem;
  auto& o = d.options;
  const auto contact = s.choice("contact", {"linear", "hertz"});
  const auto kappa = s.number("stiffness", 10.0, 1e9, false, false,
                              "stiffness level κ = k_n/(P d), or (Ẽ/P)^(2/3) for Hertz");
  const auto zeta = s.number("damping_ratio", 0.0, 10.0, false, false,
                             "fraction of the critical damping of each pair");
  const toml::node* tensile = s.take("tensile_viscous");
  const toml::node* stress = s.take("stress");
  const auto dt = s.number("time_step_fraction", 0.0, 0.2, true, false,
                           "time step / small–small contact duration");
  const auto skin =
      s.number("skin", 0.2, 5.0, false, false,
               "neighbour-list skin in d (≥ 0.2: the bond-order statistics use the lists)");
  const auto active = s.number("active_skin", 0.0, 5.0, true, false,
                               "gap (d) below which a listed pair enters the force kernel");
  const auto tau_c =
      s.number("relaxation_time", 0.0, 1e3, true, false, "pressure-controller time τ_c, in τ");
  const auto tau_shape =
      s.number("deviatoric_relaxation_time", 0.0, 1e3, false, false,
               "controller τ for the deviatoric part of the stress error, in τ (0: "
               "relaxation_time, in a continuation's stiffer stages relaxation_time · κ0/κ)");
  const auto rate = s.number("max_strain_rate", 0.0, 1.0, true, false, "cap of |ε̇|, in 1/τ");
  const auto ftol = s.number("force_tolerance", 0.0, 1.0, true, false,
                             "max net force on a non-rattler / (P⟨d⟩²)");
  const auto stol = s.number("stress_tolerance", 0.0, 1.0, true, false, "max |σ_aa/P_a − 1|");
  const auto ktol =
      s.number("kinetic_tolerance", 0.0, 1.0, true, false, "kinetic energy per grain / (P d³)");
  const auto ptol =
      s.number("phi_drift_tolerance", 0.0, 1.0, true, false, "max |ΔΦ| over phi_drift_window");
  const auto pwin = s.number("phi_drift_window", 0.0, 1e6, true, false, "in τ");
  const auto settle =
      s.number("settle_damping", 0.0, 1e3, false, false,
               "drag rate (1/τ) on the fluctuating velocities once Φ has settled (0: none)");
  const auto settle_drift =
      s.number("settle_drift", 0.0, 1.0, true, false,
               "|ΔΦ| over phi_drift_window below which the settling drag switches on");
  const auto cstart = s.number("continuation_start", 0.0, 1e9, false, false,
                               "stiffness level κ of the first continuation stage (0: none; "
                               "default 1e4 when stiffness > 1e4)");
  const auto cfactor =
      s.number("continuation_factor", 1.0, 1e3, true, false, "κ ratio between continuation stages");
  const auto cramp = s.number("continuation_ramp", 0.0, 1e3, false, false,
                              "τ over which κ rises from one stage to the next");
  const auto tmax = s.number("max_time", 0.0, 1e9, true, false, "cap of the compaction time, in τ");
  const auto every =
      s.number("progress_interval", 0.0, 1e9, true, false, "τ between progress lines");
  const auto partition = s.choice("partition", {"grid", "metis"});
  s.reject_unknown();
  if (partition) d.partition = *partition;
  if (contact)
    o.law.model =
        *contact == "hertz" ? engine::dem::ContactModel::hertz : engine::dem::ContactModel::linear;
  if (kappa) d.stiffness_level = *kappa;
  o.law.stiffness = o.law.model == engine::dem::ContactModel::hertz
                        ? std::pow(d.stiffness_level, 1.5)
                        : d.stiffness_level;
  if (zeta) o.law.damping_ratio = *zeta;
  if (tensile) {
    auto b = tensile->value_exact<bool>();
    if (!b) s.fail("tensile_viscous", tensile, "must be true or false");
    o.law.tensile_viscous = *b;
  }
  if (stress) {
    const toml::array* a = stress->as_array();
    bool ok = a && a->size() == 3;
    for (std::size_t k = 0; ok && k < 3; ++k) {
      auto v = a->get(k)->value<double>();
      ok = v && *v > 0.0 && std::isfinite(*v);
      if (ok) o.target_stress[k] = *v;
    }
    if (!ok)
      s.fail("stress", stress, "must be three positive numbers: σ11, σ22, σ33 in units of P");
  }
  if (dt) o.time_step_fraction = *dt;
  if (skin) o.skin = *skin;
  if (active) o.active_skin = *active;
  if (o.active_skin > o.skin)
    s.fail("active_skin", s.take("active_skin"), "must be in (0, skin = " + fmt(o.skin) + "]");
  if (tau_c) o.relaxation_time = *tau_c;
  if (tau_shape) o.deviatoric_relaxation_time = *tau_shape;
  if (rate) o.max_strain_rate = *rate;
  if (ftol) o.force_tolerance = *ftol;
  if (stol) o.stress_tolerance = *stol;
  if (ktol) o.kinetic_tolerance = *ktol;
  if (ptol) o.phi_drift_tolerance = *ptol;
  if (pwin) o.phi_drift_window = *pwin;
  if (settle) o.settle_damping = *settle;
  if (settle_drift) o.settle_drift = *settle_drift;
  // Above κ = 1e4 (the paper's κ) a run equilibrates at 1e4 first, then stiffens: 3.3–5.4× fewer
  // steps at κ = 1e5 than a direct run, Φ* consistent with it on the series means, each sample its
  // κ = 1e4 Φ* less the elastic change (bench/RESULTS.md, 2026-12-14, eleventh session). An
  // explicit 0 asks for the direct run.
  o.continuation_start =
      cstart ? *cstart : (d.stiffness_level > kDirectStiffnessLimit ? kDirectStiffnessLimit : 0.0);
  if (cfactor) o.continuation_factor = *cfactor;
  if (cramp) o.continuation_ramp = *cramp;
  if (o.continuation_start > 0.0 &&
      (o.continuation_start < 10.0 || o.continuation_start > d.stiffness_level))
    s.fail("continuation_start", s.take("continuation_start"),
           "must be 0 (no continuation) or in [10, stiffness = " + fmt(d.stiffness_level) + "]");
  if (tmax) d.max_time = *tmax;
  if (every) d.progress_interval = *every;
  if (d.max_time <= o.phi_drift_window)
    s.fail("max_time", s.take("max_time"),
           "must exceed phi_drift_window = " + fmt(o.phi_drift_window) + " τ");
}

void read_series(const toml::table& root, Job& job) {
  Section s = section(root, "series", job);
  if (!s.present()) return;
  const auto m = s.integer("samples", 1, 1000000, "number of independent samples M");
  s.reject_unknown();
  if (m) job.series.samples = *m;
}

void read_output(const toml::table& root, Job& job) {
  Section s = section(root, "output", job);
  if (!s.present()) return;
  const auto minutes = s.number("checkpoint_minutes", 0.0, 1e6, false, false,
                                "wall-clock minutes between checkpoints, 0: none");
  const auto steps =
      s.integer("checkpoint_steps", 0, INT64_MAX, "DEM steps between checkpoints, 0: none");
  const auto frames = s.integer("trajectory_steps", 0, INT64_MAX,
                                "DEM steps between trajectory frames, 0: no trajectory");
  s.reject_unknown();
  if (minutes) job.output.checkpoint_minutes = *minutes;
  if (steps) job.output.checkpoint_steps = *steps;
  if (frames) job.output.trajectory_steps = *frames;
}

}  // namespace

engine::dem::DemOptions Job::dem_options() const {
  if (!has_dem)
    throw JobError(file, 1, "dem", "",
                   "missing table [dem] (contact, stiffness, …): `phistar run` needs it");
  return dem.options;
}

long Job::line_of(const std::string& key) const {
  if (auto it = lines.find(key); it != lines.end()) return it->second;
  if (auto dot = key.find('.'); dot != std::string::npos)
    if (auto it = lines.find(key.substr(0, dot)); it != lines.end()) return it->second;
  return 1;
}

toml::table parse_toml(const std::string& text, const std::string& name) {
  try {
    return toml::parse(text, name);
  } catch (const toml::parse_error& e) {
    throw JobError(name, static_cast<long>(e.source().begin.line), "", "",
                   "TOML syntax error: " + std::string(e.description()));
  }
}

/// The job of one table (a whole file, or one point of a sweep with its values put in place).
/// `lines`: lines of values that carry no source (a sweep's), by dotted key.
Job parse_table(const toml::table& root, const std::string& name,
                const std::map<std::string, long>& lines = {}) {
  Job job;
  job.file = name;
  job.lines = lines;
  Section head = section(root, "job", job);
  const auto jname = head.text("name");
  const auto description = head.text("description");
  const auto seed =
      head.integer("seed", 0, INT64_MAX, "random seed of the job; sample k uses stream k");
  head.reject_unknown();
  job.name = jname ? *jname : std::string();
  if (description) job.description = *description;
  if (seed) job.seed = static_cast<std::uint64_t>(*seed);
  read_system(root, job);
  read_placement(root, job);
  read_agitation(root, job);
  read_dem(root, job);
  read_series(root, job);
  read_output(root, job);
  for (auto&& [k, v] : root) {
    const std::string key(k.str());
    if (key == "job" || key == "system" || key == "placement" || key == "agitation" ||
        key == "dem" || key == "series" || key == "output")
      continue;
    throw JobError(name, static_cast<long>(k.source().begin.line), key, render(v),
                   "unknown table (allowed: [job], [system], [placement], [agitation], [dem], "
                   "[series], [output], [sweep])");
  }
  return job;
}

/// One swept key: its dotted path, where it was written, and its values.
struct SweepKey {
  std::string key;
  const toml::array* values;
  long line, column;
};

/// The leaves of [sweep] (written `"system.n" = [...]` or `system.n = [...]`, a nested table), each
/// checked to be a non-empty list of distinct values of a key of a job table.
void sweep_keys(const toml::table& t, const std::string& prefix, const std::string& file,
                std::vector<SweepKey>& out) {
  static const std::set<std::string> tables = {"job", "system", "placement", "agitation",
                                               "dem", "series", "output"};
  for (auto&& [k, v] : t) {
    const std::string key =
        prefix.empty() ? std::string(k.str()) : prefix + "." + std::string(k.str());
    const long line = static_cast<long>(k.source().begin.line);
    if (const toml::table* sub = v.as_table()) {
      sweep_keys(*sub, key, file, out);
      continue;
    }
    const auto dot = key.find('.');
    if (dot == std::string::npos || !tables.count(key.substr(0, dot)))
      throw JobError(
          file, line, "sweep." + key, render(v),
          "a swept key names a key of a job table, e.g. \"system.n\" = [352, 704] or "
          "\"system.large_fraction\" = "
          "[0.3, 0.5, 0.7] (tables: job, system, placement, agitation, dem, series, output)");
    const toml::array* values = v.as_array();
    if (!values || values->empty() || values->is_array_of_tables())
      throw JobError(file, line, "sweep." + key, render(v),
                     "must be a non-empty list of the values the key takes");
    for (std::size_t a = 0; a < values->size(); ++a)
      for (std::size_t b = 0; b < a; ++b)
        if (render(*values->get(a)) == render(*values->get(b)))
          throw JobError(file, line, "sweep." + key, render(v),
                         "lists " + render(*values->get(a)) + " twice");
    out.push_back({key, values, line, static_cast<long>(k.source().begin.column)});
  }
}

/// A value as a folder-name fragment: its text without quotes, '/' and spaces replaced.
std::string folder_text(const toml::node& n) {
  std::string s = n.is_string() ? *n.value<std::string>() : render(n);
  for (char& c : s)
    if (c == '/' || c == ' ' || c == '\\') c = '_';
  return s;
}

/// Puts `value` at the dotted `key` of `root` (creating tables on the way).
bool assign(toml::table& root, const std::string& key, const toml::node& value) {
  toml::table* t = &root;
  std::size_t at = 0;
  for (auto dot = key.find('.'); dot != std::string::npos; at = dot + 1, dot = key.find('.', at)) {
    const std::string part = key.substr(at, dot - at);
    if (!t->contains(part)) t->insert(part, toml::table{});
    toml::table* next = t->get(part)->as_table();
    if (!next) return false;
    t = next;
  }
  value.visit([&](auto&& v) { t->insert_or_assign(key.substr(at), v); });
  return true;
}

std::vector<Job> parse_jobs(const std::string& text, const std::string& name) {
  toml::table root = parse_toml(text, name);
  const toml::node* sweep = root.get("sweep");
  if (!sweep) return {parse_table(root, name)};
  const long sweep_line = static_cast<long>(sweep->source().begin.line);
  if (!sweep->is_table())
    throw JobError(name, sweep_line, "sweep", render(*sweep), "must be a table [sweep]");
  std::vector<SweepKey> keys;
  sweep_keys(*sweep->as_table(), "", name, keys);
  for (std::size_t a = 0; a < keys.size(); ++a)
    for (std::size_t b = 0; b < a; ++b)
      if (keys[a].key == keys[b].key)
        throw JobError(name, std::max(keys[a].line, keys[b].line), "sweep." + keys[a].key, "",
                       "is swept twice");
  // toml++ iterates a table in key order: put the keys back in the order they were written
  std::sort(keys.begin(), keys.end(), [](const SweepKey& a, const SweepKey& b) {
    return a.line != b.line ? a.line < b.line : a.column < b.column;
  });
  if (keys.empty())
    throw JobError(name, sweep_line, "sweep", "",
                   "lists no key: give e.g. \"system.n\" = [352, 704]");
  std::size_t points = 1;
  for (const auto& k : keys) points *= k.values->size();
  if (points > 10000)
    throw JobError(name, sweep_line, "sweep", "",
                   std::to_string(points) + " combinations: at most 10000");
  // Folder labels use the last part of each key unless two keys share it.
  std::map<std::string, int> last_uses;
  auto last = [](const std::string& k) { return k.substr(k.rfind('.') + 1); };
  for (const auto& k : keys) ++last_uses[last(k.key)];
  std::vector<Job> jobs;
  std::set<std::string> labels;
  for (std::size_t point = 0; point < points; ++point) {
    // Parsed again for each point rather than copied: toml++ drops the source positions of copied
    // nodes, and every error must name its line.
    toml::table t = parse_toml(text, name);
    t.erase("sweep");
    std::vector<SweepValue> values;
    std::map<std::string, long> lines;
    std::string label;
    std::size_t rest = point;
    for (std::size_t k = keys.size(); k-- > 0;) {  // the first key varies slowest
      const toml::node& v = *keys[k].values->get(rest % keys[k].values->size());
      rest /= keys[k].values->size();
      const toml::node* held = t.at_path(keys[k].key).node();
      if (held && held->is_table())
        throw JobError(name, keys[k].line, "sweep." + keys[k].key, render(v),
                       "names a table, not a key");
      if (!assign(t, keys[k].key, v))
        throw JobError(name, keys[k].line, "sweep." + keys[k].key, render(v),
                       "its path goes through a key that is not a table");
      values.insert(values.begin(), {keys[k].key, render(v)});
      lines[keys[k].key] =
          v.source().begin.line > 0 ? static_cast<long>(v.source().begin.line) : keys[k].line;
      const std::string part =
          (last_uses[last(keys[k].key)] > 1 ? keys[k].key : last(keys[k].key)) + "=" +
          folder_text(v);
      label = label.empty() ? part : part + "_" + label;
    }
    if (!labels.insert(label).second)
      throw JobError(name, sweep_line, "sweep", "",
                     "two series would share the folder " + label +
                         " (values that differ only by '/', ' ' or '\\\\')");
    Job job = parse_table(t, name, lines);
    job.sweep = std::move(values);
    job.sweep_label = label;
    jobs.push_back(std::move(job));
  }
  return jobs;
}

Job parse_job(const std::string& text, const std::string& name) {
  const toml::table root = parse_toml(text, name);
  if (const toml::node* sweep = root.get("sweep"))
    throw JobError(name, static_cast<long>(sweep->source().begin.line), "sweep", "",
                   "this file is a sweep of several series: `phistar run` runs them all, `phistar "
                   "check` lists them");
  return parse_table(root, name);
}

namespace {
std::string read_job_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw JobError(path, 0, "", "", "cannot read the job file");
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

/// A job without a name is named after its file; each point of a sweep after the job and its label.
void name_jobs(std::vector<Job>& jobs, const std::string& path) {
  for (Job& job : jobs) {
    if (job.name.empty()) {
      const auto slash = path.find_last_of('/');
      std::string stem = path.substr(slash == std::string::npos ? 0 : slash + 1);
      if (auto dot = stem.rfind('.'); dot != std::string::npos) stem.resize(dot);
      job.name = stem;
    }
    if (!job.sweep_label.empty()) job.name += ":" + job.sweep_label;
  }
}
}  // namespace

std::vector<Job> load_jobs(const std::string& path) {
  std::vector<Job> jobs = parse_jobs(read_job_file(path), path);
  name_jobs(jobs, path);
  return jobs;
}

Job load_job(const std::string& path) {
  std::vector<Job> jobs{parse_job(read_job_file(path), path)};
  name_jobs(jobs, path);
  return jobs.front();
}

engine::SeedSpec Job::seed_spec(std::uint64_t sample) const {
  engine::SeedSpec s;
  s.composition = system.composition;
  s.seed = seed;
  s.stream = sample;
  s.placement = placement.kind;
  s.phi0 = placement.phi;
  s.max_failures = placement.max_failures;
  s.mode = agitation.mode;
  s.phi1 = agitation.mode == engine::AgitationMode::grow ? agitation.phi : placement.phi;
  s.growth_rate = agitation.growth_rate;
  s.collisions_per_grain = agitation.collisions_per_grain;
  s.target_tolerance = agitation.target_tolerance;
  s.max_iterations = static_cast<int>(agitation.max_iterations);
  s.first_guess_c = agitation.growth_constant;
  s.edmd.skin = agitation.skin;
  s.edmd.dilute_skin = agitation.dilute_skin;
  s.edmd.temperature_tolerance = agitation.temperature_tolerance;
  s.edmd.max_reduced_pressure = agitation.max_reduced_pressure;
  return s;
}

std::string Job::to_toml() const {
  toml::table root;
  toml::table head{{"name", name}, {"seed", static_cast<std::int64_t>(seed)}};
  if (!description.empty()) head.insert("description", description);
  root.insert("job", head);
  toml::table sys;
  if (system.explicit_species) {
    toml::array list;
    for (const auto& sp : system.composition.species)
      list.push_back(toml::table{{"diameter", sp.diameter}, {"count", sp.count}});
    sys.insert("species", list);
  } else {
    sys.insert("n", system.n);
    sys.insert("size_ratio", system.size_ratio);
    sys.insert("large_fraction", system.large_fraction);
    sys.insert("n_large",
               system.composition.species.size() > 1 ? system.composition.species[1].count : 0);
  }
  root.insert("system", sys);
  root.insert("placement",
              toml::table{{"kind", placement.kind == engine::PlacementKind::fcc ? "fcc" : "random"},
                          {"phi", placement.phi},
                          {"max_failures", placement.max_failures}});
  toml::table ag{{"mode", agitation.mode == engine::AgitationMode::mix ? "mix" : "grow"}};
  if (agitation.mode == engine::AgitationMode::grow) {
    ag.insert("phi", agitation.phi);
    if (agitation.growth_rate > 0.0) ag.insert("growth_rate", agitation.growth_rate);
  }
  if (agitation.collisions_per_grain > 0.0)
    ag.insert("collisions_per_grain", agitation.collisions_per_grain);
  if (agitation.mode == engine::AgitationMode::grow && agitation.growth_rate == 0.0)
    ag.insert("growth_constant", agitation.growth_constant);
  ag.insert("target_tolerance", agitation.target_tolerance);
  ag.insert("max_iterations", agitation.max_iterations);
  ag.insert("skin", agitation.skin);
  ag.insert("dilute_skin", agitation.dilute_skin);
  ag.insert("temperature_tolerance", agitation.temperature_tolerance);
  ag.insert("max_reduced_pressure", agitation.max_reduced_pressure);
  root.insert("agitation", ag);
  if (has_dem) {
    const auto& o = dem.options;
    toml::array stress;
    for (double v : o.target_stress) stress.push_back(v);
    root.insert("dem",
                toml::table{{"contact",
                             o.law.model == engine::dem::ContactModel::hertz ? "hertz" : "linear"},
                            {"stiffness", dem.stiffness_level},
                            {"damping_ratio", o.law.damping_ratio},
                            {"tensile_viscous", o.law.tensile_viscous},
                            {"stress", stress},
                            {"time_step_fraction", o.time_step_fraction},
                            {"skin", o.skin},
                            {"active_skin", o.active_skin},
                            {"relaxation_time", o.relaxation_time},
                            {"deviatoric_relaxation_time", o.deviatoric_relaxation_time},
                            {"max_strain_rate", o.max_strain_rate},
                            {"force_tolerance", o.force_tolerance},
                            {"stress_tolerance", o.stress_tolerance},
                            {"kinetic_tolerance", o.kinetic_tolerance},
                            {"phi_drift_tolerance", o.phi_drift_tolerance},
                            {"phi_drift_window", o.phi_drift_window},
                            {"settle_damping", o.settle_damping},
                            {"settle_drift", o.settle_drift},
                            {"continuation_start", o.continuation_start},
                            {"continuation_factor", o.continuation_factor},
                            {"continuation_ramp", o.continuation_ramp},
                            {"max_time", dem.max_time},
                            {"progress_interval", dem.progress_interval},
                            {"partition", dem.partition}});
  }
  root.insert("series", toml::table{{"samples", series.samples}});
  root.insert("output", toml::table{{"checkpoint_minutes", output.checkpoint_minutes},
                                    {"checkpoint_steps", output.checkpoint_steps},
                                    {"trajectory_steps", output.trajectory_steps}});
  std::ostringstream out;
  out << toml::toml_formatter(root);
  return out.str() + "\n";
}

}  // namespace phistar::io
