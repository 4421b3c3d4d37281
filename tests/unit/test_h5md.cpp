// SPDX-License-Identifier: MIT
// Seed files: bit-for-bit round trip, the documented H5MD paths, atomic writes and clear read
// errors.
#include <gtest/gtest.h>

#include <hdf5.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>

#include "h5md_file.hpp"
#include "ls/seeding.hpp"
#include "provenance.hpp"
#include "state_validation.hpp"

namespace fs = std::filesystem;
using namespace phistar;

namespace {
// The job of sample_file's grains.
const char* const kJob =
    "[job]\nname = \"t\"\n[system]\nn = 300\nsize_ratio = 3.0\nlarge_fraction = 0.5\n"
    "[placement]\nphi = 0.05\n[agitation]\nphi = 0.5\ngrowth_rate = 0.05\n";

io::StateFile sample_file() {
  engine::SeedSpec spec;
  spec.composition = engine::binary_composition(300, 3.0, 0.5);
  spec.phi0 = 0.05, spec.phi1 = 0.5, spec.growth_rate = 0.05;
  engine::SeedReport r = engine::run_seeding(spec);
  io::StateFile f;
  f.state = r.state;
  f.observables = {{"packing_fraction", r.packing_fraction},
                   {"collisions_per_particle", r.collisions_per_particle},
                   {"reduced_pressure", r.reduced_pressure}};
  f.job_text = kJob;  // (a reader checks the grains against the job's composition)
  return f;
}

std::string temp_path(const char* name) {
  return (fs::temp_directory_path() / (std::to_string(getpid()) + name)).string();
}

bool exists(hid_t file, const char* path) { return H5Lexists(file, path, H5P_DEFAULT) > 0; }
}  // namespace

TEST(StateFile, RoundTripIsBitwise) {
  const io::StateFile f = sample_file();
  const std::string path = temp_path("rt.h5");
  io::write_state_file(path, f);
  const io::StateFile g = io::read_state_file(path);
  ASSERT_EQ(g.state.size(), f.state.size());
  EXPECT_EQ(std::memcmp(&g.state.box, &f.state.box, sizeof(double)), 0);
  for (std::size_t i = 0; i < f.state.size(); ++i) {
    EXPECT_EQ(
        std::memcmp(g.state.position[i].data(), f.state.position[i].data(), 3 * sizeof(double)), 0);
    EXPECT_EQ(
        std::memcmp(g.state.velocity[i].data(), f.state.velocity[i].data(), 3 * sizeof(double)), 0);
  }
  EXPECT_EQ(g.state.diameter, f.state.diameter);
  EXPECT_EQ(g.state.species, f.state.species);
  EXPECT_EQ(g.state.id, f.state.id);
  EXPECT_EQ(g.observables, f.observables);
  EXPECT_EQ(g.job_text, f.job_text);
  std::remove(path.c_str());
}

TEST(StateFile, FinalStateExtrasRoundTrip) {
  io::StateFile f = sample_file();
  f.edges = {f.state.box, f.state.box * 1.001, f.state.box * 0.999};  // a DEM cell is orthorhombic
  f.observable_arrays["g_largest"] = {0.0, 1.5, 0.25};
  f.grain_values["volume_sensitivity"] = std::vector<double>(f.state.size(), 4.5);
  const std::string path = temp_path("final.h5");
  io::write_state_file(path, f);
  const io::StateFile g = io::read_state_file(path);
  EXPECT_EQ(g.edges, f.edges);
  EXPECT_EQ(g.observable_arrays, f.observable_arrays);
  EXPECT_EQ(g.observables, f.observables);
  const hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  EXPECT_TRUE(exists(file, "/particles/all/volume_sensitivity"));
  H5Fclose(file);
  f.grain_values["volume_sensitivity"].pop_back();
  EXPECT_THROW(io::write_state_file(path, f),
               std::runtime_error);  // one value per grain, or nothing
  std::remove(path.c_str());
}

