// The cheap CPU clock that serves Ipopt 3.11's task timers (optimizer/nlp/ipopt_clock.hpp).
#include <gtest/gtest.h>
#include <sys/resource.h>
#include <time.h>

#include <cmath>

#include "../../optimizer/nlp/ipopt_clock.hpp"
#include "colloco/collocation/transcription.hpp"
#include "colloco/nlp/ipopt_solver.hpp"
#include "test_problems.hpp"

namespace colloco {
namespace {

double userSeconds(const rusage& u) {
  return static_cast<double>(u.ru_utime.tv_sec) + 1e-6 * static_cast<double>(u.ru_utime.tv_usec);
}

double wallSeconds() {
  timespec t{};
  clock_gettime(CLOCK_MONOTONIC, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

// Busy work the optimizer cannot remove, for about `seconds` of wall time.
double spin(double seconds) {
  volatile double acc = 0.0;
  const double end = wallSeconds() + seconds;
  while (wallSeconds() < end)
    for (int i = 0; i < 1000; ++i) acc = acc + std::sqrt(static_cast<double>(i) + acc);
  return acc;
}

TEST(IpoptClock, OutsideAScopeGetrusageIsTheRealOne) {
  const long reads = detail::IpoptCheapClockScope::cheapReads();
  rusage a{}, b{};
  ASSERT_EQ(getrusage(RUSAGE_SELF, &a), 0);
  spin(0.05);
  ASSERT_EQ(getrusage(RUSAGE_SELF, &b), 0);
  const double cpu = userSeconds(b) - userSeconds(a) +
                     (static_cast<double>(b.ru_stime.tv_sec - a.ru_stime.tv_sec) +
                      1e-6 * static_cast<double>(b.ru_stime.tv_usec - a.ru_stime.tv_usec));
  EXPECT_GT(cpu, 0.01);       // 50 ms of spinning; the kernel counts CPU time in ticks of <= 10 ms
  EXPECT_GT(b.ru_maxrss, 0);  // a field the cheap clock would not refresh
  EXPECT_EQ(detail::IpoptCheapClockScope::cheapReads(), reads);
  rusage bad{};
  EXPECT_EQ(getrusage(12345, &bad), -1);  // the system call's own error for a bad `who`
}

TEST(IpoptClock, InsideAScopeUserTimeFollowsTheWallClock) {
  rusage before{};
  ASSERT_EQ(getrusage(RUSAGE_SELF, &before), 0);
  const long reads = detail::IpoptCheapClockScope::cheapReads();
  {
    detail::IpoptCheapClockScope scope;
    rusage a{}, b{}, children{};
    ASSERT_EQ(getrusage(RUSAGE_SELF, &a), 0);
    const double w0 = wallSeconds();
    spin(0.03);
    const double w1 = wallSeconds();
    ASSERT_EQ(getrusage(RUSAGE_SELF, &b), 0);
    EXPECT_EQ(detail::IpoptCheapClockScope::cheapReads(), reads + 2);
    // starts at the real usage and advances by the elapsed wall time (microsecond resolution)
    EXPECT_GE(userSeconds(a), userSeconds(before) - 1e-6);
    EXPECT_NEAR(userSeconds(b) - userSeconds(a), w1 - w0, 2e-4);
    EXPECT_EQ(b.ru_stime.tv_sec, a.ru_stime.tv_sec);
    EXPECT_EQ(b.ru_stime.tv_usec, a.ru_stime.tv_usec);
    EXPECT_LT(b.ru_utime.tv_usec, 1000000);
    // other `who` values still make the system call
    ASSERT_EQ(getrusage(RUSAGE_CHILDREN, &children), 0);
    EXPECT_EQ(detail::IpoptCheapClockScope::cheapReads(), reads + 2);
  }
  rusage after{};
  ASSERT_EQ(getrusage(RUSAGE_SELF, &after), 0);
  EXPECT_EQ(detail::IpoptCheapClockScope::cheapReads(), reads + 2);
}

// Ipopt's own timer calls reach our definition (the dynamic linker binds them to it), unless an
// option reports Ipopt's CPU times; the clock does not change the solve.
TEST(IpoptClock, ServesIpoptsTimersOnlyWhenNothingReportsThem) {
  auto solve = [](const char* option) {
    auto problem = test::brachistochrone(2.0, 1.0, 21);
    CollocationOptions opts;
    opts.hessian = HessianOption::JacobianDifferences;
    if (option == std::string("timing")) opts.solver.set("print_timing_statistics", "yes");
    if (option == std::string("max_cpu_time")) opts.solver.set("max_cpu_time", 1e6);
    const long reads = detail::IpoptCheapClockScope::cheapReads();
    const CollocationResult r = solveCollocation(problem, opts);
    return std::make_pair(r, detail::IpoptCheapClockScope::cheapReads() - reads);
  };
  const auto [cheap, cheapReads] = solve("none");
  const auto [withMaxCpu, maxCpuReads] = solve("max_cpu_time");
  ASSERT_EQ(cheap.report.status, "optimal");
  ASSERT_EQ(withMaxCpu.report.status, "optimal");
  // Ipopt reads its clock four times per timed task, dozens of tasks per iteration
  EXPECT_GT(cheapReads, 20L * cheap.report.iterations);
  EXPECT_EQ(maxCpuReads, 0);
  EXPECT_EQ(cheap.report.iterations, withMaxCpu.report.iterations);
  EXPECT_EQ(cheap.report.objective, withMaxCpu.report.objective);
  EXPECT_EQ(cheap.report.x, withMaxCpu.report.x);
  const auto [timed, timedReads] = solve("timing");
  EXPECT_EQ(timedReads, 0);
  EXPECT_EQ(timed.report.iterations, cheap.report.iterations);
}

}  // namespace
}  // namespace colloco
