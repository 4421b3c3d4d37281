// SPDX-License-Identifier: MIT
#include "job.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <set>
#include <sstream>
#include <type_traits>
#include <vector>

#include "job_error.hpp"
#include "job_schema.hpp"
#include "job_toml.hpp"

namespace phistar::io {

toml::table parse_toml(const std::string& text, const std::string& name) {
  try {
    return toml::parse(text, name);
  } catch (const toml::parse_error& e) {
    throw JobError(name, static_cast<long>(e.source().begin.line), "", "",
                   "TOML syntax error: " + std::string(e.description()));
  }
}

std::string render(const toml::node& n) {
  if (n.is_table()) return "{table}";
  if (auto f = n.value_exact<double>()) return format_number(*f);
  if (auto s = n.value_exact<std::string>()) return "\"" + *s + "\"";
  std::ostringstream out;
  if (auto a = n.as_array())
    out << *a;
  else
    n.visit([&](auto&& v) { out << v; });
  return out.str();
}

std::string job_table_list(const char* separator) {
  std::string list;
  for (const TableSpec& t : job_schema()) list += (list.empty() ? "" : separator) + t.name;
  return list;
}

namespace {

/// One TOML table under validation against its TableSpec: each key read, type- and range-checked
/// and stored, unknown keys rejected, then the table's rules (which see this as their context).
class TableReader final : public RuleContext {
 public:
  TableReader(const toml::table* t, std::string prefix, Job& job, long line)
      : t_(t), prefix_(std::move(prefix)), job_(job), line_(line) {}

  void read(const TableSpec& spec) {
    for (const KeySpec& k : spec.keys)
      if (const toml::node* n = take(k.name)) k.set(job_, value(k, *n));
    reject_unknown(spec.keys);
    if (spec.rules) spec.rules(job_, *this);
  }

  bool given(const std::string& key) const override { return seen_.count(key) > 0; }

  [[noreturn]] void fail(const std::string& key, const std::string& allowed) const override {
    const toml::node* n = t_ ? t_->get(key) : nullptr;
    throw JobError(job_.file, n ? line_of(key, *n) : line_, dotted(key), n ? as_written(*n) : "",
                   allowed);
  }

 private:
  std::string dotted(const std::string& key) const {
    return prefix_.empty() ? key : prefix_ + "." + key;
  }

  const toml::node* take(const std::string& key) {
    const toml::node* n = t_ ? t_->get(key) : nullptr;
    if (n) {
      seen_.insert(key);
      if (n->source().begin.line > 0)
        job_.lines[dotted(key)] = static_cast<long>(n->source().begin.line);
    }
    return n;
  }

  /// A node's line; a value put in place by a sweep has none, and the sweep's line was recorded.
  long line_of(const std::string& key, const toml::node& n) const {
    if (n.source().begin.line > 0) return static_cast<long>(n.source().begin.line);
    const auto it = job_.lines.find(dotted(key));
    return it != job_.lines.end() ? it->second : line_;
  }

  [[noreturn]] void reject(const std::string& key, const toml::node& n,
                           const std::string& allowed) const {
    throw JobError(job_.file, line_of(key, n), dotted(key), as_written(n), allowed);
  }

  /// A value in a message as the user wrote it: a float keeps its decimal point (352.0, not 352).
  static std::string as_written(const toml::node& n) {
    const std::string t = render(n);
    return n.is_floating_point() && t.find_first_of(".eEin") == std::string::npos ? t + ".0" : t;
  }

