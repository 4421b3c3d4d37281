// SPDX-License-Identifier: MIT
#include "gather.hpp"

#include <algorithm>
#include <cstring>

namespace phistar::decomposition {

namespace {
template <typename T>
std::vector<std::byte> as_bytes(const std::vector<T>& v) {
  std::vector<std::byte> out(v.size() * sizeof(T));
  if (!v.empty()) std::memcpy(out.data(), v.data(), out.size());
  return out;
}
template <typename T>
std::vector<T> from_bytes(const std::vector<std::byte>& b) {
  std::vector<T> out(b.size() / sizeof(T));
  if (!out.empty()) std::memcpy(out.data(), b.data(), b.size());
  return out;
}
}  // namespace

engine::HardSphereState gather_state(const Communicator& comm, const engine::dem::DemSystem& dem) {
  const auto& p = dem.particles();
  std::vector<engine::dem::GrainRecord> mine(p.owned);
  for (std::size_t i = 0; i < p.owned; ++i) mine[i] = p.record(i);
  auto all = from_bytes<engine::dem::GrainRecord>(comm.gather(as_bytes(mine)));
  std::sort(all.begin(), all.end(), [](const auto& a, const auto& b) { return a.gid < b.gid; });
  return engine::dem::state_of(all, dem.cell().length);
}

}  // namespace phistar::decomposition
