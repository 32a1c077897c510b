// getrusage for Ipopt 3.11's task timers (see ipopt_clock.hpp).
#include "ipopt_clock.hpp"

#include <sys/resource.h>
#include <sys/syscall.h>
#include <time.h>
#include <unistd.h>

namespace colloco::detail {
namespace {

struct CheapClock {
  int depth = 0;
  rusage start{};        // the real usage when the outermost scope began
  timespec startWall{};  // CLOCK_MONOTONIC then
  long reads = 0;
};

thread_local CheapClock clockState;

int realGetrusage(int who, rusage* usage) {
  return static_cast<int>(syscall(SYS_getrusage, who, usage));
}

}  // namespace

IpoptCheapClockScope::IpoptCheapClockScope() {
  if (clockState.depth++ == 0) {
    realGetrusage(RUSAGE_SELF, &clockState.start);
    clock_gettime(CLOCK_MONOTONIC, &clockState.startWall);
  }
}

IpoptCheapClockScope::~IpoptCheapClockScope() {
  --clockState.depth;
}

long IpoptCheapClockScope::cheapReads() {
  return clockState.reads;
}

}  // namespace colloco::detail

// Binds before libc's getrusage (see ipopt_clock.hpp); the same as glibc's wrapper outside a
// scope.
extern "C" int getrusage(int who, struct rusage* usage) noexcept {
  using colloco::detail::clockState;
  if (clockState.depth == 0 || who != RUSAGE_SELF || usage == nullptr)
    return colloco::detail::realGetrusage(who, usage);
  ++clockState.reads;
  timespec now{};
  clock_gettime(CLOCK_MONOTONIC, &now);
  long long ns = (now.tv_sec - clockState.startWall.tv_sec) * 1000000000LL +
                 (now.tv_nsec - clockState.startWall.tv_nsec);
  if (ns < 0) ns = 0;
  *usage = clockState.start;
  long long us = clockState.start.ru_utime.tv_usec + ns / 1000;
  usage->ru_utime.tv_sec += static_cast<time_t>(us / 1000000);
  usage->ru_utime.tv_usec = static_cast<decltype(usage->ru_utime.tv_usec)>(us % 1000000);
  return 0;
}
