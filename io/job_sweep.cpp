// SPDX-License-Identifier: MIT
// Sweeps: a [sweep] table expands one job file into a series per combination of values, each read
// and validated in full as its own job (job.cpp), and the reading of job files from disk.
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <vector>

#include "job.hpp"
#include "job_error.hpp"
#include "job_schema.hpp"
#include "job_toml.hpp"

namespace phistar::io {

namespace {

/// One swept key: its dotted path, where it was written, and its values.
struct SweepKey {
  std::string key;
  const toml::array* values;
  long line, column;
};

/// The leaves of [sweep] (written `"system.n" = [...]` or `system.n = [...]`, a nested table), each
/// checked to be a non-empty list of distinct values of a key of a job table.
void sweep_keys(const toml::table& t, const std::string& prefix, const std::string& file,
                std::vector<SweepKey>& out) {
  for (auto&& [k, v] : t) {
    const std::string key =
        prefix.empty() ? std::string(k.str()) : prefix + "." + std::string(k.str());
    const long line = static_cast<long>(k.source().begin.line);
    if (const toml::table* sub = v.as_table()) {
      sweep_keys(*sub, key, file, out);
      continue;
    }
    const auto dot = key.find('.');
    const std::string table = dot == std::string::npos ? "" : key.substr(0, dot);
    const auto& schema = job_schema();
    if (std::none_of(schema.begin(), schema.end(),
                     [&](const auto& spec) { return spec.name == table; }))
      throw JobError(file, line, "sweep." + key, render(v),
                     "a swept key names a key of a job table, e.g. \"system.n\" = [352, 704] or "
                     "\"system.large_fraction\" = [0.3, 0.5, 0.7] (tables: " +
                         job_table_list(", ") + ")");
    const toml::array* values = v.as_array();
    if (!values || values->empty() || values->is_array_of_tables())
      throw JobError(file, line, "sweep." + key, render(v),
                     "must be a non-empty list of the values the key takes");
    for (std::size_t a = 0; a < values->size(); ++a)
      for (std::size_t b = 0; b < a; ++b)
        if (render(*values->get(a)) == render(*values->get(b)))
          throw JobError(file, line, "sweep." + key, render(v),
                         "lists " + render(*values->get(a)) + " twice");
    out.push_back({key, values, line, static_cast<long>(k.source().begin.column)});
  }
}

/// A value as a folder-name fragment: its text without quotes, '/' and spaces replaced.
std::string folder_text(const toml::node& n) {
  std::string s = n.is_string() ? *n.value<std::string>() : render(n);
  for (char& c : s)
    if (c == '/' || c == ' ' || c == '\\') c = '_';
  return s;
}

/// Puts `value` at the dotted `key` of `root` (creating tables on the way).
bool assign(toml::table& root, const std::string& key, const toml::node& value) {
  toml::table* t = &root;
  std::size_t at = 0;
  for (auto dot = key.find('.'); dot != std::string::npos; at = dot + 1, dot = key.find('.', at)) {
    const std::string part = key.substr(at, dot - at);
    if (!t->contains(part)) t->insert(part, toml::table{});
    toml::table* next = t->get(part)->as_table();
    if (!next) return false;
    t = next;
  }
  value.visit([&](auto&& v) { t->insert_or_assign(key.substr(at), v); });
  return true;
}

}  // namespace

std::vector<Job> parse_jobs(const std::string& text, const std::string& name) {
  toml::table root = parse_toml(text, name);
  const toml::node* sweep = root.get("sweep");
  if (!sweep) return {parse_table(root, name)};
  const long sweep_line = static_cast<long>(sweep->source().begin.line);
  if (!sweep->is_table())
    throw JobError(name, sweep_line, "sweep", render(*sweep), "must be a table [sweep]");
  std::vector<SweepKey> keys;
  sweep_keys(*sweep->as_table(), "", name, keys);
  for (std::size_t a = 0; a < keys.size(); ++a)
    for (std::size_t b = 0; b < a; ++b)
      if (keys[a].key == keys[b].key)
        throw JobError(name, std::max(keys[a].line, keys[b].line), "sweep." + keys[a].key, "",
                       "is swept twice");
  // toml++ iterates a table in key order: put the keys back in the order they were written
  std::sort(keys.begin(), keys.end(), [](const SweepKey& a, const SweepKey& b) {
    return a.line != b.line ? a.line < b.line : a.column < b.column;
  });
  if (keys.empty())
    throw JobError(name, sweep_line, "sweep", "",
                   "lists no key: give e.g. \"system.n\" = [352, 704]");
  std::size_t points = 1;
  for (const auto& k : keys) points *= k.values->size();
  if (points > 10000)
    throw JobError(name, sweep_line, "sweep", "",
                   std::to_string(points) + " combinations: at most 10000");
  // Folder labels use the last part of each key unless two keys share it.
  std::map<std::string, int> last_uses;
  auto last = [](const std::string& k) { return k.substr(k.rfind('.') + 1); };
  for (const auto& k : keys) ++last_uses[last(k.key)];
  std::vector<Job> jobs;
  std::set<std::string> labels;
  for (std::size_t point = 0; point < points; ++point) {
    // Parsed again for each point rather than copied: toml++ drops the source positions of copied
    // nodes, and every error must name its line.
    toml::table t = parse_toml(text, name);
    t.erase("sweep");
    std::vector<SweepValue> values;
    std::map<std::string, long> lines;
    std::string label;
    std::size_t rest = point;
    for (std::size_t k = keys.size(); k-- > 0;) {  // the first key varies slowest
      const toml::node& v = *keys[k].values->get(rest % keys[k].values->size());
      rest /= keys[k].values->size();
      const toml::node* held = t.at_path(keys[k].key).node();
      if (held && held->is_table())
        throw JobError(name, keys[k].line, "sweep." + keys[k].key, render(v),
                       "names a table, not a key");
      if (!assign(t, keys[k].key, v))
        throw JobError(name, keys[k].line, "sweep." + keys[k].key, render(v),
                       "its path goes through a key that is not a table");
      values.insert(values.begin(), {keys[k].key, render(v)});
      lines[keys[k].key] =
          v.source().begin.line > 0 ? static_cast<long>(v.source().begin.line) : keys[k].line;
      const std::string part =
          (last_uses[last(keys[k].key)] > 1 ? keys[k].key : last(keys[k].key)) + "=" +
          folder_text(v);
      label = label.empty() ? part : part + "_" + label;
    }
    if (!labels.insert(label).second)
      throw JobError(name, sweep_line, "sweep", "",
                     "two series would share the folder " + label +
                         " (values that differ only by '/', ' ' or '\\\\')");
    Job job = parse_table(t, name, lines);
    job.sweep = std::move(values);
    job.sweep_label = label;
    jobs.push_back(std::move(job));
  }
  return jobs;
}

namespace {
std::string read_job_file(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec))
    throw JobError(path, 0, "", "", "is a directory, not a job file (TOML)");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw JobError(path, 0, "", "", "cannot read the job file");
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

/// A job without a name is named after its file; each point of a sweep after the job and its label.
void name_jobs(std::vector<Job>& jobs, const std::string& path) {
  for (Job& job : jobs) {
    if (job.name.empty()) {
      const auto slash = path.find_last_of('/');
      std::string stem = path.substr(slash == std::string::npos ? 0 : slash + 1);
      if (auto dot = stem.rfind('.'); dot != std::string::npos) stem.resize(dot);
      job.name = stem;
    }
    if (!job.sweep_label.empty()) job.name += ":" + job.sweep_label;
  }
}
}  // namespace

std::vector<Job> load_jobs(const std::string& path) {
  std::vector<Job> jobs = parse_jobs(read_job_file(path), path);
  name_jobs(jobs, path);
  return jobs;
}

Job load_job(const std::string& path) {
  std::vector<Job> jobs{parse_job(read_job_file(path), path)};
  name_jobs(jobs, path);
  return jobs.front();
}

}  // namespace phistar::io
