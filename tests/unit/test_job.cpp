// SPDX-License-Identifier: MIT
// Strict job validation: every file in tests/data/bad_jobs names the line and message it must
// produce (first two comment lines); every job shipped in jobs/ parses; the resolved job
// round-trips.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <string>

#include "job.hpp"
#include "job_error.hpp"
#include "job_identity.hpp"
#include "support/fixtures.hpp"

namespace fs = std::filesystem;
using namespace phistar;

namespace {
using phistar::testing::source_dir;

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
      EXPECT_NE(msg.find(expect), std::string::npos)
          << "expected «" << expect << "» in «" << msg << "»";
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
      EXPECT_NO_THROW(io::load_jobs(entry.path().string())) << entry.path();
      ++n;
    }
  EXPECT_GE(n, 3);
}

TEST(ResolvedJob, RoundTripsAndFillsDefaults) {
  const io::Job a = io::load_job(phistar::testing::fixture("jobs/hertz_axial.toml").string());
  const std::string text = a.to_toml();
  const io::Job b = io::parse_job(text, "resolved.toml");
  EXPECT_EQ(b.to_toml(), text);
  EXPECT_EQ(b.system.composition.species[1].count, 25);
  EXPECT_EQ(b.agitation.skin, a.agitation.skin);
  EXPECT_NE(text.find("temperature_tolerance"), std::string::npos);  // defaults are explicit
  EXPECT_NE(text.find("force_tolerance"), std::string::npos);
  ASSERT_TRUE(b.has_dem);
  EXPECT_EQ(b.dem_options().law.model(), engine::dem::ContactModel::hertz);
  EXPECT_EQ(b.dem_options().law.level(), 1e4);             // κ as written
  EXPECT_DOUBLE_EQ(b.dem_options().law.stiffness(), 1e6);  // Ẽ = κ^{3/2}
  EXPECT_EQ(b.dem_options().target_stress[0], 1.2);
  EXPECT_NE(text.find("deviatoric_relaxation_time = 0.0"),
            std::string::npos);  // the rule of DemOptions unless set
  EXPECT_EQ(io::parse_job(phistar::testing::fixture_text("jobs/small_growth.toml") +
                              "[dem]\ndeviatoric_relaxation_time = 0.02\n",
                          "shape.toml")
                .dem_options()
                .deviatoric_relaxation_time,
            0.02);
}

TEST(ResolvedJob, AboveKappa1e4TheCompactionStartsWithAContinuationFrom1e4UnlessItIsSetTo0) {
  const auto job = [](const std::string& dem) {
    return io::parse_job(phistar::testing::fixture_text("jobs/small_growth.toml") + "[dem]\n" + dem,
                         "inline.toml");
  };
  EXPECT_EQ(job("stiffness = 1e5\n").dem_options().continuation_start, 1e4);
  EXPECT_EQ(job("contact = \"hertz\"\nstiffness = 3e4\n").dem_options().continuation_start,
            1e4);  // a level
  EXPECT_EQ(job("stiffness = 1e4\n").dem_options().continuation_start, 0.0);
  EXPECT_EQ(job("stiffness = 1e3\n").dem_options().continuation_start, 0.0);
  EXPECT_EQ(job("stiffness = 1e5\ncontinuation_start = 0\n").dem_options().continuation_start,
            0.0);  // direct
  EXPECT_EQ(job("stiffness = 1e5\ncontinuation_start = 3e3\n").dem_options().continuation_start,
            3e3);
  EXPECT_EQ(job("initial_velocity_scale = 0.5\n").dem_options().initial_velocity_scale, 0.5);
  EXPECT_EQ(job("").dem_options().initial_velocity_scale, 0.0);  // from rest by default
  EXPECT_THROW(job("initial_velocity_scale = -1\n"), io::JobError);
  const io::Job resolved = io::parse_job(job("stiffness = 1e5\n").to_toml(), "resolved.toml");
  EXPECT_EQ(resolved.dem_options().continuation_start, 1e4);  // the resolved job says what ran
}

// A key added with a new default: a job file that leaves it out gets today's default; a resolved
// job read back from an older file (which lacks it) gets what that version did, so that its
// samples and checkpoints are told apart from today's.
TEST(ResolvedJob, AStoredJobWrittenBeforeAKeyExistedTakesTheOlderBehaviour) {
  const std::string file =
      phistar::testing::fixture_text("jobs/small_growth.toml") + "[dem]\nstiffness = 1e4\n";
  const io::Job today = io::parse_job(file, "today.toml");
  EXPECT_EQ(today.dem_options().force_criterion, engine::dem::ForceCriterion::elastic);
  std::string old = today.to_toml();  // as an older phistar wrote it: no force_criterion line
  const auto at = old.find("force_criterion = ");
  ASSERT_NE(at, std::string::npos);
  old.erase(at, old.find('\n', at) + 1 - at);
  const io::Job stored = io::parse_stored_job(old, "sample-0000/job.toml");
  EXPECT_EQ(stored.dem_options().force_criterion, engine::dem::ForceCriterion::total);
  EXPECT_NE(io::identity_digest(stored), io::identity_digest(today));
  // … and it is the same job as today's that asks for the older behaviour: its finished samples
  // (result.json's identity, from before the key) and checkpoints are that job's.
  const io::Job asks_total = io::parse_job(file + "force_criterion = \"total\"\n", "total.toml");
  EXPECT_EQ(io::identity_digest(stored), io::identity_digest(asks_total));
  std::string older_identity = today.restart_identity();  // what an older phistar digested
  older_identity.erase(older_identity.find("force_criterion = "),
                       older_identity.find('\n', older_identity.find("force_criterion = ")) + 1 -
                           older_identity.find("force_criterion = "));
  EXPECT_EQ(asks_total.restart_identity(), older_identity);
  // A stored job that has the key keeps its value.
  EXPECT_EQ(io::parse_stored_job(today.to_toml(), "job.toml").dem_options().force_criterion,
            engine::dem::ForceCriterion::elastic);
}

