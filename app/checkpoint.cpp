// SPDX-License-Identifier: MIT
#include "checkpoint.hpp"

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <span>
#include <vector>

#include "gid_blocks.hpp"
#include "h5md_file.hpp"
#include "state_output.hpp"

namespace phistar::app {

namespace fs = std::filesystem;

namespace {
// 2: 18 exact sums (the affine viscosity); 3: settled_since; 4: stiffness_stages; 5: last_check
// (optional)
constexpr std::int64_t kFormat = 5;

/// FNV-1a over the bytes of the restart group (names and values, in name order), but the checksums
/// themselves.
std::int64_t globals_checksum(const io::StateFile& f) {
  std::uint64_t h = 1469598103934665603ull;
  auto eat = [&](const void* p, std::size_t n) {
    const auto* b = static_cast<const unsigned char*>(p);
    for (std::size_t k = 0; k < n; ++k) h = (h ^ b[k]) * 1099511628211ull;
  };
  for (const auto& [name, v] : f.checkpoint_values)
    eat(name.data(), name.size()), eat(v.data(), v.size() * sizeof(double));
  for (const auto& [name, v] : f.checkpoint_integers)
    if (name.rfind("checksum", 0) != 0)
      eat(name.data(), name.size()), eat(v.data(), v.size() * sizeof(std::int64_t));
  eat(f.job_text.data(), f.job_text.size());
  return static_cast<std::int64_t>(h >> 1);
}

/// The resolved job without what may change between a run and its restart and does not change the
/// results: the name and description, [series], [output] and the MPI partition.
std::string restart_identity(io::Job job) {
  job.name.clear();
  job.description.clear();
  job.series = {};
  job.output = {};
  job.dem.partition = io::DemSection{}.partition;
  // When to stop and how often to report do not change the trajectory: a sample stopped at the time
  // cap continues under a larger one.
  job.dem.max_time = io::DemSection{}.max_time;
  job.dem.progress_interval = io::DemSection{}.progress_interval;
  return job.to_toml();
}

template <typename Map>
const typename Map::mapped_type& item(const Map& m, const std::string& group, const char* name) {
  const auto it = m.find(name);
  if (it == m.end()) throw std::runtime_error("missing " + group + name);
  return it->second;
}

std::vector<std::pair<std::uint64_t, fs::path>> checkpoints_in(const fs::path& dir) {
  std::vector<std::pair<std::uint64_t, fs::path>> out;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    const std::string name = e.path().filename().string();
    unsigned long long steps = 0;
    char tail[8] = {0};
    if (std::sscanf(name.c_str(), "checkpoint-%llu.%7s", &steps, tail) == 2 &&
        std::strcmp(tail, "h5") == 0)
      out.emplace_back(steps, e.path());
  }
  std::sort(out.begin(), out.end(),
            [](const auto& a, const auto& b) { return a.first > b.first; });  // latest first
  return out;
}

std::int64_t one(const io::StateFile& f, const char* name) {
  const auto& v = item(f.checkpoint_integers, "/checkpoint/", name);
  if (v.size() != 1)
    throw std::runtime_error(std::string("/checkpoint/") + name + " is not one value");
  return v[0];
}

const std::vector<double>& values(const io::StateFile& f, const char* name, std::size_t n) {
  const auto& v = item(f.checkpoint_values, "/checkpoint/", name);
  if (n && v.size() != n)
    throw std::runtime_error(std::string("/checkpoint/") + name + " has the wrong length");
  return v;
}
}  // namespace

