// SPDX-License-Identifier: MIT
#include "folder_identity.hpp"

#include <algorithm>
#include <fstream>
#include <sstream>
#include <vector>

#include "h5md_file.hpp"
#include "job_identity.hpp"
#include "sample_files.hpp"
#include "text_file.hpp"

namespace phistar::app {

namespace fs = std::filesystem;

namespace {

/// sample- and four digits or more (io::sample_dir's names).
bool is_sample_folder(const fs::directory_entry& e) {
  const std::string name = e.path().filename().string();
  const std::string digits = name.rfind("sample-", 0) == 0 ? name.substr(7) : "";
  std::error_code ec;
  return digits.size() >= 4 &&
         std::all_of(digits.begin(), digits.end(), [](char c) { return c >= '0' && c <= '9'; }) &&
         e.is_directory(ec);
}

std::vector<fs::path> sample_folders(const fs::path& series_dir) {
  std::vector<fs::path> out;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(series_dir, ec))
    if (is_sample_folder(e)) out.push_back(e.path());
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace

std::optional<std::string> folder_job_text(const fs::path& dir) {
  std::error_code ec;
  std::vector<fs::path> states;
  if (fs::exists(dir / io::kFinalState, ec)) states.push_back(dir / io::kFinalState);
  for (const auto& [steps, path] : io::checkpoints_in(dir)) states.push_back(path);
  // A folder with no state holds no sample yet (a run stopped in its seeding, or refused): any
  // job may start it.
  if (states.empty() && !fs::exists(dir / io::kResult, ec)) return std::nullopt;
  if (std::ifstream in(dir / io::kJobFile); in) {
    std::ostringstream text;
    text << in.rdbuf();
    return text.str();
  }
  for (const auto& path : states) {
    try {
      return io::read_job_text(path.string());
    } catch (const std::exception&) {  // unreadable: the next one (a broken file is redone)
    }
  }
  return std::nullopt;
}

void check_series_folder(const io::Job& job, const fs::path& series_dir) {
  for (const auto& dir : sample_folders(series_dir)) {
    const auto text = folder_job_text(dir);
    if (!text) continue;  // nothing run there yet
    std::vector<std::string> differ;
    std::string theirs;
    try {
      const io::Job other = io::parse_stored_job(*text, (dir / io::kJobFile).string());
      theirs = " '" + other.name + "'";
      differ = io::identity_differences(job, other);
    } catch (const std::exception& e) {
      throw ForeignFolder(dir.string() + ": its recorded job does not read (" + e.what() +
                          "): --overwrite starts the series afresh, or choose another -o");
    }
    if (differ.empty()) continue;
    std::string keys;
    for (std::size_t k = 0; k < differ.size() && k < 4; ++k) keys += (k ? "; " : "") + differ[k];
    if (differ.size() > 4) keys += "; and " + std::to_string(differ.size() - 4) + " more";
    throw ForeignFolder(dir.string() + " holds a sample of another job" + theirs +
                        " (this job's vs its: " + keys +
                        "): --overwrite starts the series afresh, or choose another -o");
  }
}

void clear_series_folder(const fs::path& series_dir) {
  std::error_code ec;
  for (const auto& dir : sample_folders(series_dir)) {
    fs::remove_all(dir, ec);
    if (ec)
      throw std::runtime_error(dir.string() + ": cannot remove (--overwrite): " + ec.message());
  }
  for (const char* table : {io::kSeries, io::kSweep}) fs::remove(series_dir / table, ec);
}

void record_folder_job(const io::Job& job, const fs::path& dir, bool keep_existing) {
  std::error_code ec;
  if (keep_existing && fs::exists(dir / io::kJobFile, ec)) return;
  io::write_text_atomically((dir / io::kJobFile).string(), job.to_toml());
}

}  // namespace phistar::app
