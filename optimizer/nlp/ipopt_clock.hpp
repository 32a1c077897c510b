// A cheap CPU clock for Ipopt 3.11. Internal to optimizer/nlp.
//
// Ipopt 3.11 times every task of every iteration (its TimedTask objects), reading the process's
// user and system CPU time with getrusage(RUSAGE_SELF) at each start and end: about 3300 system
// calls in the 10-point kick's 29 iterations. On a virtual machine a call costs 1.4–1.7 µs, a
// quarter of that solve's time. Ipopt 3.12 added the option timing_statistics (off by default)
// for this; 3.11 has no switch.
//
// This module defines getrusage for the program (the dynamic linker binds Ipopt's calls to the
// executable's definition before libc's). Outside an IpoptCheapClockScope, and for any `who`
// other than RUSAGE_SELF, it makes the real system call, exactly as glibc's wrapper does. Inside
// a scope on the calling thread, RUSAGE_SELF returns the usage read when the scope began, with
// the user time advanced by the wall time elapsed since (clock_gettime(CLOCK_MONOTONIC), a
// vDSO read of some 30 ns). The solve is single-threaded, so that clock never runs slower than
// the CPU time it stands for.
//
// Use a scope only when nothing reports Ipopt's CPU times: no timing statistics, no output
// (print_level 0, no output_file) and no max_cpu_time (solveWithIpopt decides this).
#pragma once

namespace colloco::detail {

/// While alive, getrusage(RUSAGE_SELF) on this thread reads the cheap clock described above.
/// Scopes nest.
class IpoptCheapClockScope {
 public:
  IpoptCheapClockScope();
  ~IpoptCheapClockScope();
  IpoptCheapClockScope(const IpoptCheapClockScope&) = delete;
  IpoptCheapClockScope& operator=(const IpoptCheapClockScope&) = delete;
  /// getrusage calls served by the cheap clock on this thread since the program started.
  static long cheapReads();
};

}  // namespace colloco::detail
