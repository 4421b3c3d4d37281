// SPDX-License-Identifier: MIT
/// The job file's keys, declared once (job_schema.cpp): each key's table, name, type, allowed range
/// or choices, unit, meaning and default, and how it moves in and out of a Job. Reading and
/// validation (job.cpp), the resolved job that every output stores, `phistar check`, the restart
/// identity of checkpoints and the reference docs/job-keys.md (`phistar keys`) all walk this one
/// list: adding a key is one entry. Rules that tie several keys together (a growth needs Φ1 above
/// Φ0; a continuation starts at or below the stiffness) are each table's `rules`.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <variant>
#include <vector>

#include "composition.hpp"
#include "hard_sphere_state.hpp"  // Vec3

namespace phistar::io {

struct Job;

enum class KeyType {
  number,    ///< a float (an integer is accepted)
  integer,   ///< an integer
  boolean,   ///< true or false
  text,      ///< a string
  choice,    ///< one of a list of strings
  stresses,  ///< three positive numbers
  species,   ///< an array of tables [[system.species]] {diameter, count}
};

/// A key's value between TOML and a Job.
using KeyValue = std::variant<double, std::int64_t, bool, std::string, engine::Vec3,
                              std::vector<engine::Species>>;

struct KeySpec {
  std::string name;  ///< within its table
  KeyType type = KeyType::number;
  std::string unit;                       ///< "" for a pure number
  std::string meaning;                    ///< one line, for messages and docs/job-keys.md
  double lo = 0.0, hi = 0.0;              ///< number, integer: the allowed range …
  bool lo_open = false, hi_open = false;  ///< … with open or closed ends
  std::vector<std::string> choices{};     ///< choice
  /// The default as docs/job-keys.md shows it when it is not simply the value of a default Job
  /// (a rule, "required", "the file name"); empty: that value.
  std::string default_text{};
  std::function<KeyValue(const Job&)> get{};
  std::function<void(Job&, const KeyValue&)> set{};
  /// Whether the resolved job writes the key (null: whenever its table is written).
  std::function<bool(const Job&)> shown{};
  /// Whether the key changes the trajectory of a sample: a checkpoint continues only under a job
  /// whose trajectory keys all agree (name, output, the time cap and the MPI split do not).
  bool trajectory = true;
  /// For a key added with a default other than what phistar did before it existed: that older
  /// behaviour, as the key's value (string and choice keys only). A resolved job read back from a
  /// file phistar wrote (parse_stored_job) that lacks the key was written before it, so it takes
  /// this value; and the restart identity leaves the key out at this value.
  std::string legacy{};
};

/// Consistency rules of a table, run once its keys are read: they can ask whether a key was
/// written and reject one at its line.
class RuleContext {
 public:
  virtual ~RuleContext() = default;
  virtual bool given(const std::string& key) const = 0;
  /// Throws the JobError of `key` (its line and value, or the table's line when it is absent).
  [[noreturn]] virtual void fail(const std::string& key, const std::string& allowed) const = 0;
};

struct TableSpec {
  std::string name;
  std::string meaning;
  bool required = false;
  std::string hint;  ///< what a missing required table needs
  /// Set when the job file has the table, which the resolved job then writes; null: the table is
  /// always read (its defaults) and written.
  bool Job::*present = nullptr;
  std::vector<KeySpec> keys{};
  std::function<void(Job&, const RuleContext&)> rules{};
};

/// Every table of a job file, in the order they are read and documented.
const std::vector<TableSpec>& job_schema();

/// The allowed values of a key in words: "[2, 1e8]", "(0, 0.2]", "one of \"grid\", \"metis\"".
std::string allowed_text(const KeySpec& key);

/// docs/job-keys.md: every table and key with type, default, unit, allowed values and meaning.
std::string job_keys_markdown();

}  // namespace phistar::io
