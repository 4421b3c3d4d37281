// SPDX-License-Identifier: MIT
// Strict job validation: every file in tests/data/bad_jobs names the line and message it must produce
// (first two comment lines); every job shipped in jobs/ parses; the resolved job round-trips.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>

#include "job.hpp"
#include "job_error.hpp"

namespace fs = std::filesystem;
using namespace phistar;

namespace {
fs::path source_dir() {
  const char* s = std::getenv("PHISTAR_SOURCE_DIR");
  return s ? fs::path(s) : fs::path(".");
}

std::string header_value(const fs::path& file, const std::string& tag) {
  std::ifstream in(file);
  std::string line;
  while (std::getline(in, line))
    if (line.rfind("# " + tag + ": ", 0) == 0) return line.substr(tag.size() + 4);
  return {};
}
}  // namespace

TEST(JobValidation, EveryMalformedJobGivesItsMessage) {
  int checked = 0;
  for (const auto& entry : fs::directory_iterator(source_dir() / "tests/data/bad_jobs")) {
    const std::string path = entry.path().string();
    const std::string expect = header_value(entry.path(), "expect");
    const std::string line = header_value(entry.path(), "expect-line");
    ASSERT_FALSE(expect.empty()) << path << " lacks its '# expect:' line";
    try {
      io::load_job(path);
      ADD_FAILURE() << path << " was accepted";
    } catch (const io::JobError& e) {
      const std::string msg = e.what();
      EXPECT_EQ(msg.rfind(path + ":" + line + ": ", 0), 0u) << msg;
      EXPECT_NE(msg.find(expect), std::string::npos) << "expected «" << expect << "» in «" << msg << "»";
      EXPECT_EQ(msg.find('\n'), std::string::npos) << "one line only: " << msg;
    }
    ++checked;
  }
  EXPECT_GE(checked, 10);
}

TEST(JobValidation, MissingFile) {
  EXPECT_THROW(io::load_job("/nonexistent/job.toml"), io::JobError);
}

TEST(JobFiles, PaperJobsParseWithTheRightComposition) {
  const io::Job c01 = io::load_job((source_dir() / "jobs/paper/C01.toml").string());
  EXPECT_EQ(c01.name, "C01");
  EXPECT_EQ(c01.system.composition.total(), 1372);
  EXPECT_EQ(c01.system.composition.species.size(), 1u);
  EXPECT_EQ(c01.agitation.phi, 0.59);
  EXPECT_EQ(c01.agitation.collisions_per_grain, 80.0);

  const io::Job b10 = io::load_job((source_dir() / "jobs/paper/B10.toml").string());
  EXPECT_EQ(b10.system.composition.total(), 2916);
  ASSERT_EQ(b10.system.composition.species.size(), 2u);
  EXPECT_EQ(b10.system.composition.species[1].count, 104);
  EXPECT_EQ(b10.agitation.phi, 0.68);
}

TEST(JobFiles, EveryShippedJobParses) {
  int n = 0;
  for (const auto& entry : fs::recursive_directory_iterator(source_dir() / "jobs"))
    if (entry.path().extension() == ".toml") {
      EXPECT_NO_THROW(io::load_job(entry.path().string())) << entry.path();
      ++n;
    }
  EXPECT_GE(n, 3);
}

TEST(ResolvedJob, RoundTripsAndFillsDefaults) {
  const io::Job a = io::parse_job(R"(
[system]
n = 700
size_ratio = 3
large_fraction = 0.5
[placement]
phi = 0.05
[agitation]
phi = 0.68
collisions_per_grain = 300
[dem]
contact = "hertz"
stiffness = 1e4
stress = [1.2, 1, 1]
)",
                                  "inline.toml");
  const std::string text = a.to_toml();
  const io::Job b = io::parse_job(text, "resolved.toml");
  EXPECT_EQ(b.to_toml(), text);
  EXPECT_EQ(b.system.composition.species[1].count, 25);
  EXPECT_EQ(b.agitation.skin, a.agitation.skin);
  EXPECT_NE(text.find("temperature_tolerance"), std::string::npos);  // defaults are explicit
  EXPECT_NE(text.find("force_tolerance"), std::string::npos);
  ASSERT_TRUE(b.has_dem);
  EXPECT_EQ(b.dem_options().law.model, engine::dem::ContactModel::hertz);
  EXPECT_DOUBLE_EQ(b.dem_options().law.stiffness, 1e6);  // Ẽ = κ^{3/2}
  EXPECT_EQ(b.dem_options().target_stress[0], 1.2);
}

TEST(ResolvedJob, ExplicitSpeciesAreSortedAndNormalised) {
  const io::Job j = io::parse_job(R"(
[system]
[[system.species]]
diameter = 6.0
count = 10
[[system.species]]
diameter = 2.0
count = 300
[placement]
phi = 0.05
[agitation]
phi = 0.6
growth_rate = 0.05
)",
                                  "species.toml");
  ASSERT_EQ(j.system.composition.species.size(), 2u);
  EXPECT_EQ(j.system.composition.species[0].diameter, 1.0);
  EXPECT_EQ(j.system.composition.species[0].count, 300);
  EXPECT_EQ(j.system.composition.species[1].diameter, 3.0);
  EXPECT_EQ(io::parse_job(j.to_toml(), "again.toml").to_toml(), j.to_toml());
}

TEST(Job, EveryPaperJobParsesWithItsSeriesSize) {
  // M of PROTOCOL.md §7 Table 1 for the series written so far.
  const std::map<std::string, std::int64_t> table1 = {{"A00", 5}, {"A01", 5}, {"C00", 10}, {"C01", 8}, {"B10", 5},
                                                      {"B11", 5}, {"C10", 10}, {"C11", 10}, {"D10", 20}, {"B20", 5},
                                                      {"B21", 3}, {"C20", 10}, {"D20", 20}, {"D21", 20}, {"E20", 40}};
  int files = 0;
  for (const auto& entry : fs::directory_iterator(source_dir() / "jobs/paper")) {
    if (entry.path().extension() != ".toml") continue;
    const io::Job job = io::load_job(entry.path().string());
    ASSERT_TRUE(job.has_dem) << entry.path();
    ASSERT_TRUE(table1.count(job.name)) << entry.path() << " is not a Table 1 series";
    EXPECT_EQ(job.series.samples, table1.at(job.name)) << entry.path();
    const io::Job again = io::parse_job(job.to_toml(), "resolved");
    EXPECT_EQ(again.to_toml(), job.to_toml());
    ++files;
  }
  EXPECT_GE(files, 4);
}
