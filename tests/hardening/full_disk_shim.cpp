// LD_PRELOAD library for the tests: a disk that fills up. Writes to files whose path starts
// with $COLLOCO_FULL_DISK_DIR succeed until $COLLOCO_FULL_DISK_BYTES bytes (in this process)
// have gone to such files; the write that crosses the limit is short, later ones fail with
// ENOSPC, as on a full file system. Other files are untouched. Only write() and writev() calls
// that go through the dynamic linker are seen (libstdc++ and colloco's own writes are; glibc's
// internal stdio writes are not).
#ifndef _GNU_SOURCE
#define _GNU_SOURCE
#endif
#include <dlfcn.h>
#include <sys/uio.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>

namespace {

std::atomic<long long> used{0};

// Bytes the call may write to fd (count if the file is not on the "disk").
size_t allowance(int fd, size_t count) {
  const char* dir = std::getenv("COLLOCO_FULL_DISK_DIR");
  const char* bytes = std::getenv("COLLOCO_FULL_DISK_BYTES");
  if (!dir || !bytes || fd < 0) return count;
  char link[64], path[4096];
  std::snprintf(link, sizeof(link), "/proc/self/fd/%d", fd);
  const ssize_t n = ::readlink(link, path, sizeof(path) - 1);
  if (n <= 0) return count;
  path[n] = '\0';
  if (std::strncmp(path, dir, std::strlen(dir)) != 0) return count;
  const long long limit = std::atoll(bytes);
  const long long before = used.fetch_add(static_cast<long long>(count));
  if (before >= limit) return 0;
  const long long left = limit - before;
  return static_cast<size_t>(left < static_cast<long long>(count) ? left : count);
}

}  // namespace

extern "C" ssize_t write(int fd, const void* buf, size_t count) {
  using Fn = ssize_t (*)(int, const void*, size_t);
  static const Fn real = reinterpret_cast<Fn>(dlsym(RTLD_NEXT, "write"));
  const size_t allowed = allowance(fd, count);
  if (allowed == 0 && count > 0) {
    errno = ENOSPC;
    return -1;
  }
  return real(fd, buf, allowed);
}

extern "C" ssize_t writev(int fd, const struct iovec* iov, int iovcnt) {
  using Fn = ssize_t (*)(int, const struct iovec*, int);
  static const Fn real = reinterpret_cast<Fn>(dlsym(RTLD_NEXT, "writev"));
  size_t total = 0;
  for (int i = 0; i < iovcnt; ++i) total += iov[i].iov_len;
  const size_t allowed = allowance(fd, total);
  if (allowed == total) return real(fd, iov, iovcnt);
  if (allowed == 0 && total > 0) {
    errno = ENOSPC;
    return -1;
  }
  // a short write: part of the first buffer (fewer bytes than allowed is still a short write)
  using WriteFn = ssize_t (*)(int, const void*, size_t);
  static const WriteFn realWrite = reinterpret_cast<WriteFn>(dlsym(RTLD_NEXT, "write"));
  return realWrite(fd, iov[0].iov_base, allowed < iov[0].iov_len ? allowed : iov[0].iov_len);
}
