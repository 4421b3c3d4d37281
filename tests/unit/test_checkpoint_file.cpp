// SPDX-License-Identifier: MIT
// The checkpoint format, serially: checkpoints written by the phistar of earlier days (formats 3, 4
// and 5, tests/data/checkpoints/) read back whole, each with what its format holds; today's format
// round-trips a running system exactly — the restored system continues bit for bit — and a
// damaged or foreign file is refused with the reason.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <map>
#include <string>

#include "checkpoint_file.hpp"
#include "dem/dem_system.hpp"
#include "job.hpp"
#include "ls/placement.hpp"
#include "ls/seeding.hpp"
#include "support/fixtures.hpp"

using namespace phistar;
using engine::dem::DemSnapshot;
using engine::dem::DemSystem;

namespace {

struct Fixture {
  int format;
  const char* file;
  std::uint64_t steps;
};

}  // namespace

TEST(CheckpointFile, CheckpointsOfEarlierFormatsReadBackWhole) {
  for (const Fixture& fx : {Fixture{3, "checkpoints/format3/checkpoint-000000009004.h5", 9004},
                            Fixture{4, "checkpoints/format4/checkpoint-000000009454.h5", 9454},
                            Fixture{5, "checkpoints/format5/checkpoint-000000009454.h5", 9454}}) {
    SCOPED_TRACE("format " + std::to_string(fx.format));
    const io::Checkpoint c = io::read_checkpoint(phistar::testing::fixture(fx.file).string());
    EXPECT_EQ(c.format, fx.format);
    EXPECT_EQ(c.sample, 0u);
    EXPECT_EQ(c.snapshot.steps, fx.steps);
    EXPECT_EQ(c.snapshot.grains.size(), 128u);
    EXPECT_EQ(c.rows_checksum, c.stored_checksum) << "the grains read back whole";
    const io::Job job = io::parse_stored_job(c.job_text, fx.file);
    EXPECT_EQ(job.system.n, 128);
    EXPECT_EQ(job.dem.options.law.level(), 1e4);
    EXPECT_GT(c.snapshot.time, 9.9);
    EXPECT_GT(c.seed.phi1, 0.57);
    EXPECT_FALSE(c.snapshot.targets) << "no format before 6 saved the controller's targets";
    // Format 3 had no stiffness continuation (the restored system assumes one stage), 4 saved the
    // stages, 5 the last check too.
    EXPECT_EQ(c.snapshot.stages.size(), fx.format >= 4 ? 1u : 0u);
    if (fx.format >= 4) {
      EXPECT_EQ(c.snapshot.stages.front().level, 1e4);
    }
    EXPECT_EQ(c.snapshot.last_check.has_value(), fx.format >= 5);
    // A gid block, as one rank of two reads it.
    const io::Checkpoint half =
        io::read_checkpoint(phistar::testing::fixture(fx.file).string(), 64, 64);
    EXPECT_EQ(half.snapshot.grains.size(), 64u);
    EXPECT_EQ(half.snapshot.grains.front().gid, 64);
    EXPECT_EQ(
        half.rows_checksum +
            io::read_checkpoint(phistar::testing::fixture(fx.file).string(), 0, 64).rows_checksum,
        c.stored_checksum);
  }
}

TEST(CheckpointFile, ACheckpointMadeWhenStressesWereAbsoluteIsNotContinuedUnderTheirNewMeaning) {
  // The phistar of e022301 (format 5) ran the format-5 fixture's job with stress = [2, 2, 2]: it
  // meant 2 in the unit of κ; today P = 2 is the unit. Its state cannot go on: refused, saying why.
  try {
    io::read_checkpoint(
        phistar::testing::fixture("checkpoints/format5_absolute_stress/checkpoint-000000009454.h5")
            .string());
    ADD_FAILURE() << "accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("[dem] stress was absolute (format 5, smallest stress 2"),
              std::string::npos)
        << e.what();
  }
}

namespace {

/// A settling drag that switches on at the first full window, and a stiffness continuation whose
/// second stage begins at the first check.
engine::dem::DemOptions eventful_options() {
  engine::dem::DemOptions o;
  o.settle_drift = 1.0, o.phi_drift_window = 0.5;
  o.continuation_start = 1e3, o.tolerances = {1e9, 1e9, 1e9, 1e9};
  return o;
}

/// The job of running_system's grains (a reader checks a file's grains against its job).
const char* const kJob =
    "[job]\nseed = 1\n[system]\nn = 300\nsize_ratio = 3.0\nlarge_fraction = 0.5\n"
    "[placement]\nphi = 0.05\n[agitation]\nphi = 0.66\ngrowth_rate = 0.05\n";

/// A seeded binary mixture compacted for a while: contacts, a running controller, a Φ history, the
/// drag on, a stage of the continuation begun, and an axis driven at a strain rate.
DemSystem running_system() {
  engine::SeedSpec spec;
  spec.composition = engine::binary_composition(300, 3.0, 0.5);
  spec.phi0 = 0.05, spec.phi1 = 0.66, spec.growth_rate = 0.05;
  DemSystem dem(engine::run_seeding(spec).state, eventful_options());
  for (int k = 0; k < 3000; ++k) {
    dem.step();
    if (k % 500 == 0) dem.check();
  }
  engine::dem::AxisTargets t = dem.targets();
  t[1] = {engine::dem::AxisMode::strain_rate, -1e-4};
  dem.set_targets(t);
  return dem;
}

std::string write(const DemSystem& dem, const std::string& name, io::StateFile f) {
  std::vector<engine::dem::GrainRecord> rows;
  for (std::size_t i = 0; i < dem.particles().owned; ++i) rows.push_back(dem.particles().record(i));
  std::sort(rows.begin(), rows.end(), [](const auto& a, const auto& b) { return a.gid < b.gid; });
  f.state = engine::dem::state_of(rows, dem.cell().length);
  f.edges = dem.cell().length;
  io::add_restart_rows(f, rows);
  f.checkpoint_integers["checksum"] = {io::rows_checksum(rows)};
  const std::string path = (std::filesystem::temp_directory_path() / name).string();
  io::write_state_file(path, f);
  return path;
}

}  // namespace

