// SPDX-License-Identifier: MIT
// Write faults on demand, for the reliability suite (LD_PRELOAD=libfailing_writes.so), in the
// files whose full path matches the glob PHISTAR_FAIL_PATH:
//  - PHISTAR_FAIL_RESERVE set: reserving their disk space (fallocate) fails with ENOSPC, as on a
//    disk that filled between the free-space check and the write;
//  - PHISTAR_FAIL_AFTER=B: once B bytes have been written to them, every write fails with ENOSPC
//    (what a file system without fallocate does when it fills during the write);
//  - PHISTAR_RESERVE_LOG=FILE: every reservation of them that goes ahead is logged there, one line
//    "PATH OFFSET LENGTH RC" (so that a test knows one was made).
#include <dlfcn.h>
#include <fcntl.h>
#include <fnmatch.h>
#include <sys/types.h>
#include <sys/uio.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>

namespace {
long long written = 0;

bool targeted(int fd) {
  const char* pattern = std::getenv("PHISTAR_FAIL_PATH");
  if (!pattern || !*pattern) return false;
  char link[64], path[4096];
  std::snprintf(link, sizeof link, "/proc/self/fd/%d", fd);
  const ssize_t n = readlink(link, path, sizeof path - 1);
  if (n <= 0) return false;
  path[n] = '\0';
  return fnmatch(pattern, path, 0) == 0;
}

/// Whether a write of `bytes` to `fd` must fail (it is counted when it may go on).
bool refuse(int fd, size_t bytes) {
  const char* after = std::getenv("PHISTAR_FAIL_AFTER");
  if (!after || !targeted(fd)) return false;
  if (written + static_cast<long long>(bytes) > std::atoll(after)) {
    errno = ENOSPC;
    return true;
  }
  written += static_cast<long long>(bytes);
  return false;
}

/// Appends "path offset length rc" to PHISTAR_RESERVE_LOG (when set) for a targeted fd.
void log_reservation(int fd, long long offset, long long length, int rc) {
  const char* log = std::getenv("PHISTAR_RESERVE_LOG");
  if (!log || !targeted(fd)) return;
  char link[64], path[4096];
  std::snprintf(link, sizeof link, "/proc/self/fd/%d", fd);
  const ssize_t n = readlink(link, path, sizeof path - 1);
  if (n <= 0) return;
  path[n] = '\0';
  if (FILE* out = std::fopen(log, "a")) {
    std::fprintf(out, "%s %lld %lld %d\n", path, offset, length, rc);
    std::fclose(out);
  }
}

size_t total(const iovec* iov, int n) {
  size_t s = 0;
  for (int i = 0; i < n; ++i) s += iov[i].iov_len;
  return s;
}

template <typename F>
F* next(F*, const char* name) {
  return reinterpret_cast<F*>(dlsym(RTLD_NEXT, name));
}
}  // namespace

#define NEXT(name) next(&::name, #name)

extern "C" {
ssize_t write(int fd, const void* buf, size_t count) {
  return refuse(fd, count) ? -1 : NEXT(write)(fd, buf, count);
}
ssize_t pwrite(int fd, const void* buf, size_t count, off_t offset) {
  return refuse(fd, count) ? -1 : NEXT(pwrite)(fd, buf, count, offset);
}
ssize_t pwrite64(int fd, const void* buf, size_t count, off64_t offset) {
  return refuse(fd, count) ? -1 : NEXT(pwrite64)(fd, buf, count, offset);
}
ssize_t writev(int fd, const iovec* iov, int n) {
  return refuse(fd, total(iov, n)) ? -1 : NEXT(writev)(fd, iov, n);
}
ssize_t pwritev(int fd, const iovec* iov, int n, off_t offset) {
  return refuse(fd, total(iov, n)) ? -1 : NEXT(pwritev)(fd, iov, n, offset);
}
ssize_t pwritev64(int fd, const iovec* iov, int n, off64_t offset) {
  return refuse(fd, total(iov, n)) ? -1 : NEXT(pwritev64)(fd, iov, n, offset);
}
int fallocate(int fd, int mode, off_t offset, off_t len) {
  if (std::getenv("PHISTAR_FAIL_RESERVE") && targeted(fd)) return errno = ENOSPC, -1;
  const int rc = NEXT(fallocate)(fd, mode, offset, len);
  log_reservation(fd, offset, len, rc);
  return rc;
}
int fallocate64(int fd, int mode, off64_t offset, off64_t len) {
  if (std::getenv("PHISTAR_FAIL_RESERVE") && targeted(fd)) return errno = ENOSPC, -1;
  const int rc = NEXT(fallocate64)(fd, mode, offset, len);
  log_reservation(fd, offset, len, rc);
  return rc;
}
}