TEST(ResolvedJob, ExplicitSpeciesAreSortedAndNormalised) {
  const io::Job j = io::load_job(phistar::testing::fixture("jobs/two_species.toml").string());
  ASSERT_EQ(j.system.composition.species.size(), 2u);
  EXPECT_EQ(j.system.composition.species[0].diameter, 1.0);
  EXPECT_EQ(j.system.composition.species[0].count, 300);
  EXPECT_EQ(j.system.composition.species[1].diameter, 3.0);
  EXPECT_EQ(io::parse_job(j.to_toml(), "again.toml").to_toml(), j.to_toml());
}

TEST(Job, EveryPaperJobParsesWithItsSeriesSize) {
  // M of docs/protocol.md §7 Table 1 for the series written so far.
  const std::map<std::string, std::int64_t> table1 = {
      {"A00", 5}, {"A01", 5},  {"C00", 10}, {"C01", 8},  {"B10", 5},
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

TEST(Sweep, EverySweepJobExpandsToResolvedSeries) {
  int files = 0;
  for (const auto& entry : fs::directory_iterator(source_dir() / "jobs/sweeps")) {
    if (entry.path().extension() != ".toml") continue;
    const auto jobs = io::load_jobs(entry.path().string());
    EXPECT_GE(jobs.size(), 2u) << entry.path() << " sweeps nothing";
    std::set<std::string> labels;
    for (const auto& job : jobs) {
      EXPECT_TRUE(job.has_dem) << entry.path();
      EXPECT_EQ(job.system.composition.total(), job.system.n) << entry.path();
      EXPECT_TRUE(labels.insert(job.sweep_label).second)
          << entry.path() << ": two series named " << job.sweep_label;
      EXPECT_EQ(io::parse_job(job.to_toml(), "resolved").to_toml(), job.to_toml()) << entry.path();
    }
    ++files;
  }
  EXPECT_GE(files, 3);
}

namespace {
/// 13 lines, without a comment: the tests append a [sweep] at line 14 and check the lines errors
/// name.
const std::string kSweepBase = phistar::testing::fixture_text("jobs/sweep_base.toml");
}  // namespace

TEST(Sweep, ExpandsToEveryCombinationInOrder) {
  const std::string text = kSweepBase + R"(
[sweep]
"system.n" = [352, 704, 1372]
system.large_fraction = [0.5, 0.7]
dem.stiffness = [1e4]
)";
  const auto jobs = io::parse_jobs(text, "sweep.toml");
  ASSERT_EQ(jobs.size(), 6u);
  const std::vector<std::pair<std::int64_t, double>> expect = {
      {352, 0.5}, {352, 0.7}, {704, 0.5}, {704, 0.7}, {1372, 0.5}, {1372, 0.7}};
  for (std::size_t k = 0; k < jobs.size(); ++k) {
    EXPECT_EQ(jobs[k].system.n, expect[k].first);
    EXPECT_EQ(jobs[k].system.large_fraction, expect[k].second);
    EXPECT_EQ(jobs[k].system.composition.total(), expect[k].first);
    ASSERT_EQ(jobs[k].sweep.size(), 3u);
    EXPECT_EQ(jobs[k].sweep[0].key, "system.n");
    EXPECT_EQ(jobs[k].sweep[1].key, "system.large_fraction");
    // each point resolves to a plain job (no sweep left) that parses back to itself
    EXPECT_EQ(io::parse_job(jobs[k].to_toml(), "again.toml").to_toml(), jobs[k].to_toml());
  }
  EXPECT_EQ(jobs[0].sweep_label, "n=352_large_fraction=0.5_stiffness=10000");
  EXPECT_EQ(jobs[5].sweep_label, "n=1372_large_fraction=0.7_stiffness=10000");
  EXPECT_EQ(jobs[3].sweep[0].value, "704");
  // the N2 of each point is the helper's rounding for that point
  EXPECT_EQ(jobs[0].system.composition.species[1].count, 13);
  EXPECT_EQ(jobs[1].system.composition.species[1].count, 28);
}

TEST(Sweep, KeysSharingALastPartAreLabelledInFull) {
  const auto jobs = io::parse_jobs(
      kSweepBase + "[sweep]\n\"placement.phi\" = [0.05, 0.1]\n\"agitation.phi\" = [0.6, 0.62]\n",
      "s.toml");
  ASSERT_EQ(jobs.size(), 4u);
  EXPECT_EQ(jobs[1].sweep_label, "placement.phi=0.05_agitation.phi=0.62");
  EXPECT_EQ(jobs[1].agitation.phi, 0.62);
}

TEST(Sweep, BadSweepsNameTheirLine) {
  auto error_of = [](const std::string& sweep) {
    try {
      io::parse_jobs(kSweepBase + "[sweep]\n" + sweep, "s.toml");
    } catch (const io::JobError& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  // the base has 13 lines, [sweep] is line 14: the swept key is on line 15
  EXPECT_NE(error_of("\"system.n\" = 352\n")
                .find("s.toml:15: key 'sweep.system.n' = 352: must be a non-empty list"),
            std::string::npos);
  EXPECT_NE(error_of("\"system.n\" = []\n").find("must be a non-empty list"), std::string::npos);
  EXPECT_NE(error_of("\"n\" = [352]\n").find("s.toml:15: key 'sweep.n'"), std::string::npos);
  EXPECT_NE(error_of("\"results.n\" = [352]\n").find("names a key of a job table"),
            std::string::npos);
  EXPECT_NE(error_of("\"system.n\" = [352, 352]\n").find("lists 352 twice"), std::string::npos);
  EXPECT_NE(error_of("\"system\" = [1]\n").find("names a key of a job table"), std::string::npos);
  // a value that is invalid for its key is reported by the key's own validation, at the sweep's
  // line
  const std::string range = error_of("\"system.n\" = [352,\n  1]\n");
  EXPECT_NE(range.find("s.toml:16: key 'system.n' = 1: must be an integer in [2,"),
            std::string::npos)
      << range;
  EXPECT_NE(error_of("\"dem.no_such_key\" = [1]\n")
                .find("s.toml:15: key 'dem.no_such_key' = 1: unknown key"),
            std::string::npos);
  EXPECT_NE(error_of("\"system.n\" = [352]\nsystem.n = [704]\n")
                .find("s.toml:16: key 'sweep.system.n': is swept twice"),
            std::string::npos);
  EXPECT_NE(error_of("\"job.description\" = [\"a b\", \"a_b\"]\n")
                .find("share the folder description=a_b"),
            std::string::npos);
  // a bad value that is not swept keeps its own line (line 13: stiffness)
  try {
    std::string text = kSweepBase + "[sweep]\n\"system.n\" = [352, 704]\n";
    text.replace(text.find("stiffness = 1e4"), 15, "stiffness = -5");
    io::parse_jobs(text, "s.toml");
    ADD_FAILURE() << "accepted";
  } catch (const io::JobError& e) {
    EXPECT_NE(std::string(e.what()).find("s.toml:13: key 'dem.stiffness' = -5"), std::string::npos)
        << e.what();
  }
  // a sweep given to a one-series reader
  try {
    io::parse_job(kSweepBase + "[sweep]\n\"system.n\" = [352]\n", "s.toml");
    ADD_FAILURE() << "accepted";
  } catch (const io::JobError& e) {
    EXPECT_NE(std::string(e.what()).find("s.toml:14: key 'sweep': this file is a sweep"),
              std::string::npos)
        << e.what();
  }
}

// A sample folder belongs to a job by the restart identity: keys that change a trajectory make
// another job, named with both values; keys that do not (the name, the series size, max_time,
// checkpoints) leave it the same; the digest follows the identity alone.
TEST(JobIdentity, DifferingTrajectoryKeysAreNamedAndOthersIgnored) {
  const std::string base = phistar::testing::fixture_text("jobs/cli_tiny.toml");
  const io::Job a = io::parse_job(base, "a.toml");
  EXPECT_TRUE(io::identity_differences(a, a).empty());
  const io::Job renamed = io::parse_job(
      base + "[job]\nname = 'other'\n[series]\nsamples = 9\n[output]\ncheckpoint_steps = 5\n",
      "b.toml");
  EXPECT_TRUE(io::identity_differences(a, renamed).empty());
  EXPECT_EQ(io::identity_digest(a), io::identity_digest(renamed));
  EXPECT_EQ(io::identity_digest(a).size(), 16u);

  std::string changed = base;
  changed.replace(changed.find("n = 256"), 7, "n = 300");
  changed.replace(changed.find("stiffness = 1e4"), 15, "stiffness = 1e3");
  changed += "[job]\nseed = 11\n";
  const io::Job b = io::parse_job(changed, "c.toml");
  const auto differ = io::identity_differences(a, b);
  ASSERT_EQ(differ.size(), 3u);
  std::set<std::string> keys;
  for (const auto& d : differ) keys.insert(d.substr(0, d.find(" = ")));
  EXPECT_EQ(keys, (std::set<std::string>{"system.n", "dem.stiffness", "job.seed"}));
  EXPECT_NE(std::find(differ.begin(), differ.end(), "system.n = 256 vs 300"), differ.end());
  EXPECT_NE(io::identity_digest(a), io::identity_digest(b));
}
