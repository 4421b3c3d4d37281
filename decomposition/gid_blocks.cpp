// SPDX-License-Identifier: MIT
#include "gid_blocks.hpp"

namespace phistar::decomposition {

GidBlock GidBlock::of(const Communicator& comm, std::uint64_t total) {
  return of_rank(comm.rank(), comm.size(), total);
}

GidBlock GidBlock::of_rank(int rank, int ranks, std::uint64_t total) {
  const auto r = static_cast<std::uint64_t>(rank), p = static_cast<std::uint64_t>(ranks);
  GidBlock b;
  b.total = total;
  b.first = total * r / p;
  b.count = total * (r + 1) / p - b.first;
  return b;
}

int GidBlock::owner(std::int64_t gid, std::uint64_t total, int ranks) {
  // the r with total·r/P ≤ gid < total·(r+1)/P
  const auto p = static_cast<std::uint64_t>(ranks), g = static_cast<std::uint64_t>(gid);
  std::uint64_t r = (g * p + p - 1) / total;  // first guess, then settle exactly
  if (r >= p) r = p - 1;
  while (r > 0 && total * r / p > g) --r;
  while (r + 1 < p && total * (r + 1) / p <= g) ++r;
  return static_cast<int>(r);
}

std::vector<engine::dem::GrainRecord> grains_by_gid_block(const Communicator& comm,
                                                          const engine::dem::DemParticles& p,
                                                          std::uint64_t total) {
  std::vector<engine::dem::GrainRecord> mine(p.owned);
  for (std::size_t i = 0; i < p.owned; ++i) mine[i] = p.record(i);
  auto out = to_gid_blocks(
      comm, mine, total, [](const auto& g) { return g.gid; },
      [](const auto& a, const auto& b) { return a.gid < b.gid; });
  const GidBlock block = GidBlock::of(comm, total);
  bool whole = out.size() == block.count;
  for (std::size_t k = 0; whole && k < out.size(); ++k)
    whole = out[k].gid == static_cast<std::int64_t>(block.first + k);
  if (!whole) throw std::runtime_error("the grains' gids are not 0 … N − 1, each once");
  return out;
}

std::vector<double> values_by_gid_block(const Communicator& comm,
                                        const engine::dem::DemParticles& p,
                                        const std::vector<double>& values, std::uint64_t total) {
  struct Value {
    std::int64_t gid;
    double value;
  };
  std::vector<Value> mine(p.owned);
  for (std::size_t i = 0; i < p.owned; ++i) mine[i] = {p.gid[i], values.at(i)};
  const auto sorted = to_gid_blocks(
      comm, mine, total, [](const Value& v) { return v.gid; },
      [](const Value& a, const Value& b) { return a.gid < b.gid; });
  std::vector<double> out(sorted.size());
  for (std::size_t k = 0; k < sorted.size(); ++k) out[k] = sorted[k].value;
  return out;
}

std::vector<engine::dem::ContactRecord> contacts_by_gid_block(
    const Communicator& comm, const std::vector<engine::dem::ContactRecord>& contacts,
    std::uint64_t grains, std::uint64_t& first, std::uint64_t& all) {
  auto out = to_gid_blocks(
      comm, contacts, grains, [](const auto& c) { return c.a; },
      [](const auto& x, const auto& y) { return x.a != y.a ? x.a < y.a : x.b < y.b; });
  const std::vector<double> counts = comm.allgather({static_cast<double>(out.size())});
  first = 0, all = 0;
  for (int r = 0; r < comm.size(); ++r) {
    const auto c = static_cast<std::uint64_t>(counts[static_cast<std::size_t>(r)]);
    if (r < comm.rank()) first += c;
    all += c;
  }
  return out;
}

}  // namespace phistar::decomposition