  KeyValue value(const KeySpec& k, const toml::node& n) const {
    const std::string what = " (" + k.meaning + (k.unit.empty() ? "" : ", in " + k.unit) + ")";
    switch (k.type) {
      case KeyType::number: {
        double v;
        if (auto f = n.value_exact<double>())
          v = *f;
        else if (auto i = n.value_exact<std::int64_t>())
          v = static_cast<double>(*i);
        else
          reject(k.name, n, "must be a number" + what);
        const bool ok = std::isfinite(v) && (k.lo_open ? v > k.lo : v >= k.lo) &&
                        (k.hi_open ? v < k.hi : v <= k.hi);
        if (!ok) reject(k.name, n, "must be in " + allowed_text(k) + what);
        return v;
      }
      case KeyType::integer: {
        auto i = n.value_exact<std::int64_t>();
        if (!i)
          reject(k.name, n,
                 std::string("must be an integer") +
                     (n.is_floating_point() ? ", written without a decimal point" : "") + what);
        if (static_cast<double>(*i) < k.lo || static_cast<double>(*i) > k.hi)
          reject(k.name, n, "must be an integer in " + allowed_text(k) + what);
        return *i;
      }
      case KeyType::boolean: {
        auto b = n.value_exact<bool>();
        if (!b) reject(k.name, n, "must be true or false");
        return *b;
      }
      case KeyType::text: {
        auto s = n.value_exact<std::string>();
        if (!s) reject(k.name, n, "must be a string");
        return *s;
      }
      case KeyType::choice: {
        auto s = n.value_exact<std::string>();
        if (!s || std::find(k.choices.begin(), k.choices.end(), *s) == k.choices.end())
          reject(k.name, n, "must be one of " + allowed_text(k));
        return *s;
      }
      case KeyType::stresses: {
        const toml::array* a = n.as_array();
        engine::Vec3 v{0, 0, 0};
        bool ok = a && a->size() == 3;
        for (std::size_t c = 0; ok && c < 3; ++c) {
          auto x = a->get(c)->value<double>();
          ok = x && *x > 0.0 && std::isfinite(*x);
          if (ok) v[c] = *x;
        }
        if (!ok)
          reject(k.name, n,
                 "must be three positive numbers: σ11, σ22, σ33 (any unit: the smallest is the "
                 "stress scale P)");
        return v;
      }
      case KeyType::species:
        return species(k, n);
    }
    reject(k.name, n, "unsupported key type");
  }

  /// [[system.species]]: each table a diameter and a count, nothing else.
  std::vector<engine::Species> species(const KeySpec& k, const toml::node& n) const {
    const toml::array* arr = n.as_array();
    if (!arr || arr->empty() || !arr->is_array_of_tables())
      reject(k.name, n,
             "must be a non-empty array of tables [[system.species]] with diameter and count");
    static const TableSpec item = [] {
      TableSpec t{"species", "one species", false, ""};
      KeySpec d{"diameter", KeyType::number, "", "grain diameter, any length unit"};
      d.lo = 0, d.hi = 1e6, d.lo_open = true;
      KeySpec c{"count", KeyType::integer, "", "number of grains of this species"};
      c.lo = 1, c.hi = 1e8;
      d.set = [](Job& j, const KeyValue& v) {
        j.system.composition.species.back().diameter = std::get<double>(v);
      };
      c.set = [](Job& j, const KeyValue& v) {
        j.system.composition.species.back().count = std::get<std::int64_t>(v);
      };
      t.keys = {d, c};
      t.rules = [](Job&, const RuleContext& r) {
        if (!r.given("diameter") || !r.given("count"))
          r.fail(r.given("diameter") ? "count" : "diameter",
                 "required in every [[system.species]]");
      };
      return t;
    }();
    // Read into a scratch job: the items' setters fill the last species of its composition.
    Job scratch;
    scratch.file = job_.file;
    int index = 0;
    for (const toml::node& entry : *arr) {
      scratch.system.composition.species.push_back({0.0, 0});
      TableReader r(entry.as_table(), dotted(k.name) + "[" + std::to_string(index++) + "]", scratch,
                    static_cast<long>(entry.source().begin.line));
      r.read(item);
    }
    return scratch.system.composition.species;
  }

  void reject_unknown(const std::vector<KeySpec>& keys) const {
    if (!t_) return;
    for (auto&& [k, v] : *t_) {
      const std::string key(k.str());
      if (seen_.count(key)) continue;
      std::string list;
      for (const auto& a : keys) list += (list.empty() ? "" : ", ") + a.name;
      long line = static_cast<long>(k.source().begin.line);
      if (line == 0)  // a key put in place by a sweep: the sweep's line
        if (const auto it = job_.lines.find(dotted(key)); it != job_.lines.end()) line = it->second;
      throw JobError(job_.file, line, dotted(key), render(v),
                     "unknown key (allowed in [" + prefix_ + "]: " + list + ")");
    }
  }

