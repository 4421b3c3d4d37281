// SPDX-License-Identifier: MIT
#include "series_tables.hpp"

#include <cmath>
#include <cstdio>
#include <set>
#include <stdexcept>

#include "job_identity.hpp"

namespace phistar::app {

namespace {

/// The series.csv columns sweep.csv summarises.
const char* const kSweepColumns[] = {"phi_star", "z_star", "rattler_fraction", "tau",
                                     "wall_seconds"};

/// A CSV field: quoted (its quotes doubled) when it holds a comma or a quote, e.g. a swept
/// `dem.stress = [1, 1, 1]`.
std::string field(const std::string& text) {
  if (text.find_first_of(",\"") == std::string::npos) return text;
  std::string out = "\"";
  for (char c : text) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

std::string number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

/// The revisions that made these samples, "+"-joined (one, unless the series was resumed by
/// another build).
std::string revisions(const std::vector<SampleResult>& results) {
  std::set<std::string> seen;
  std::string out;
  for (const auto& r : results)
    if (seen.insert(r.provenance.revision).second)
      out += (out.empty() ? "" : "+") + r.provenance.revision;
  return out;
}

}  // namespace

std::pair<double, double> mean_std(const std::vector<SampleResult>& results,
                                   const std::string& column) {
  std::vector<double> v;
  for (const auto& r : results)
    for (const auto& [name, value] : r.series_row())
      if (name == column) v.push_back(value);
  if (v.size() != results.size()) throw std::invalid_argument("no series column " + column);
  double mean = 0.0, var = 0.0;
  for (double x : v) mean += x / static_cast<double>(v.size());
  for (double x : v) var += (x - mean) * (x - mean);
  return {mean, v.size() > 1 ? std::sqrt(var / static_cast<double>(v.size() - 1)) : 0.0};
}

std::string series_csv(const std::vector<SampleResult>& results) {
  std::vector<std::string> names;
  std::vector<std::vector<double>> rows;
  for (const auto& r : results) {
    const auto row = r.series_row();
    if (names.empty())
      for (const auto& [k, v] : row) names.push_back(k);
    if (row.size() != names.size())
      throw std::runtime_error("series.csv: samples " + std::to_string(results.front().sample) +
                               " and " + std::to_string(r.sample) +
                               " have different columns (species)");
    std::vector<double> values;
    for (const auto& [k, v] : row) values.push_back(v);
    rows.push_back(values);
  }
  std::string out = "sample,equilibrated";
  for (const auto& n : names) out += "," + n;
  out += ",git_revision,job,job_identity\n";
  for (std::size_t k = 0; k < rows.size(); ++k) {
    const SampleResult& r = results[k];
    out += std::to_string(r.sample) + "," + (r.equilibrated ? "true" : "false");
    for (double v : rows[k]) out += "," + number(v);
    out += "," + r.provenance.revision + "," + field(r.job) + "," + r.job_identity + "\n";
  }
  const std::size_t m = rows.size();
  std::vector<double> mean(names.size(), 0.0), sd(names.size(), 0.0);
  for (std::size_t c = 0; c < names.size(); ++c) {
    for (const auto& r : rows) mean[c] += r[c] / static_cast<double>(m);
    for (const auto& r : rows) sd[c] += (r[c] - mean[c]) * (r[c] - mean[c]);
    sd[c] = m > 1 ? std::sqrt(sd[c] / static_cast<double>(m - 1)) : 0.0;
  }
  out += "mean,";
  for (double v : mean) out += "," + number(v);
  out += ",,,\nstd,";
  for (double v : sd) out += "," + number(v);
  return out + ",,,\n";
}

std::string sweep_csv(const std::vector<io::Job>& jobs,
                      const std::vector<std::vector<SampleResult>>& series) {
  std::string out;
  for (const auto& v : jobs.front().sweep) out += field(v.key) + ",";
  out += "samples,equilibrated";
  for (const char* c : kSweepColumns) out += std::string(",") + c + "_mean," + c + "_std";
  out += ",folder,git_revision,job,job_identity\n";
  for (std::size_t j = 0; j < jobs.size(); ++j) {
    for (const auto& v : jobs[j].sweep) out += field(v.value) + ",";
    std::size_t eq = 0;
    for (const auto& r : series[j]) eq += r.equilibrated;
    out += std::to_string(series[j].size()) + "," + std::to_string(eq);
    for (const char* c : kSweepColumns) {
      const auto [m, sd] = mean_std(series[j], c);
      out += "," + number(m) + "," + number(sd);
    }
    out += "," + field(jobs[j].sweep_label) + "," + revisions(series[j]) + "," +
           field(jobs[j].name) + "," + io::identity_digest(jobs[j]) + "\n";
  }
  return out;
}

}  // namespace phistar::app
