// SPDX-License-Identifier: MIT
#include "partition_setup.hpp"

#include <cstdint>
#include <cstdio>
#include <span>
#include <stdexcept>
#include <vector>

#include "metis_partition.hpp"

namespace phistar::decomposition {

std::shared_ptr<const Partition> make_partition(const std::string& kind, const Communicator& comm,
                                                const Vec3& lengths, double halo,
                                                const engine::HardSphereState& mine,
                                                double min_diameter) {
  if (kind == "grid") return std::make_shared<RankGrid>(RankGrid::dims_for(comm.size(), lengths));
  const auto blocks = block_grid(lengths, halo);
  std::vector<std::int64_t> work = block_work(mine, blocks, min_diameter);
  comm.sum(std::span<std::int64_t>(work));
  std::vector<std::int32_t> owners(work.size(), 0);
  std::int32_t failed = 0;
  if (comm.rank() == 0) {
    try {
      const auto part = metis_partition(blocks, work, comm.size());
      std::copy(part.owners().begin(), part.owners().end(), owners.begin());
    } catch (const std::exception& e) {
      std::fprintf(stderr, "error: %s\n", e.what());
      failed = 1;
    }
  }
  comm.broadcast(std::span<std::int32_t>(&failed, 1));
  if (failed) throw std::runtime_error("no METIS partition");
  comm.broadcast(owners);
  return std::make_shared<BlockPartition>(blocks, std::vector<int>(owners.begin(), owners.end()),
                                          comm.size());
}

}  // namespace phistar::decomposition
