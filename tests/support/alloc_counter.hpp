#pragma once
// Counts heap allocations made by the current thread, to prove that a real-time step allocates
// nothing (STYLE.md: "prove the hot path allocates nothing"). Linking dartcatch_test_support
// replaces the global operator new/delete with counting versions.

#include <cstddef>

namespace dartcatch::test {

/// Number of operator-new calls on this thread since the program started.
std::size_t allocation_count();
/// … on all threads (an engine's own threads: subtract the calling thread's).
std::size_t process_allocation_count();

/// Counts the allocations made while it is alive: `AllocationScope s; step(); s.count() == 0`.
class AllocationScope {
 public:
  AllocationScope() : start_(allocation_count()) {}
  [[nodiscard]] std::size_t count() const { return allocation_count() - start_; }

 private:
  std::size_t start_;
};

}  // namespace dartcatch::test
