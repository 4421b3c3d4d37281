// SPDX-License-Identifier: MIT
#include "disk_reservation.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>

namespace phistar::io {

std::string reserve_file_space(const std::string& path, std::uint64_t offset, std::uint64_t bytes) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_CLOEXEC);
  if (fd < 0)
    return std::string("cannot open it to reserve its disk space (") + std::strerror(errno) + ")";
  int rc;
  do {
    rc =
        ::fallocate(fd, FALLOC_FL_KEEP_SIZE, static_cast<off_t>(offset), static_cast<off_t>(bytes));
  } while (rc != 0 && errno == EINTR);
  const int error = rc == 0 ? 0 : errno;
  ::close(fd);
  // Only a lack of room refuses the write; a file system that cannot reserve (EOPNOTSUPP, EINVAL,
  // …) gets no reservation and the write goes ahead unprotected.
  if (error != ENOSPC && error != EDQUOT) return "";
  char mb[32];
  std::snprintf(mb, sizeof mb, "%.1f MB", static_cast<double>(bytes) / 1e6);
  return std::string("no room on the disk for its ") + mb + " (" + std::strerror(error) + ")";
}

void release_file_space(const std::string& path) {
  struct stat st;
  if (::stat(path.c_str(), &st) == 0 && ::truncate(path.c_str(), st.st_size) != 0) {
    // (ignored: the blocks stay reserved until the file is removed)
  }
}

}  // namespace phistar::io
