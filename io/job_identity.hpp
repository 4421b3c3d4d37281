// SPDX-License-Identifier: MIT
/// Which job a sample belongs to. Two jobs are the same job for a sample when their restart
/// identities (Job::restart_identity: the resolved keys that change a trajectory) are equal; a
/// sample folder of another job is never kept, continued or mixed into a series table. The digest
/// names the identity in result.json, series.csv and sweep.csv.
#pragma once

#include <string>
#include <vector>

#include "job.hpp"

namespace phistar::io {

/// A 64-bit FNV-1a fingerprint of j.restart_identity(), as 16 hexadecimal digits.
std::string identity_digest(const Job& j);

/// The trajectory keys whose resolved values differ, each as "table.key = <a's> vs <b's>" (a key
/// one of them lacks reads "(absent)"), in the order of the rendering. Empty: the same identity.
std::vector<std::string> identity_differences(const Job& a, const Job& b);

}  // namespace phistar::io