std::string write_checkpoint(const fs::path& dir, const decomposition::Communicator& comm,
                             const engine::dem::DemSystem& dem, const io::Job& job,
                             std::uint64_t sample, const SeedSummary& seed, double wall_seconds) {
  const engine::dem::DemSnapshot s = dem.snapshot(false);  // the grains go through write_dem_state
  io::StateFile f;
  f.job_text = job.to_toml();
  f.ranks = comm.size();
  f.observables = {{"packing_fraction", dem.packing_fraction()},
                   {"time", s.time},
                   {"steps", static_cast<double>(s.steps)}};
  f.checkpoint_values["cell_length"] = {s.cell.length.begin(), s.cell.length.end()};
  f.checkpoint_values["strain_rate"] = {s.cell.strain_rate.begin(), s.cell.strain_rate.end()};
  f.checkpoint_values["time"] = {s.time};
  f.checkpoint_values["settled_since"] = {s.settled_since};
  auto& stages = f.checkpoint_values["stiffness_stages"];  // (κ, τ, steps) of each stage begun
  for (const auto& st : s.stages)
    stages.push_back(st.level), stages.push_back(st.time),
        stages.push_back(static_cast<double>(st.steps));
  if (s.last_check) {  // (max force, stress error, kinetic energy, Φ drift, rattlers, contacts, max
                       // overlap)
    const auto& c = *s.last_check;
    f.checkpoint_values["last_check"] = {c.max_force,
                                         c.stress_error,
                                         c.kinetic_per_grain,
                                         c.phi_drift,
                                         static_cast<double>(c.rattlers),
                                         static_cast<double>(c.contacts),
                                         c.max_overlap};
  }
  auto& history = f.checkpoint_values["phi_history"];
  for (const auto& [t, phi] : s.phi_history) history.push_back(t), history.push_back(phi);
  f.checkpoint_values["seed"] = {seed.phi1, seed.collisions_per_grain, seed.growth_rate};
  f.checkpoint_values["wall_seconds"] = {wall_seconds};
  auto& sums = f.checkpoint_integers["exact_sums"];  // 128-bit fixed point: high and low 64 bits
  for (engine::dem::FixedPoint v : s.sums) {
    const auto u = static_cast<unsigned __int128>(v);
    sums.push_back(static_cast<std::int64_t>(static_cast<std::uint64_t>(u >> 64)));
    sums.push_back(static_cast<std::int64_t>(static_cast<std::uint64_t>(u)));
  }
  f.checkpoint_integers["steps"] = {static_cast<std::int64_t>(s.steps)};
  f.checkpoint_integers["cell_fixed"] = {s.cell_fixed ? 1 : 0};
  f.checkpoint_integers["sample"] = {static_cast<std::int64_t>(sample)};
  f.checkpoint_integers["format"] = {kFormat};
  f.checkpoint_integers["checksum_globals"] = {globals_checksum(f)};
  char name[48];
  std::snprintf(name, sizeof name, "checkpoint-%012llu.h5",
                static_cast<unsigned long long>(s.steps));
  StateOutput extra;
  extra.restart_data = true;
  write_dem_state((dir / name).string(), comm, dem, std::move(f), extra);
  if (comm.rank() == 0) {
    const auto all = checkpoints_in(dir);
    std::error_code ec;
    for (std::size_t k = 2; k < all.size(); ++k) fs::remove(all[k].second, ec);
  }
  return (dir / name).string();
}

