// SPDX-License-Identifier: MIT
#include "state_validation.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "h5md_file.hpp"
#include "job.hpp"

namespace phistar::io {

namespace {

[[noreturn]] void refuse(const std::string& path, const std::string& dataset,
                         const std::string& what) {
  throw InvalidStateFile(path + ": " + dataset + ": " + what);
}

std::string at_row(std::uint64_t row) { return "row " + std::to_string(row); }

std::string g(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.9g", v);
  return buf;
}

}  // namespace

void validate_state(const StateFile& f, const std::string& path, std::uint64_t first_row,
                    std::uint64_t total_rows) {
  const auto& s = f.state;
  const std::size_t n = s.size();
  const bool full = first_row == 0 && n == total_rows;
  const std::string all = "/particles/all/";

  Job job;
  try {
    job = parse_stored_job(f.job_text, path + ":/parameters/job");
  } catch (const std::exception& e) {
    refuse(path, "/parameters/job", std::string("not a valid job: ") + e.what());
  }
  const auto& species = job.system.composition.species;
  const auto grains = static_cast<std::uint64_t>(job.system.composition.total());
  if (grains != total_rows)
    refuse(path, all + "diameter",
           std::to_string(total_rows) + " grains, but the job's composition has " +
               std::to_string(grains));

  for (int a = 0; a < 3; ++a)
    if (!(std::isfinite(f.edges[a]) && f.edges[a] > 0.0))
      refuse(path, all + "box/edges",
             "edge " + std::to_string(a) + " is " + g(f.edges[a]) + " (finite and > 0 allowed)");

  std::vector<std::uint64_t> per_species(species.size(), 0);
  std::vector<bool> seen(full ? n : 0, false);
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint64_t row = first_row + i;
    for (int a = 0; a < 3; ++a) {
      const double x = s.position[i][a], L = f.edges[a];
      if (!std::isfinite(x))
        refuse(path, all + "position", at_row(row) + " is not finite (" + g(x) + ")");
      if (!(x >= -L && x < 2.0 * L))
        refuse(path, all + "position",
               at_row(row) + " lies at " + g(x) + ", more than a box length (" + g(L) +
                   ") outside the box (allowed: [-L, 2L), wrapped into [0, L))");
      if (!std::isfinite(s.velocity[i][a]))
        refuse(path, all + "velocity", at_row(row) + " is not finite");
    }
    if (!(std::isfinite(s.diameter[i]) && s.diameter[i] > 0.0))
      refuse(path, all + "diameter",
             at_row(row) + " is " + g(s.diameter[i]) + " (finite and > 0 allowed)");
    const std::int32_t sp = s.species[i];
    if (sp < 0 || static_cast<std::size_t>(sp) >= species.size())
      refuse(path, all + "species",
             at_row(row) + " is " + std::to_string(sp) + "; the job has " +
                 std::to_string(species.size()) + " species (0 to " +
                 std::to_string(species.size() - 1) + ")");
    ++per_species[static_cast<std::size_t>(sp)];
    const std::int64_t id = s.id[i];
    if (id < 0 || static_cast<std::uint64_t>(id) >= total_rows)
      refuse(path, all + "id",
             at_row(row) + " is " + std::to_string(id) + " (allowed: 0 to " +
                 std::to_string(total_rows - 1) + ")");
    if (full) {
      if (seen[static_cast<std::size_t>(id)])
        refuse(path, all + "id", at_row(row) + ": id " + std::to_string(id) + " appears twice");
      seen[static_cast<std::size_t>(id)] = true;
    }
  }
  if (full)  // (ids in range, none twice and n of them: each one present)
    for (std::size_t k = 0; k < species.size(); ++k)
      if (per_species[k] != static_cast<std::uint64_t>(species[k].count))
        refuse(path, all + "species",
               std::to_string(per_species[k]) + " grains of species " + std::to_string(k) +
                   ", the job has " + std::to_string(species[k].count));
  if (!full) {  // a slice: its ids are unique among themselves
    std::vector<std::int64_t> ids(s.id.begin(), s.id.end());
    std::sort(ids.begin(), ids.end());
    if (std::adjacent_find(ids.begin(), ids.end()) != ids.end())
      refuse(path, all + "id", "an id appears twice");
  }

  for (const auto& [name, values] : f.grain_values)
    for (std::size_t i = 0; i < values.size(); ++i)
      if (!std::isfinite(values[i]) || (name == "mass" && !(values[i] > 0.0)))
        refuse(path, all + name,
               at_row(first_row + i) + " is " + g(values[i]) +
                   (name == "mass" ? " (finite and > 0 allowed)" : " (finite allowed)"));
  for (const auto& [name, vectors] : f.grain_vectors)
    for (std::size_t i = 0; i < vectors.size(); ++i)
      for (double v : vectors[i])
        if (!std::isfinite(v)) refuse(path, all + name, at_row(first_row + i) + " is not finite");
}

}  // namespace phistar::io
