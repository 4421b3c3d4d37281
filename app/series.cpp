// SPDX-License-Identifier: MIT
#include "series.hpp"

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>

#include "folder_identity.hpp"
#include "h5md_file.hpp"
#include "job_identity.hpp"
#include "rank0.hpp"
#include "sample_files.hpp"
#include "sample_run.hpp"
#include "series_tables.hpp"
#include "text_file.hpp"

namespace phistar::app {

namespace {

namespace fs = std::filesystem;

/// What a sample's folder holds. Its outputs are complete and consistent when result.json reads
/// back, names the sample, and final.h5 reads back with the same Φ* (anything else is redone,
/// from a checkpoint if there is one); such a sample is finished if it equilibrated or ran to a
/// time cap of at least `cap`, and capped (continued from its checkpoint at the cap) if a smaller
/// cap stopped it.
enum class SampleState { absent, finished, capped };

SampleState sample_state(const io::Job& job, const fs::path& dir, std::uint64_t sample, double cap,
                         SampleResult& r) {
  std::ifstream in(dir / io::kResult);
  if (!in) return SampleState::absent;
  std::string why;
  try {
    r = SampleResult::from_json(nlohmann::ordered_json::parse(in));
    const io::StateFile f = io::read_state_file((dir / io::kFinalState).string());
    if (r.sample != sample)
      why = "it names sample " + std::to_string(r.sample);
    else if (!r.job_identity.empty() && r.job_identity != io::identity_digest(job))
      why = "it is a sample of another job (identity " + r.job_identity + ")";
    else if (f.observables.at("packing_fraction") != r.phi_star)
      why = "final.h5 has another Phi*";
    else
      return r.equilibrated || r.tau >= cap ? SampleState::finished : SampleState::capped;
  } catch (const std::exception& e) {
    why = e.what();
  }
  std::printf("phistar run: %s: not a finished sample (%s): it is run again\n",
              (dir / io::kResult).c_str(), why.c_str());
  return SampleState::absent;
}

/// Rank 0 of the sample's group: whether it is kept; if not, its folder made ready (created, room
/// checked, what a killed write left removed). Throws std::runtime_error for an unusable folder.
bool keep_or_prepare(const io::Job& job, const fs::path& dir, std::uint64_t k, SampleResult& r) {
  const SampleState state = sample_state(job, dir, k, job.dem.max_time, r);
  if (state == SampleState::finished) {
    try {  // (a folder of an older version, checked by its final.h5; best effort: read-only?)
      record_folder_job(job, dir, true);
    } catch (const std::exception&) {
    }
    r.job = job.name, r.job_identity = io::identity_digest(job);  // this job's, as in sweep.csv
    // The end-of-sample cleanup again (idempotent): a kill during it left a checkpoint or a
    // temporary file behind.
    io::remove_unfinished(dir);
    if (r.equilibrated) io::prune_checkpoints(dir, 0);
    std::printf("phistar run: %s sample %llu finished before (Phi* = %.6f%s): kept\n",
                job.name.c_str(), static_cast<unsigned long long>(k), r.phi_star,
                r.equilibrated ? "" : ", not equilibrated at the time cap");
    return true;
  }
  if (state == SampleState::capped)
    std::printf(
        "phistar run: %s sample %llu stopped at the time cap before (tau %.1f): on to max_time = "
        "%g tau, from its latest checkpoint if one is kept\n",
        job.name.c_str(), static_cast<unsigned long long>(k), r.tau, job.dem.max_time);
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec)
    throw std::runtime_error(dir.string() +
                             ": cannot create the output directory: " + ec.message());
  const auto& o = job.dem.options;
  const double frames = job.output.trajectory_steps > 0
                            ? job.dem.max_time /
                                  engine::dem::time_step(o.law, o.time_step_fraction) /
                                  static_cast<double>(job.output.trajectory_steps)
                            : 0.0;
  const std::uint64_t bytes =
      io::sample_bytes(static_cast<std::uint64_t>(job.system.composition.total()), frames);
  io::check_writable((dir / io::kFinalState).string(), 2 * bytes + (1u << 20));  // a margin
  io::remove_unfinished(dir);
  record_folder_job(job, dir, false);  // (the folder holds no other job's sample: checked)
  return false;
}

/// A refused sample writes nothing: the folders this run made for it go again.
void remove_made(bool dir_existed, const fs::path& dir, bool outdir_existed,
                 const fs::path& outdir) {
  std::error_code ec;
  if (!dir_existed) fs::remove_all(dir, ec);
  if (!outdir_existed && fs::is_empty(outdir, ec)) fs::remove(outdir, ec);
}

}  // namespace

