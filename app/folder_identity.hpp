// SPDX-License-Identifier: MIT
/// Which job a run's output folder belongs to. Each sample folder records the resolved job it was
/// run for (sample-KKKK/job.toml); before any work, rank 0 checks that every sample folder of a
/// series is the job's (the same restart identity, io/job_identity.hpp), so that a rerun into a
/// used folder never keeps, continues or tabulates another job's samples. --overwrite clears what
/// earlier runs wrote there instead.
#pragma once

#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>

#include "job.hpp"

namespace phistar::app {

/// The job a sample folder was run for: its job.toml; for a folder of an older version, the job
/// text of its final.h5 or of its latest checkpoint; nothing when it holds no sample yet (no
/// state file, no result.json) or no job text.
std::optional<std::string> folder_job_text(const std::filesystem::path& dir);

/// A sample folder of another job: the message names the folder and the keys that differ.
class ForeignFolder : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Throws ForeignFolder for the first sample folder (sample-KKKK/) of `series_dir` whose job is
/// not `job` — or whose recorded job does not read. No sample folder, or only the job's: returns.
void check_series_folder(const io::Job& job, const std::filesystem::path& series_dir);

/// Removes what runs write in `series_dir` — its sample folders, series.csv and sweep.csv — and
/// nothing else (the folder itself and any other file stay).
void clear_series_folder(const std::filesystem::path& series_dir);

/// Records `job` as the job of the sample folder `dir` (job.toml, written atomically); with
/// `keep_existing`, only when none is recorded yet.
void record_folder_job(const io::Job& job, const std::filesystem::path& dir, bool keep_existing);

}  // namespace phistar::app