TEST(StateFile, H5mdLayout) {
  const std::string path = temp_path("layout.h5");
  io::write_state_file(path, sample_file());
  const hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  ASSERT_GE(file, 0);
  for (const char* p :
       {"/h5md", "/h5md/creator", "/h5md/author", "/particles/all/box", "/particles/all/box/edges",
        "/particles/all/position", "/particles/all/velocity", "/particles/all/diameter",
        "/particles/all/species", "/particles/all/id", "/observables/packing_fraction",
        "/observables/collisions_per_particle", "/observables/reduced_pressure", "/parameters/job"})
    EXPECT_TRUE(exists(file, p)) << p;
  int version[2] = {0, 0};
  const hid_t attr = H5Aopen(H5Gopen2(file, "/h5md", H5P_DEFAULT), "version", H5P_DEFAULT);
  H5Aread(attr, H5T_NATIVE_INT, version);
  EXPECT_EQ(version[0], 1);
  EXPECT_EQ(version[1], 1);
  H5Aclose(attr);
  const hid_t box = H5Gopen2(file, "/particles/all/box", H5P_DEFAULT);
  EXPECT_GT(H5Aexists(box, "boundary"), 0);
  EXPECT_GT(H5Aexists(box, "dimension"), 0);
  H5Gclose(box);
  H5Fclose(file);
  std::remove(path.c_str());
}

TEST(StateFile, WritesAtomicallyAndRejectsMissingDirectory) {
  const std::string path = temp_path("atomic.h5");
  io::write_state_file(path, sample_file());
  for (const auto& e : fs::directory_iterator(fs::temp_directory_path()))
    EXPECT_EQ(e.path().string().find(path + ".tmp"), std::string::npos)
        << "temporary left behind: " << e.path();
  EXPECT_THROW(io::check_writable("/nonexistent-dir/x.h5"), std::runtime_error);
  EXPECT_NO_THROW(io::check_writable(path));
  std::remove(path.c_str());
}

TEST(StateFile, ReadErrorsNameTheProblem) {
  const std::string path = temp_path("bad.h5");
  {
    std::FILE* f = std::fopen(path.c_str(), "w");
    std::fputs("not hdf5", f);
    std::fclose(f);
  }
  try {
    io::read_state_file(path);
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos);
  }
  std::remove(path.c_str());
}

TEST(StateFile, AnOutputDirectoryWithoutTheSpaceIsRefusedUpFront) {
  const fs::path dir = fs::temp_directory_path();
  const auto free_bytes = fs::space(dir).available;
  EXPECT_NO_THROW(io::check_writable((dir / "x.h5").string(), 1024));
  try {
    io::check_writable((dir / "x.h5").string(), free_bytes + (std::uint64_t{1} << 40));
    ADD_FAILURE() << "a request beyond the free space was accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("MB free"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("are needed"), std::string::npos) << e.what();
  }
  EXPECT_THROW(io::check_writable("/nonexistent-dir/x.h5"), std::runtime_error);
}

TEST(StateFile, CarriesTheProvenanceOfTheCodeThatWroteItAndReadsAnyOther) {
  // This build's by default: a 40-digit revision (or "unknown" outside git) and the flags.
  const std::string mine = temp_path("provenance.h5");
  io::write_state_file(mine, sample_file());
  const io::StateFile here = io::read_state_file(mine);
  EXPECT_EQ(here.provenance.version, io::this_build().version);
  EXPECT_EQ(here.provenance.revision, io::this_build().revision);
  EXPECT_EQ(here.provenance.dirty, io::this_build().dirty);
  EXPECT_EQ(here.provenance.build_flags, io::this_build().build_flags);
  EXPECT_TRUE(here.provenance.revision == "unknown" || here.provenance.revision.size() == 40);
  EXPECT_NE(here.provenance.build_flags.find("-ffp-contract=off"), std::string::npos);
  // A file of another revision reads the same, and says which.
  io::StateFile other = sample_file();
  other.provenance = {"9.9.9", std::string(40, 'a'), true, "another compiler"};
  const std::string theirs = temp_path("provenance_other.h5");
  io::write_state_file(theirs, other);
  const io::StateFile read = io::read_state_file(theirs);
  EXPECT_EQ(read.provenance.version, "9.9.9");
  EXPECT_EQ(read.provenance.revision, std::string(40, 'a'));
  EXPECT_TRUE(read.provenance.dirty);
  EXPECT_EQ(read.provenance.build_flags, "another compiler");
  EXPECT_TRUE(read.state.position == here.state.position);
  std::remove(mine.c_str());
  std::remove(theirs.c_str());
}