TEST(CheckpointFile, TodaysFormatRoundTripsARunningSystemThatContinuesBitForBit) {
  DemSystem dem = running_system();
  ASSERT_GT(dem.stiffness_stages().size(), 1u);
  ASSERT_GE(dem.settled_since(), 0.0);
  const DemSnapshot saved = dem.snapshot(false);
  const std::string path = write(dem, "phistar_checkpoint_roundtrip.h5",
                                 io::checkpoint_shared_part(saved, dem.packing_fraction(),
                                                            {0.64, 321.0, 0.05}, 12.5, 7, kJob));
  const io::Checkpoint c = io::read_checkpoint(path);
  EXPECT_EQ(c.format, io::kCheckpointFormat);
  EXPECT_EQ(c.sample, 7u);
  EXPECT_EQ(c.wall_seconds, 12.5);
  EXPECT_EQ(c.seed.collisions_per_grain, 321.0);
  EXPECT_EQ(c.rows_checksum, c.stored_checksum);
  const DemSnapshot& r = c.snapshot;
  EXPECT_EQ(r.time, saved.time);
  EXPECT_EQ(r.steps, saved.steps);
  EXPECT_EQ(r.cell.length, saved.cell.length);
  EXPECT_EQ(r.cell.strain_rate, saved.cell.strain_rate);
  EXPECT_EQ(r.phi_history, saved.phi_history);
  EXPECT_EQ(r.sums, saved.sums);
  EXPECT_EQ(r.settled_since, saved.settled_since);
  EXPECT_EQ(r.stages, saved.stages);
  ASSERT_TRUE(r.targets && saved.targets);
  EXPECT_EQ(*r.targets, *saved.targets);
  ASSERT_TRUE(r.last_check && saved.last_check);
  EXPECT_EQ(r.last_check->stress_error, saved.last_check->stress_error);
  // The restored system (the file's rows, in gid order) takes the saved one's next steps, bit for
  // bit.
  DemSystem again(r, eventful_options());
  for (int k = 0; k < 500; ++k) dem.step(), again.step();
  auto by_gid = [](const DemSystem& d) {  // storage orders differ: compare grain by grain
    std::map<std::int64_t, std::pair<engine::Vec3, engine::Vec3>> out;
    for (std::size_t i = 0; i < d.particles().owned; ++i)
      out[d.particles().gid[i]] = {d.particles().s[i], d.particles().u[i]};
    return out;
  };
  EXPECT_TRUE(by_gid(dem) == by_gid(again));
  EXPECT_EQ(dem.cell().length, again.cell().length);
  std::remove(path.c_str());
}

TEST(CheckpointFile, ADamagedOrForeignCheckpointIsRefusedWithTheReason) {
  DemSystem dem = running_system();
  const DemSnapshot saved = dem.snapshot(false);
  auto shared = [&] {
    return io::checkpoint_shared_part(saved, dem.packing_fraction(), {}, 0.0, 0, kJob);
  };
  auto refusal = [](const std::string& path) {
    try {
      io::read_checkpoint(path);
    } catch (const std::runtime_error& e) {
      std::remove(path.c_str());
      return std::string(e.what());
    }
    std::remove(path.c_str());
    return std::string("accepted");
  };
  io::StateFile future = shared();
  future.checkpoint_integers["format"] = {99};
  EXPECT_NE(refusal(write(dem, "phistar_cp_future.h5", future)).find("another checkpoint format"),
            std::string::npos);
  io::StateFile altered = shared();
  altered.checkpoint_values["time"][0] += 1.0;  // after the checksum was taken
  EXPECT_NE(refusal(write(dem, "phistar_cp_altered.h5", altered)).find("checksum mismatch"),
            std::string::npos);
  io::StateFile short_history = shared();
  short_history.checkpoint_values.erase("stiffness_stages");
  EXPECT_NE(refusal(write(dem, "phistar_cp_missing.h5", short_history)).find("checksum"),
            std::string::npos)
      << "a removed item changes the checksum first";
}
