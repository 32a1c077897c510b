#include "colloco/util/file_io.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <csignal>
#include <cstring>
#include <filesystem>

namespace colloco {

std::string readWholeFile(const std::string& path, std::string& content) {
  content.clear();
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return std::strerror(errno);
  struct stat st {};
  if (::fstat(fd, &st) == 0 && S_ISDIR(st.st_mode)) {
    ::close(fd);
    return "is a directory, not a file";
  }
  char buffer[1 << 16];
  for (;;) {
    const ssize_t got = ::read(fd, buffer, sizeof(buffer));
    if (got == 0) break;
    if (got < 0) {
      if (errno == EINTR) continue;
      const std::string why = std::strerror(errno);
      ::close(fd);
      return why;
    }
    content.append(buffer, static_cast<size_t>(got));
  }
  ::close(fd);
  return "";
}

std::size_t firstInvalidUtf8(const std::string& s) {
  const auto* b = reinterpret_cast<const unsigned char*>(s.data());
  const size_t n = s.size();
  size_t i = 0;
  while (i < n) {
    const unsigned c = b[i];
    if (c < 0x80) {
      ++i;
      continue;
    }
    size_t len;
    unsigned cp;
    if (c >= 0xc2 && c <= 0xdf) {
      len = 2;
      cp = c & 0x1f;
    } else if (c >= 0xe0 && c <= 0xef) {
      len = 3;
      cp = c & 0x0f;
    } else if (c >= 0xf0 && c <= 0xf4) {
      len = 4;
      cp = c & 0x07;
    } else {
      return i;
    }
    if (i + len > n) return i;
    for (size_t k = 1; k < len; ++k) {
      if ((b[i + k] & 0xc0) != 0x80) return i;
      cp = (cp << 6) | (b[i + k] & 0x3f);
    }
    if ((len == 3 && cp < 0x800) || (len == 4 && cp < 0x10000) || cp > 0x10ffff ||
        (cp >= 0xd800 && cp <= 0xdfff))
      return i;
    i += len;
  }
  return std::string::npos;
}

int lineAt(const std::string& text, std::size_t offset) {
  int line = 1;
  for (size_t i = 0; i < offset && i < text.size(); ++i) line += text[i] == '\n';
  return line;
}

namespace {

[[noreturn]] void writeFailed(const std::string& path, const std::string& tmp, int error) {
  ::unlink(tmp.c_str());
  unregisterTemporaryFile(tmp);
  throw OutputError(path + ": cannot write the file: " + std::strerror(error));
}

// Slots for the names of temporary files, readable from a signal handler: state 0 free,
// 1 being written, 2 holds a name.
constexpr int kSlots = 64;
constexpr size_t kNameBytes = 4096;
std::atomic<int> slotState[kSlots];
char slotName[kSlots][kNameBytes];

extern "C" void removeTemporariesAndReraise(int sig) {
  for (int i = 0; i < kSlots; ++i) {
    if (slotState[i].load() == 2) ::unlink(slotName[i]);
  }
  std::signal(sig, SIG_DFL);
  std::raise(sig);
}

}  // namespace

void registerTemporaryFile(const std::string& path) {
  if (path.size() + 1 > kNameBytes) return;
  for (int i = 0; i < kSlots; ++i) {
    int expected = 0;
    if (slotState[i].compare_exchange_strong(expected, 1)) {
      std::memcpy(slotName[i], path.c_str(), path.size() + 1);
      slotState[i].store(2);
      return;
    }
  }
}

void unregisterTemporaryFile(const std::string& path) {
  for (int i = 0; i < kSlots; ++i) {
    if (slotState[i].load() == 2 && path == slotName[i]) {
      int expected = 2;
      if (slotState[i].compare_exchange_strong(expected, 1)) {
        slotName[i][0] = '\0';
        slotState[i].store(0);
        return;
      }
    }
  }
}

void installRemovalOnSignal() {
  struct sigaction action {};
  action.sa_handler = removeTemporariesAndReraise;
  sigemptyset(&action.sa_mask);
  action.sa_flags = SA_RESETHAND;
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
}

void createDirectories(const std::string& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw OutputError(dir + ": cannot create the directory: " + ec.message());
}

void moveIntoPlace(const std::string& tmp, const std::string& path) {
  if (::rename(tmp.c_str(), path.c_str()) != 0) writeFailed(path, tmp, errno);
  unregisterTemporaryFile(tmp);
}

void writeFileAtomically(const std::string& path, const std::string& content) {
  static std::atomic<unsigned> counter{0};
  const std::string tmp =
      path + ".tmp." + std::to_string(::getpid()) + "." + std::to_string(counter++);
  registerTemporaryFile(tmp);
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) {
    const int error = errno;
    unregisterTemporaryFile(tmp);
    throw OutputError(path + ": cannot write the file: " + std::strerror(error));
  }
  size_t done = 0;
  while (done < content.size()) {
    const ssize_t wrote = ::write(fd, content.data() + done, content.size() - done);
    if (wrote < 0) {
      if (errno == EINTR) continue;
      const int error = errno;
      ::close(fd);
      writeFailed(path, tmp, error);
    }
    if (wrote == 0) {
      ::close(fd);
      writeFailed(path, tmp, ENOSPC);
    }
    done += static_cast<size_t>(wrote);
  }
  // the data must be on the disk before the name is: a crash after the rename then finds the
  // whole file (a full disk can also surface only here, on delayed allocation)
  if (::fsync(fd) != 0 && errno != EINVAL && errno != EROFS) {
    const int error = errno;
    ::close(fd);
    writeFailed(path, tmp, error);
  }
  if (::close(fd) != 0) writeFailed(path, tmp, errno);
  moveIntoPlace(tmp, path);
}

}  // namespace colloco
