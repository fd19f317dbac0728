/// @file no_allocation.hpp
/// Proof that a control-cycle call allocates nothing: counts global operator new *and* every heap allocation Eigen
/// attempts (EIGEN_RUNTIME_NO_MALLOC, recorded instead of aborting, so Release builds check it too).
///
/// Include this header FIRST in a test file, before any kickdyn or Eigen header (in a unity-built test program: in
/// the first file of the program, tests/CMakeLists.txt). Outside a NoAllocationScope a failed Eigen assertion still
/// prints and aborts, as Eigen's own does, so ordinary tests may share the program; inside one it is recorded. Then:
/// @code
///   kickdyn::test::NoAllocationScope scope;
///   hotCall();
///   REQUIRE(scope.violations() == 0);
/// @endcode
#pragma once

#ifdef EIGEN_CORE_H
#error "support/no_allocation.hpp must be included before Eigen (first in the file, or in the unity program's first file)"
#endif
#define EIGEN_RUNTIME_NO_MALLOC

#include <cstddef>

namespace kickdyn::test {
/// Inside a NoAllocationScope: counts the failure. Outside: prints it and aborts.
void failEigenAssertion(const char* expression, const char* file, int line) noexcept;
std::size_t eigenAssertionCount() noexcept;
void enterNoAllocationScope() noexcept;
void leaveNoAllocationScope() noexcept;
}  // namespace kickdyn::test

#ifndef eigen_assert
#define eigen_assert(x)                                                   \
  do {                                                                    \
    if (!static_cast<bool>(x)) {                                          \
      ::kickdyn::test::failEigenAssertion(#x, __FILE__, __LINE__);        \
    }                                                                     \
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
    enterNoAllocationScope();
    Eigen::internal::set_is_malloc_allowed(false);
  }
  ~NoAllocationScope() {
    Eigen::internal::set_is_malloc_allowed(true);
    leaveNoAllocationScope();
  }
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
