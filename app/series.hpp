// SPDX-License-Identifier: MIT
/// The series of one job in its output folder, collectively: samples 0 … M−1 (or one), those whose
/// outputs are complete and consistent kept, the others run — one after the other, or, in
/// ensemble mode, by groups of ranks side by side (sample i to group i mod G, the same bits as one
/// after the other) — then series.csv.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <vector>

#include "communicator.hpp"
#include "exit_status.hpp"
#include "job.hpp"
#include "sample_result.hpp"

namespace phistar::app {

struct SeriesRequest {
  int ranks_per_sample = 1;                  ///< divides the world's rank count
  std::optional<std::uint64_t> only_sample;  ///< one sample, and no series.csv
  std::optional<std::int64_t> samples;       ///< M instead of the job's [series] samples
};

struct SeriesOutcome {
  ExitStatus status = ExitStatus::ok;
  std::vector<SampleResult> results;  ///< every sample's, in sample order (world rank 0)
};

SeriesOutcome run_series(const io::Job& job, const std::filesystem::path& outdir,
                         const decomposition::Communicator& world, const SeriesRequest& request);

}  // namespace phistar::app
