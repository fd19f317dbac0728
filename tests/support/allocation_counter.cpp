#include "allocation_counter.hpp"

#include <atomic>
#include <cstdlib>
#include <new>

namespace {
std::atomic<std::size_t> allocationCount{0};

void* countedAllocate(std::size_t size) {
  allocationCount.fetch_add(1, std::memory_order_relaxed);
  if (void* memory = std::malloc(size == 0 ? 1 : size)) {
    return memory;
  }
  throw std::bad_alloc();
}
}  // namespace

std::size_t kickdyn::test::globalAllocationCount() noexcept {
  return allocationCount.load(std::memory_order_relaxed);
}

void* operator new(std::size_t size) { return countedAllocate(size); }
void* operator new[](std::size_t size) { return countedAllocate(size); }
void operator delete(void* memory) noexcept { std::free(memory); }
void operator delete[](void* memory) noexcept { std::free(memory); }
void operator delete(void* memory, std::size_t) noexcept { std::free(memory); }
void operator delete[](void* memory, std::size_t) noexcept { std::free(memory); }

namespace {
std::atomic<std::size_t> eigenAssertions{0};
}

namespace kickdyn::test {
void recordEigenAssertion() noexcept { eigenAssertions.fetch_add(1, std::memory_order_relaxed); }
std::size_t eigenAssertionCount() noexcept { return eigenAssertions.load(std::memory_order_relaxed); }
}  // namespace kickdyn::test