  const toml::table* t_;
  std::string prefix_;
  Job& job_;
  long line_;
  std::set<std::string> seen_;
};

void insert(toml::table& table, const std::string& key, const KeyValue& v) {
  if (const auto* a = std::get_if<engine::Vec3>(&v)) {
    table.insert(key, toml::array{(*a)[0], (*a)[1], (*a)[2]});
  } else if (const auto* list = std::get_if<std::vector<engine::Species>>(&v)) {
    toml::array out;
    for (const auto& sp : *list)
      out.push_back(toml::table{{"diameter", sp.diameter}, {"count", sp.count}});
    table.insert(key, std::move(out));
  } else {
    std::visit(
        [&](const auto& x) {
          using T = std::decay_t<decltype(x)>;
          if constexpr (std::is_same_v<T, double> || std::is_same_v<T, std::int64_t> ||
                        std::is_same_v<T, bool> || std::is_same_v<T, std::string>)
            table.insert(key, x);
        },
        v);
  }
}

/// The job as TOML, each table the schema shows, each key that passes `keep`.
template <typename Keep>
std::string render_job(const Job& job, Keep keep) {
  toml::table root;
  for (const TableSpec& t : job_schema()) {
    if (t.present && !(job.*t.present)) continue;
    toml::table table;
    for (const KeySpec& k : t.keys)
      if ((!k.shown || k.shown(job)) && keep(k)) insert(table, k.name, k.get(job));
    if (!table.empty()) root.insert(t.name, std::move(table));
  }
  std::ostringstream out;
  out << toml::toml_formatter(root);
  return out.str() + "\n";
}

}  // namespace

Job parse_table(const toml::table& root, const std::string& name,
                const std::map<std::string, long>& lines) {
  Job job;
  job.file = name;
  job.lines = lines;
  for (const TableSpec& spec : job_schema()) {
    const toml::node* n = root.get(spec.name);
    long line = 1;
    if (n) {
      line = static_cast<long>(n->source().begin.line);
      if (!n->is_table())
        throw JobError(name, line, spec.name, render(*n), "must be a table [" + spec.name + "]");
      job.lines[spec.name] = line;
    } else if (spec.required) {
      throw JobError(name, 1, spec.name, "",
                     "missing table [" + spec.name + "] (" + spec.hint + ")");
    }
    if (spec.present) job.*spec.present = n != nullptr;
    TableReader(n ? n->as_table() : nullptr, spec.name, job, line).read(spec);
  }
  for (auto&& [k, v] : root) {
    const std::string key(k.str());
    const auto& tables = job_schema();
    if (std::any_of(tables.begin(), tables.end(),
                    [&](const TableSpec& t) { return t.name == key; }))
      continue;
    throw JobError(name, static_cast<long>(k.source().begin.line), key, render(v),
                   "unknown table (allowed: [" + job_table_list("], [") + "], [sweep])");
  }
  return job;
}

Job parse_stored_job(const std::string& text, const std::string& name) {
  toml::table root = parse_toml(text, name);
  for (const TableSpec& spec : job_schema())
    if (toml::table* table = root[spec.name].as_table())
      for (const KeySpec& k : spec.keys)
        if (!k.legacy.empty() && !table->contains(k.name)) table->insert(k.name, k.legacy);
  return parse_table(root, name);
}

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

Job parse_job(const std::string& text, const std::string& name) {
  const toml::table root = parse_toml(text, name);
  if (const toml::node* sweep = root.get("sweep"))
    throw JobError(
        name, static_cast<long>(sweep->source().begin.line), "sweep", "",
        "this file is a sweep of several series: `phistar run` runs them all, `phistar check` "
        "lists them");
  return parse_table(root, name);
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
  s.edmd.masses = agitation.masses;
  return s;
}

std::string Job::to_toml() const {
  return render_job(*this, [](const KeySpec&) { return true; });
}

std::string Job::restart_identity() const {
  // A key at its legacy value is left out: the job then has the identity of the same job written
  // before the key existed (whose folders, checkpoints and result.json carry that identity).
  return render_job(*this, [this](const KeySpec& k) {
    if (!k.trajectory) return false;
    if (k.legacy.empty()) return true;
    const KeyValue v = k.get(*this);
    return !(std::holds_alternative<std::string>(v) && std::get<std::string>(v) == k.legacy);
  });
}

}  // namespace phistar::io
