// SPDX-License-Identifier: MIT
#include "export_command.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <sstream>

#include "exit_status.hpp"
#include "h5md_file.hpp"
#include "provenance.hpp"
#include "text_file.hpp"

namespace phistar::app {

namespace {
constexpr int kBadInput = code(ExitStatus::bad_input);

std::string g17(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

std::string extended_xyz(const io::StateFile& f) {
  const auto& s = f.state;
  const auto& L = f.edges;
  std::ostringstream o;
  o << s.size() << "\n";
  o << "Lattice=\"" << g17(L[0]) << " 0 0 0 " << g17(L[1]) << " 0 0 0 " << g17(L[2]) << "\" "
    << "Properties=species:I:1:pos:R:3:radius:R:1:id:I:1:velo:R:3 pbc=\"T T T\" "
    << "phistar_revision=" << io::this_build().revision
    << " state_revision=" << f.provenance.revision;
  for (const auto& [name, value] : f.observables) o << " " << name << "=" << g17(value);
  o << "\n";
  for (std::size_t i = 0; i < s.size(); ++i) {
    o << s.species[i];
    for (double x : s.position[i]) o << " " << g17(x);
    o << " " << g17(0.5 * s.diameter[i]) << " " << s.id[i];
    for (double v : s.velocity[i]) o << " " << g17(v);
    o << "\n";
  }
  return o.str();
}

std::string lammps_data(const io::StateFile& f, const std::string& source) {
  const auto& s = f.state;
  const auto& L = f.edges;
  int types = 0;
  for (int sp : s.species) types = std::max(types, sp + 1);
  const double d_min = s.size() ? *std::min_element(s.diameter.begin(), s.diameter.end()) : 1.0;
  // masses ∝ d³ with the smallest grain's mass 1: density = m / (π d³ / 6) = 6 / (π d_min³) for
  // every grain
  const double density = 6.0 / (std::numbers::pi * d_min * d_min * d_min);
  std::ostringstream o;
  o << "LAMMPS data file from phistar " << io::describe(io::this_build()) << " (" << source
    << ", written by " << io::describe(f.provenance) << "), atom_style sphere\n\n"
    << s.size() << " atoms\n"
    << types << " atom types\n\n"
    << "0 " << g17(L[0]) << " xlo xhi\n0 " << g17(L[1]) << " ylo yhi\n0 " << g17(L[2])
    << " zlo zhi\n\n"
    << "Atoms # sphere\n\n";
  for (std::size_t i = 0; i < s.size(); ++i) {
    o << s.id[i] + 1 << " " << s.species[i] + 1 << " " << g17(s.diameter[i]) << " " << g17(density);
    for (double x : s.position[i]) o << " " << g17(x);
    o << "\n";
  }
  o << "\nVelocities\n\n";
  for (std::size_t i = 0; i < s.size(); ++i) {
    o << s.id[i] + 1;
    for (double v : s.velocity[i]) o << " " << g17(v);
    o << " 0 0 0\n";  // angular velocity: frictionless grains do not spin
  }
  return o.str();
}
}  // namespace

int export_command(const std::string& state_path, const std::string& format,
                   const std::string& output) {
  io::StateFile f;
  try {
    if (format != "xyz" && format != "lammps-data")
      throw std::runtime_error("--format " + format +
                               ": allowed: xyz (extended XYZ), lammps-data (atom_style sphere)");
    io::check_writable(output);
    f = io::read_state_file(state_path);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return kBadInput;
  }
  for (int a = 0; a < 3; ++a)
    if (!(f.edges[a] > 0.0)) f.edges[a] = f.state.box;
  const std::string text = format == "xyz" ? extended_xyz(f) : lammps_data(f, state_path);
  try {
    io::write_text_atomically(output, text);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
  std::printf("phistar export: %s (%zu grains) -> %s (%s)\n", state_path.c_str(), f.state.size(),
              output.c_str(), format.c_str());
  return 0;
}

}  // namespace phistar::app