// Every reader validates what it read before anyone uses it: each damage below (those a foreign,
// corrupt or hand-edited file shows) is refused with the file, the dataset and what is wrong;
// nothing crashes, nothing is invented. Shapes (e.g. positions stored [N][2]) and the job text
// are checked the same way by tests/reliability/state_files_test.sh on files made with h5py.
TEST(StateFile, EveryReaderRefusesAStateItCannotTrust) {
  const io::StateFile good = sample_file();
  const std::string path = temp_path("damaged.h5");
  io::write_state_file(path, good);
  EXPECT_NO_THROW(io::read_state_file(path));
  EXPECT_NO_THROW(io::read_state_rows(path, 10, 20));
  struct Damage {
    const char* what;
    const char* dataset;  // expected in the message
    void (*apply)(io::StateFile&);
    bool slice_only = false;  // the extra per-grain datasets are read by read_state_rows alone
  };
  const Damage damages[] = {
      {"NaN position", "/particles/all/position",
       [](io::StateFile& f) { f.state.position[7][1] = std::nan(""); }},
      {"infinite position", "/particles/all/position",
       [](io::StateFile& f) { f.state.position[0][0] = INFINITY; }},
      {"position far outside the box", "/particles/all/position",
       [](io::StateFile& f) { f.state.position[3][2] = 5.0 * f.state.box; }},
      {"NaN box", "/particles/all/box/edges", [](io::StateFile& f) { f.state.box = std::nan(""); }},
      {"zero box", "/particles/all/box/edges", [](io::StateFile& f) { f.state.box = 0.0; }},
      {"negative diameter", "/particles/all/diameter",
       [](io::StateFile& f) {
         for (double& d : f.state.diameter) d = -d;
       }},
      {"negative species", "/particles/all/species",
       [](io::StateFile& f) { f.state.species[5] = -1; }},
      {"species beyond the job's", "/particles/all/species",
       [](io::StateFile& f) { f.state.species[5] = 7; }},
      {"species counts not the job's", "/particles/all/species",
       [](io::StateFile& f) {
         for (auto& s : f.state.species) s = 0;
       }},
      {"duplicate id", "/particles/all/id",
       [](io::StateFile& f) { f.state.id[4] = f.state.id[9]; }},
      {"id out of range", "/particles/all/id", [](io::StateFile& f) { f.state.id[4] = 300; }},
      {"NaN velocity", "/particles/all/velocity",
       [](io::StateFile& f) { f.state.velocity[2][0] = std::nan(""); }},
      {"a grain count that is not the job's", "/particles/all/diameter",
       [](io::StateFile& f) {
         f.state.position.pop_back(), f.state.velocity.pop_back(), f.state.diameter.pop_back();
         f.state.species.pop_back(), f.state.id.pop_back();
       }},
      {"no valid job", "/parameters/job", [](io::StateFile& f) { f.job_text = "[job]\n"; }},
      {"non-finite extra per-grain value", "/particles/all/mass",
       [](io::StateFile& f) {
         f.grain_values["mass"].assign(f.state.size(), 1.0);
         f.grain_values["mass"][1] = std::nan("");
       },
       true},
  };
  for (const Damage& d : damages) {
    io::StateFile bad = good;
    d.apply(bad);
    io::write_state_file(path, bad);
    for (int reader = d.slice_only ? 1 : 0; reader < 2; ++reader) {  // whole file, a slice
      try {
        if (reader == 0)
          io::read_state_file(path);
        else
          io::read_state_rows(path, 0, bad.state.size());
        ADD_FAILURE() << d.what << ": accepted";
      } catch (const io::InvalidStateFile& e) {
        const std::string m = e.what();
        EXPECT_EQ(m.rfind(path + ": " + d.dataset + ": ", 0), 0u) << d.what << ": " << m;
        EXPECT_EQ(m.find('\n'), std::string::npos) << m;
      }
    }
  }
  std::remove(path.c_str());
}
