// SPDX-License-Identifier: MIT
#include "state_output.hpp"

#include <cstring>

#include "gid_blocks.hpp"

namespace phistar::app {

std::int64_t rows_checksum(const std::vector<engine::dem::GrainRecord>& rows) {
  std::int64_t sum = 0;
  for (const auto& g : rows) {
    std::uint64_t h = 1469598103934665603ull;  // FNV-1a over the record's bytes (its padding is zeroed)
    const auto* b = reinterpret_cast<const unsigned char*>(&g);
    for (std::size_t k = 0; k < sizeof g; ++k) h = (h ^ b[k]) * 1099511628211ull;
    sum += static_cast<std::int64_t>((h ^ (h >> 32)) & 0xffffffffu);
  }
  return sum;
}

std::int64_t write_dem_state(const std::string& path, const decomposition::Communicator& comm,
                             const engine::dem::DemSystem& dem, io::StateFile f, const StateOutput& extra) {
  const std::uint64_t total = dem.grains();
  const auto rows = decomposition::grains_by_gid_block(comm, dem.particles(), total);
  const auto block = decomposition::GidBlock::of(comm, total);
  const auto& L = dem.cell().length;
  auto& st = f.state;
  st = {};
  st.box = L[0];
  f.edges = L;
  for (const auto& g : rows) {
    st.position.push_back({g.s[0] * L[0], g.s[1] * L[1], g.s[2] * L[2]});
    st.velocity.push_back(g.u);
    st.diameter.push_back(2.0 * g.radius);
    st.species.push_back(g.species);
    st.id.push_back(g.gid);
  }
  if (extra.restart_data) {
    auto& s = f.grain_vectors["reduced_position"];
    auto& force = f.grain_vectors["force"];
    auto& mass = f.grain_values["mass"];
    for (const auto& g : rows) s.push_back(g.s), force.push_back(g.force), mass.push_back(g.mass);
  }
  for (const auto& [name, values] : extra.grain_values)
    f.grain_values[name] = decomposition::values_by_gid_block(comm, dem.particles(), values, total);
  io::FileSlice slice;
  const auto contacts = decomposition::contacts_by_gid_block(comm, extra.contacts, total, slice.first_contact,
                                                             slice.total_contacts);
  f.contact_pairs.clear(), f.contact_force.clear();
  for (const auto& c : contacts) f.contact_pairs.push_back({c.a, c.b}), f.contact_force.push_back(c.force);
  slice.mpi_comm = comm.native();
  slice.first = comm.rank() == 0;
  slice.first_row = block.first;
  slice.total_rows = total;
  const std::int64_t checksum = comm.sum(rows_checksum(rows));
  if (extra.restart_data) f.checkpoint_integers["checksum"] = {checksum};
  io::write_state_file(path, f, &slice);
  return checksum;
}

}  // namespace phistar::app
