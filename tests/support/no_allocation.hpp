/// @file no_allocation.hpp
/// Proof that a control-cycle call allocates nothing: counts global operator new *and* every heap allocation Eigen
/// attempts (EIGEN_RUNTIME_NO_MALLOC, recorded instead of aborting, so Release builds check it too).
///
/// Include this header FIRST in a test file, before any kickdyn or Eigen header, and keep such tests in their own
/// executable (the eigen_assert below must be the same in every file of one program). Then:
/// @code
///   kickdyn::test::NoAllocationScope scope;
///   hotCall();
///   REQUIRE(scope.violations() == 0);
/// @endcode
#pragma once

#define EIGEN_RUNTIME_NO_MALLOC

#include <cstddef>

namespace kickdyn::test {
void recordEigenAssertion() noexcept;
std::size_t eigenAssertionCount() noexcept;
}  // namespace kickdyn::test

#ifndef eigen_assert
#define eigen_assert(x)                        \
  do {                                         \
    if (!static_cast<bool>(x)) {               \
      ::kickdyn::test::recordEigenAssertion(); \
    }                                          \
  } while (false)
#endif

#include "kickdyn/config.hpp"
#include "support/allocation_counter.hpp"

namespace kickdyn::test {

/// While alive, Eigen may not allocate; violations() counts operator new calls plus Eigen's refused mallocs (and any
/// other Eigen assertion, which is a bug in the hot path as well).
class NoAllocationScope {
 public:
  NoAllocationScope() noexcept : newCount_(globalAllocationCount()), eigenCount_(eigenAssertionCount()) {
    Eigen::internal::set_is_malloc_allowed(false);
  }
  ~NoAllocationScope() { Eigen::internal::set_is_malloc_allowed(true); }
  NoAllocationScope(const NoAllocationScope&) = delete;
  NoAllocationScope& operator=(const NoAllocationScope&) = delete;

  std::size_t violations() const noexcept {
    return (globalAllocationCount() - newCount_) + (eigenAssertionCount() - eigenCount_);
  }

 private:
  std::size_t newCount_;
  std::size_t eigenCount_;
};

}  // namespace kickdyn::test
