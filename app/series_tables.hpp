// SPDX-License-Identifier: MIT
/// The tables of a run (docs/output-format.md): series.csv — one row per sample (the columns of
/// SampleResult::series_row), then the mean and the sample standard deviation of every column —
/// and sweep.csv — one row per series of a sweep: its swept values, M, how many equilibrated, the
/// mean and standard deviation of a few columns, the folder. Both end with the git revision of
/// the code that made the samples.
#pragma once

#include <string>
#include <vector>

#include "job.hpp"
#include "sample_result.hpp"

namespace phistar::app {

std::string series_csv(const std::vector<SampleResult>& results);

/// Mean and sample standard deviation of one series.csv column over a series.
std::pair<double, double> mean_std(const std::vector<SampleResult>& results,
                                   const std::string& column);

std::string sweep_csv(const std::vector<io::Job>& jobs,
                      const std::vector<std::vector<SampleResult>>& series);

}  // namespace phistar::app
