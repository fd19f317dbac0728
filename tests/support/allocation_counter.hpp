/// @file allocation_counter.hpp
/// Counts every global operator new in the test process, to prove that a control-cycle call allocates nothing.
///
/// Usage: `AllocationCounter counter; hotCall(); REQUIRE(counter.allocations() == 0);`
/// The replacement operators live in allocation_counter.cpp, linked into every test executable.
#pragma once

#include <cstddef>

namespace kickdyn::test {

/// Number of global operator new calls since the program started (all threads).
std::size_t globalAllocationCount() noexcept;

/// Allocations since construction.
class AllocationCounter {
 public:
  AllocationCounter() noexcept : start_(globalAllocationCount()) {}
  std::size_t allocations() const noexcept { return globalAllocationCount() - start_; }

 private:
  std::size_t start_;
};

}  // namespace kickdyn::test
