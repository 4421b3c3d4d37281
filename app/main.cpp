// SPDX-License-Identifier: MIT
/// phistar: the command line. Subcommands map one to one onto the stages of docs/protocol.md; each
/// returns the process status (0 done, 2 bad input, 1 failure).
#include <CLI/CLI.hpp>

#include <cstdint>
#include <cstdio>
#include <exception>
#include <new>
#include <optional>
#include <string>

#include "communicator.hpp"
#include "export_command.hpp"
#include "hdf5_errors.hpp"
#include "job_schema.hpp"
#include "provenance.hpp"
#include "run_command.hpp"
#include "seed_command.hpp"
#include "stats_command.hpp"

int main(int argc, char** argv) {
  CLI::App cli{
      "phistar — maximum random packing fraction Φ* of sphere mixtures (Roux, Chevoir & "
      "Toussaint)"};
  cli.set_version_flag("--version", "phistar " + phistar::io::describe(phistar::io::this_build()) +
                                        "; built with " + phistar::io::this_build().build_flags);
  cli.require_subcommand(1);

  std::string job, output;
  std::uint64_t sample = 0;
  auto* seed = cli.add_subcommand(
      "seed", "place and agitate (serial Lubachevsky–Stillinger stage); write an H5MD state");
  seed->add_option("job", job, "job file (TOML)")->required();
  seed->add_option("-o,--output", output, "output HDF5 file (H5MD 1.1 layout)")->required();
  seed->add_option("--sample", sample, "sample index k: the random stream of the job seed")
      ->default_val(0);

  std::string outdir;
  auto* run = cli.add_subcommand(
      "run",
      "seed, then DEM compaction to equilibrium; write OUTDIR/sample-KKKK/{final.h5,result.json}");
  run->add_option("job", job, "job file (TOML) with a [dem] table")->required();
  run->add_option("-o,--output", outdir, "output directory")->required();
  std::optional<std::uint64_t> only_sample;
  std::optional<std::int64_t> samples;
  auto* one = run->add_option("--sample", only_sample,
                              "run only sample k (random stream k of the job seed)");
  run->add_option("--samples", samples,
                  "number of samples M of the series (default: the job's [series] samples)")
      ->check(CLI::PositiveNumber)
      ->excludes(one);
  bool resume = false;
  run->add_flag("--resume", resume,
                "continue an interrupted run in OUTDIR (finished samples kept, the others from "
                "their latest valid "
                "checkpoint); an error if OUTDIR holds nothing to continue. A plain rerun "
                "continues the same way");
  bool overwrite = false;
  run->add_flag("--overwrite", overwrite,
                "start afresh: remove what earlier runs wrote in OUTDIR (every sample folder of "
                "the series, also with --sample, series.csv, sweep.csv) first; without it, a "
                "sample folder of another job is an error")
      ->excludes("--resume");
  std::optional<int> ranks_per_sample;
  run->add_option(
      "--ranks-per-sample", ranks_per_sample,
      "ensemble mode: groups of R ranks run different samples at once (R divides the rank count)");

  std::string state, stats_json;
  auto* stats = cli.add_subcommand(
      "stats", "contact-network statistics of a saved final state (any number of MPI ranks)");
  stats->add_option("state", state, "final.h5 written by phistar run")->required();
  stats->add_option("-o,--output", stats_json, "also write the statistics as JSON");

  std::string format, export_out;
  auto* exp = cli.add_subcommand(
      "export", "write a state file as extended XYZ or a LAMMPS data file (for OVITO)");
  exp->add_option("state", state, "state file (seed, final.h5 or checkpoint)")->required();
  exp->add_option("--format", format, "xyz (extended XYZ) or lammps-data (atom_style sphere)")
      ->required();
  exp->add_option("-o,--output", export_out, "output file")->required();

  auto* check = cli.add_subcommand(
      "check", "validate a job file and print the resolved job (all defaults filled)");
  check->add_option("job", job, "job file (TOML)")->required();
  auto* keys = cli.add_subcommand(
      "keys", "print the reference of every job key, as Markdown (docs/job-keys.md is its output)");

  try {
    cli.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = cli.exit(e);
    return code == 0 ? 0 : 2;
  }
  // One-line messages; HDF5's error stacks go to a log file. (After MPI_Init for the MPI
  // commands, so that parallel HDF5 closes itself when MPI finalises.)
  if (*seed || *exp) phistar::io::redirect_hdf5_errors();
  try {
    if (*seed) return phistar::app::seed_command(job, output, sample);
    if (*exp) return phistar::app::export_command(state, format, export_out);
  } catch (const std::bad_alloc&) {
    std::fprintf(stderr, "error: out of memory (a smaller system.n, or a machine with more)\n");
    return 1;
  }
  if (*run || *stats) {
    phistar::decomposition::MpiSession mpi(&argc, &argv);
    phistar::io::redirect_hdf5_errors();
    try {
      return *run ? phistar::app::run_command(
                        {job, outdir, only_sample, samples, ranks_per_sample, resume, overwrite})
                  : phistar::app::stats_command(state, stats_json);
    } catch (const std::bad_alloc&) {
      std::fprintf(stderr, "error (rank %d): out of memory\n",
                   phistar::decomposition::Communicator::world().rank());
      phistar::decomposition::Communicator::world().abort(1);
    } catch (const std::exception& e) {
      // Past the point where ranks agree on errors: one rank's failure would leave the others
      // waiting.
      std::fprintf(stderr, "error (rank %d): %s\n",
                   phistar::decomposition::Communicator::world().rank(), e.what());
      phistar::decomposition::Communicator::world().abort(1);
    }
  }
  if (*keys) {
    std::fputs(phistar::io::job_keys_markdown().c_str(), stdout);
    return 0;
  }
  return phistar::app::check_command(job);
}