std::optional<Restart> find_checkpoint(const fs::path& dir, const decomposition::Communicator& comm,
                                       const io::Job& job, std::uint64_t sample) {
  std::string list;  // rank 0 lists the folder, every rank tries the same files in the same order
  if (comm.rank() == 0)
    for (const auto& [steps, path] : checkpoints_in(dir)) list += path.string() + "\n";
  comm.broadcast(list);
  const std::string identity = restart_identity(job);
  for (std::size_t at = 0; at < list.size();) {
    const std::size_t end = list.find('\n', at);
    const std::string path = list.substr(at, end - at);
    at = end + 1;
    Restart r;
    r.file = path;
    std::string why;
    std::int64_t rows_sum = 0, stored = 0;
    try {
      const std::uint64_t total = io::state_file_rows(path);
      const auto block = decomposition::GidBlock::of(comm, total);
      const io::StateFile f = io::read_state_rows(path, block.first, block.count);
      const std::int64_t format = one(f, "format");
      if (format < 3 || format > kFormat)
        throw std::runtime_error("written by another checkpoint format");
      if (one(f, "checksum_globals") != globals_checksum(f))
        throw std::runtime_error("checksum mismatch (restart data)");
      if (one(f, "sample") != static_cast<std::int64_t>(sample))
        throw std::runtime_error("made for another sample");
      if (restart_identity(io::parse_job(f.job_text, path)) != identity)
        throw std::runtime_error("made by a different job (the resolved jobs differ)");
      auto& s = r.snapshot;
      const auto& length = values(f, "cell_length", 3);
      const auto& rate = values(f, "strain_rate", 3);
      for (int a = 0; a < 3; ++a) s.cell.length[a] = length[a], s.cell.strain_rate[a] = rate[a];
      s.time = values(f, "time", 1)[0];
      s.settled_since = values(f, "settled_since", 1)[0];
      if (format >=
          4) {  // format 3 had no continuation: one stage at the job's κ, which the system assumes
        const auto& stages = values(f, "stiffness_stages", 0);
        if (stages.empty() || stages.size() % 3 != 0)
          throw std::runtime_error("/checkpoint/stiffness_stages has the wrong length");
        for (std::size_t k = 0; k < stages.size(); k += 3)
          s.stages.push_back({stages[k], stages[k + 1], static_cast<std::uint64_t>(stages[k + 2])});
      }
      if (f.checkpoint_values.count("last_check")) {  // format 5, when a check had run
        const auto& v = values(f, "last_check", 7);
        engine::dem::EquilibriumCheck c;
        c.max_force = v[0], c.stress_error = v[1], c.kinetic_per_grain = v[2], c.phi_drift = v[3];
        c.rattlers = static_cast<std::size_t>(v[4]), c.contacts = static_cast<std::size_t>(v[5]),
        c.max_overlap = v[6];
        s.last_check = c;  // (never equilibrated: the run stops there)
      }
      s.steps = static_cast<std::uint64_t>(one(f, "steps"));
      s.cell_fixed = one(f, "cell_fixed") != 0;
      const auto& history = values(f, "phi_history", 0);
      for (std::size_t k = 0; k + 1 < history.size(); k += 2)
        s.phi_history.emplace_back(history[k], history[k + 1]);
      const auto& sums = item(f.checkpoint_integers, "/checkpoint/", "exact_sums");
      if (sums.size() != 2 * s.sums.size())
        throw std::runtime_error("/checkpoint/exact_sums has the wrong length");
      for (std::size_t k = 0; k < s.sums.size(); ++k)
        s.sums[k] = static_cast<engine::dem::FixedPoint>(
            (static_cast<unsigned __int128>(static_cast<std::uint64_t>(sums[2 * k])) << 64) |
            static_cast<std::uint64_t>(sums[2 * k + 1]));
      const auto& seed = values(f, "seed", 3);
      r.seed = {seed[0], seed[1], seed[2]};
      r.wall_seconds = values(f, "wall_seconds", 1)[0];
      const auto& st = f.state;
      const auto& reduced = item(f.grain_vectors, "/particles/all/", "reduced_position");
      const auto& force = item(f.grain_vectors, "/particles/all/", "force");
      const auto& mass = item(f.grain_values, "/particles/all/", "mass");
      for (std::size_t k = 0; k < st.size(); ++k)
        s.grains.push_back({reduced[k], st.velocity[k], force[k], 0.5 * st.diameter[k], mass[k],
                            st.id[k], st.species[k], 0});
      rows_sum = rows_checksum(s.grains);
      stored = one(f, "checksum");
    } catch (const std::exception& e) {
      why = e.what();
    }
    const bool bad = comm.any(!why.empty());
    // Taken at or past this job's time cap (a run with a larger cap, or the state at an earlier cap
    // when result.json is missing): a run from it would end later than this job's does. Passed
    // over, but kept for a larger cap.
    if (!bad && r.snapshot.time >= job.dem.max_time) {
      if (comm.rank() == 0)
        std::printf(
            "phistar run: %s: taken at tau %.1f, not before this job's max_time = %g tau: kept, "
            "not used\n",
            fs::path(path).filename().c_str(), r.snapshot.time, job.dem.max_time);
      continue;
    }
    if (!bad && comm.sum(rows_sum) == stored) return r;
    // Set aside, not deleted (it may be evidence) and no longer counted among the checkpoints of
    // this sample.
    if (comm.rank() == 0) {
      std::error_code ec;
      fs::rename(path, path + ".rejected", ec);
      std::fprintf(stderr,
                   "phistar run: %s: not usable (%s); set aside as %s.rejected, trying the "
                   "previous checkpoint\n",
                   path.c_str(),
                   why.empty() ? (bad ? "unreadable on another rank" : "checksum mismatch (grains)")
                               : why.c_str(),
                   fs::path(path).filename().c_str());
    }
  }
  return std::nullopt;
}

void remove_checkpoints(const fs::path& dir) {
  std::error_code ec;
  for (const auto& [steps, path] : checkpoints_in(dir)) fs::remove(path, ec);
}

}  // namespace phistar::app
