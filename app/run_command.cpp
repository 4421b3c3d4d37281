// SPDX-License-Identifier: MIT
#include "run_command.hpp"

#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "communicator.hpp"
#include "job.hpp"
#include "rank0.hpp"
#include "sample_files.hpp"
#include "series.hpp"
#include "series_tables.hpp"
#include "text_file.hpp"

namespace phistar::app {

namespace {

namespace fs = std::filesystem;

/// Prolog: rank 0 validates the job file (every series of a sweep) and the options; every rank then
/// parses the same resolved texts, rank 0 included, so that all hold bitwise the same jobs. Rank 0
/// alone keeps the sweep's values (for sweep.csv).
ExitStatus read_jobs(const std::string& job_path, const std::string& outdir, int per_sample,
                     bool resume, const decomposition::Communicator& world,
                     std::vector<io::Job>& jobs) {
  std::vector<io::Job> loaded;
  std::vector<std::string> texts, labels;
  const ExitStatus status = rank0_try(world, [&] {
    if (per_sample < 1 || world.size() % per_sample != 0)
      throw std::runtime_error("--ranks-per-sample " + std::to_string(per_sample) +
                               " must divide the " + std::to_string(world.size()) +
                               " ranks of the run");
    loaded = io::load_jobs(job_path);
    if (resume) {
      std::error_code ec;
      if (!fs::is_directory(outdir, ec) || fs::is_empty(outdir, ec))
        throw std::runtime_error("--resume: " + outdir + " holds no earlier run to continue");
    }
    for (const auto& job : loaded)
      job.dem_options(), texts.push_back(job.to_toml()), labels.push_back(job.sweep_label);
  });
  if (status != ExitStatus::ok) return status;
  std::int32_t count = static_cast<std::int32_t>(texts.size());
  world.broadcast(std::span<std::int32_t>(&count, 1));
  texts.resize(count), labels.resize(count);
  for (std::int32_t j = 0; j < count; ++j) {
    world.broadcast(texts[j]);
    world.broadcast(labels[j]);
    io::Job job = io::parse_job(texts[j], job_path);
    job.sweep_label = labels[j];
    if (world.rank() == 0)  // (rank 0 reports seeding errors at the lines of the user's file)
      job.sweep = loaded[j].sweep, job.lines = loaded[j].lines;
    jobs.push_back(std::move(job));
  }
  return ExitStatus::ok;
}

}  // namespace

int run_command(const std::string& job_path, const std::string& outdir,
                std::optional<std::uint64_t> only_sample, std::optional<std::int64_t> samples,
                std::optional<int> ranks_per_sample, bool resume) {
  const auto world = decomposition::Communicator::world();
  const SeriesRequest request{ranks_per_sample.value_or(world.size()), only_sample, samples};
  std::vector<io::Job> jobs;
  if (const ExitStatus s =
          read_jobs(job_path, outdir, request.ranks_per_sample, resume, world, jobs);
      s != ExitStatus::ok)
    return code(s);
  if (jobs.front().sweep_label.empty())
    return code(run_series(jobs.front(), outdir, world, request).status);

  // A sweep: each combination is a series in OUTDIR/<label>/, one after the other (each resumes
  // on its own), then sweep.csv.
  if (world.rank() == 0)
    std::printf("phistar run: sweep of %zu series (%s) in %s\n", jobs.size(), job_path.c_str(),
                outdir.c_str());
  std::vector<std::vector<SampleResult>> series(jobs.size());
  ExitStatus worst_status = ExitStatus::ok;
  for (std::size_t j = 0; j < jobs.size(); ++j) {
    if (world.rank() == 0)
      std::printf("phistar run: series %zu/%zu: %s -> %s/\n", j + 1, jobs.size(),
                  jobs[j].name.c_str(), jobs[j].sweep_label.c_str());
    SeriesOutcome o = run_series(jobs[j], fs::path(outdir) / jobs[j].sweep_label, world, request);
    if (o.status != ExitStatus::ok && o.status != ExitStatus::capped) return code(o.status);
    worst_status = worst(worst_status, o.status);
    series[j] = std::move(o.results);
  }
  if (only_sample)
    return code(worst_status);  // one sample is not the series: sweep.csv keeps
                                // the full series' numbers
  const ExitStatus written = rank0_try(
      world,
      [&] {
        const fs::path table = fs::path(outdir) / io::kSweep;
        io::write_text_atomically(table.string(), sweep_csv(jobs, series));
        std::printf("phistar run: sweep of %zu series done; wrote %s\n", jobs.size(),
                    table.c_str());
      },
      ExitStatus::failure);
  return code(worst(worst_status, written));
}

}  // namespace phistar::app
