// SPDX-License-Identifier: MIT
// The template of gid_blocks.hpp (included by it).
#pragma once

#include <algorithm>
#include <cstring>
#include <stdexcept>
#include <string>
#include <type_traits>

namespace phistar::decomposition {

template <typename T, typename Gid, typename Less>
std::vector<T> to_gid_blocks(const Communicator& comm, const std::vector<T>& items,
                             std::uint64_t total, Gid gid, Less less) {
  static_assert(std::is_trivially_copyable_v<T>, "records travel as bytes");
  const int ranks = comm.size();
  std::vector<std::vector<const T*>> to(static_cast<std::size_t>(ranks));
  for (const T& item : items) {
    const std::int64_t g = gid(item);
    if (g < 0 || static_cast<std::uint64_t>(g) >= total)
      throw std::out_of_range("gid " + std::to_string(g) + " outside 0 … " + std::to_string(total) +
                              " − 1");
    to[static_cast<std::size_t>(GidBlock::owner(g, total, ranks))].push_back(&item);
  }
  std::vector<std::byte> send(items.size() * sizeof(T));
  std::vector<std::size_t> offset(static_cast<std::size_t>(ranks) + 1, 0), recv_offset;
  std::size_t at = 0;
  for (int r = 0; r < ranks; ++r) {
    for (const T* item : to[static_cast<std::size_t>(r)])
      std::memcpy(send.data() + sizeof(T) * at++, item, sizeof(T));
    offset[static_cast<std::size_t>(r) + 1] = at * sizeof(T);
  }
  const std::vector<std::byte> got = comm.exchange(send, offset, recv_offset);
  std::vector<T> out(got.size() / sizeof(T));
  if (!out.empty()) std::memcpy(out.data(), got.data(), got.size());
  std::sort(out.begin(), out.end(), less);
  return out;
}

}  // namespace phistar::decomposition