SeriesOutcome run_series(const io::Job& job, const fs::path& outdir,
                         const decomposition::Communicator& world, const SeriesRequest& request) {
  SeriesOutcome outcome;
  const int groups = world.size() / request.ranks_per_sample,
            group = world.rank() / request.ranks_per_sample;
  const decomposition::Communicator comm = groups == 1 ? world : world.split(group);
  std::vector<std::uint64_t> list;
  if (request.only_sample)
    list.push_back(*request.only_sample);
  else
    for (std::int64_t k = 0; k < request.samples.value_or(job.series.samples); ++k)
      list.push_back(static_cast<std::uint64_t>(k));
  std::string mine;  // this group's results, one JSON document per line (group rank 0)
  ExitStatus failure = ExitStatus::ok;
  std::error_code ec;
  const bool outdir_existed = fs::exists(outdir, ec);
  for (std::size_t at = 0; at < list.size() && failure == ExitStatus::ok; ++at) {
    if (static_cast<int>(at % groups) != group) continue;
    const std::uint64_t k = list[at];
    const fs::path dir = io::sample_dir(outdir, k);
    SampleResult result;
    bool kept = false;
    const bool dir_existed = fs::exists(dir, ec);
    const ExitStatus ready = rank0_try(comm, [&] { kept = keep_or_prepare(job, dir, k, result); });
    if (ready != ExitStatus::ok) {
      if (comm.rank() == 0) remove_made(dir_existed, dir, outdir_existed, outdir);
      failure = ready;
      break;
    }
    if (!shared_flag(comm, kept)) {
      SampleOutcome o = run_sample(job, dir, k, comm);
      const ExitStatus status = shared_status(comm, o.status);  // rank 0's: it writes
      if (status == ExitStatus::bad_input && comm.rank() == 0)  // (found by the seeding)
        remove_made(dir_existed, dir, outdir_existed, outdir);
      if (status != ExitStatus::ok && status != ExitStatus::capped) {
        failure = status;
        break;
      }
      result = std::move(o.result);
    }
    if (comm.rank() == 0) mine += result.to_json().dump() + "\n";
  }
  // Every group reaches this point: the worst failure wins, then rank 0 collects the results.
  failure = of_severity(static_cast<int>(world.max(static_cast<double>(severity(failure)))));
  if (failure != ExitStatus::ok) {
    outcome.status = failure;
    return outcome;
  }
  const auto gathered = world.gather(
      std::vector<std::byte>(reinterpret_cast<const std::byte*>(mine.data()),
                             reinterpret_cast<const std::byte*>(mine.data()) + mine.size()));
  outcome.status = rank0_try(
      world,
      [&] {
        std::istringstream lines(
            std::string(reinterpret_cast<const char*>(gathered.data()), gathered.size()));
        for (std::string line; std::getline(lines, line);)
          outcome.results.push_back(SampleResult::from_json(nlohmann::ordered_json::parse(line)));
        std::sort(outcome.results.begin(), outcome.results.end(),
                  [](const auto& a, const auto& b) { return a.sample < b.sample; });
        ExitStatus status = ExitStatus::ok;
        for (const auto& r : outcome.results)
          if (!r.equilibrated) status = ExitStatus::capped;
        if (request.only_sample) return status;
        const fs::path table = outdir / io::kSeries;
        io::write_text_atomically(table.string(), series_csv(outcome.results));
        const auto [mean, sd] = mean_std(outcome.results, "phi_star");
        std::printf(
            "phistar run: %s, %zu sample%s (%d group%s of %d rank%s): <Phi*> = %.6f, std %.6f; "
            "wrote %s\n",
            job.name.c_str(), outcome.results.size(), outcome.results.size() > 1 ? "s" : "", groups,
            groups > 1 ? "s" : "", request.ranks_per_sample,
            request.ranks_per_sample > 1 ? "s" : "", mean, sd, table.c_str());
        return status;
      },
      ExitStatus::failure);
  return outcome;
}

}  // namespace phistar::app
