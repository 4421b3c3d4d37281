// SPDX-License-Identifier: MIT
#include "run_command.hpp"

#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "communicator.hpp"
#include "folder_identity.hpp"
#include "job.hpp"
#include "memory_budget.hpp"
#include "rank0.hpp"
#include "sample_files.hpp"
#include "series.hpp"
#include "series_tables.hpp"
#include "text_file.hpp"

namespace phistar::app {

namespace {

namespace fs = std::filesystem;

/// A series' folder: OUTDIR, or OUTDIR/<label> for a point of a sweep.
fs::path series_dir(const std::string& outdir, const io::Job& job) {
  return job.sweep_label.empty() ? fs::path(outdir) : fs::path(outdir) / job.sweep_label;
}

/// Prolog: rank 0 validates the job file (every series of a sweep) and the options; every rank then
/// parses the same resolved texts, rank 0 included, so that all hold bitwise the same jobs. Rank 0
/// alone keeps the sweep's values (for sweep.csv). Then every node's memory is checked, and only
/// then does rank 0 check (or, with --overwrite, clear) the output folders: a refused run has
/// written nothing.
ExitStatus read_jobs(const RunRequest& request, int per_sample,
                     const decomposition::Communicator& world, std::vector<io::Job>& jobs) {
  const std::string& job_path = request.job_path;
  const std::string& outdir = request.outdir;
  std::vector<io::Job> loaded;
  std::vector<std::string> texts, labels;
  const ExitStatus status = rank0_try(world, [&] {
    if (per_sample < 1 || world.size() % per_sample != 0)
      throw std::runtime_error("--ranks-per-sample " + std::to_string(per_sample) +
                               " must divide the " + std::to_string(world.size()) +
                               " ranks of the run");
    loaded = io::load_jobs(job_path);
    if (request.resume) {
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
  std::string memory;
  try {
    check_run_memory(jobs, per_sample, world);
  } catch (const std::runtime_error& e) {  // (on every rank alike)
    memory = e.what();
  }
  return rank0_try(world, [&] {
    if (!memory.empty()) throw std::runtime_error(memory);
    // Before any work: the folder holds this job's samples only, or is cleared.
    if (request.overwrite) {
      for (const auto& job : jobs) clear_series_folder(series_dir(outdir, job));
      std::error_code ec;
      fs::remove(fs::path(outdir) / io::kSweep, ec);
    } else {
      for (const auto& job : jobs) check_series_folder(job, series_dir(outdir, job));
    }
  });
}

}  // namespace

int run_command(const RunRequest& run) {
  const auto world = decomposition::Communicator::world();
  const SeriesRequest request{run.ranks_per_sample.value_or(world.size()), run.only_sample,
                              run.samples};
  const std::string& outdir = run.outdir;
  const std::string& job_path = run.job_path;
  std::error_code ec;
  const bool outdir_existed = fs::exists(outdir, ec);
  std::vector<io::Job> jobs;
  if (const ExitStatus s = read_jobs(run, request.ranks_per_sample, world, jobs);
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
    SeriesOutcome o = run_series(jobs[j], series_dir(outdir, jobs[j]), world, request);
    if (o.status != ExitStatus::ok && o.status != ExitStatus::capped) {
      // A refused first series leaves no sweep folder behind.
      if (world.rank() == 0 && !outdir_existed && fs::is_empty(outdir, ec)) fs::remove(outdir, ec);
      return code(o.status);
    }
    worst_status = worst(worst_status, o.status);
    series[j] = std::move(o.results);
  }
  if (run.only_sample)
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
