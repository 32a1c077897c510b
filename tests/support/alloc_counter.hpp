// Counts heap allocations made by the current thread while a guard is alive (tests only).
#pragma once

#include <cstddef>

namespace colloco::test {

/// Number of operator new calls since the process started (all threads).
std::size_t allocationCount();

/// Usage: { AllocationGuard g; algorithm(...); EXPECT_EQ(g.count(), 0u); }
class AllocationGuard {
 public:
  AllocationGuard() : start_(allocationCount()) {}
  std::size_t count() const { return allocationCount() - start_; }

 private:
  std::size_t start_;
};

}  // namespace colloco::test
