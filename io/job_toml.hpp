// SPDX-License-Identifier: MIT
/// Inside io/ only (it includes toml++): the TOML side of job files, shared by the reader of one
/// job (job.cpp) and the expansion of sweeps (job_sweep.cpp).
#pragma once

#include <map>
#include <string>

#include <toml++/toml.h>

#include "job.hpp"

namespace phistar::io {

/// Parses TOML text; a syntax error is a JobError at its line.
toml::table parse_toml(const std::string& text, const std::string& name);

/// A value as the user wrote it, for messages.
std::string render(const toml::node& n);

/// The job of one table (a whole file, or one point of a sweep with its values put in place), read
/// and validated against the schema. `lines`: lines of values that carry no source (a sweep's), by
/// dotted key.
Job parse_table(const toml::table& root, const std::string& name,
                const std::map<std::string, long>& lines = {});

/// Names of the tables a job file may hold (a sweep names keys of these).
std::string job_table_list(const char* separator);

}  // namespace phistar::io
