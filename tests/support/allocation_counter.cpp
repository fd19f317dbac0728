// Replaces every form of global operator new/delete (plain, array, nothrow, aligned, sized) so that each allocation
// is counted and every pair matches under AddressSanitizer too.
#include "allocation_counter.hpp"

#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <new>

namespace {
std::atomic<std::size_t> allocationCount{0};
std::atomic<std::size_t> eigenAssertions{0};
std::atomic<int> scopeDepth{0};  // open NoAllocationScopes

void* tryAllocate(std::size_t size, std::size_t alignment) noexcept {
  allocationCount.fetch_add(1, std::memory_order_relaxed);
  if (size == 0) {
    size = 1;
  }
  if (alignment <= alignof(std::max_align_t)) {
    return std::malloc(size);
  }
  const std::size_t rounded = (size + alignment - 1) / alignment * alignment;
  return std::aligned_alloc(alignment, rounded);
}

void* allocate(std::size_t size, std::size_t alignment) {
  if (void* memory = tryAllocate(size, alignment)) {
    return memory;
  }
  throw std::bad_alloc();
}
}  // namespace

namespace kickdyn::test {
std::size_t globalAllocationCount() noexcept { return allocationCount.load(std::memory_order_relaxed); }
void failEigenAssertion(const char* expression, const char* file, int line) noexcept {
  if (scopeDepth.load(std::memory_order_relaxed) > 0) {
    eigenAssertions.fetch_add(1, std::memory_order_relaxed);
    return;
  }
  std::fprintf(stderr, "%s:%d: Eigen assertion failed: %s\n", file, line, expression);
  std::abort();
}
void enterNoAllocationScope() noexcept { scopeDepth.fetch_add(1, std::memory_order_relaxed); }
void leaveNoAllocationScope() noexcept { scopeDepth.fetch_sub(1, std::memory_order_relaxed); }
std::size_t eigenAssertionCount() noexcept { return eigenAssertions.load(std::memory_order_relaxed); }
}  // namespace kickdyn::test

void* operator new(std::size_t size) { return allocate(size, 0); }
void* operator new[](std::size_t size) { return allocate(size, 0); }
void* operator new(std::size_t size, const std::nothrow_t&) noexcept { return tryAllocate(size, 0); }
void* operator new[](std::size_t size, const std::nothrow_t&) noexcept { return tryAllocate(size, 0); }
void* operator new(std::size_t size, std::align_val_t alignment) {
  return allocate(size, static_cast<std::size_t>(alignment));
}
void* operator new[](std::size_t size, std::align_val_t alignment) {
  return allocate(size, static_cast<std::size_t>(alignment));
}
void* operator new(std::size_t size, std::align_val_t alignment, const std::nothrow_t&) noexcept {
  return tryAllocate(size, static_cast<std::size_t>(alignment));
}
void* operator new[](std::size_t size, std::align_val_t alignment, const std::nothrow_t&) noexcept {
  return tryAllocate(size, static_cast<std::size_t>(alignment));
}

void operator delete(void* memory) noexcept { std::free(memory); }
void operator delete[](void* memory) noexcept { std::free(memory); }
void operator delete(void* memory, std::size_t) noexcept { std::free(memory); }
void operator delete[](void* memory, std::size_t) noexcept { std::free(memory); }
void operator delete(void* memory, const std::nothrow_t&) noexcept { std::free(memory); }
void operator delete[](void* memory, const std::nothrow_t&) noexcept { std::free(memory); }
void operator delete(void* memory, std::align_val_t) noexcept { std::free(memory); }
void operator delete[](void* memory, std::align_val_t) noexcept { std::free(memory); }
void operator delete(void* memory, std::size_t, std::align_val_t) noexcept { std::free(memory); }
void operator delete[](void* memory, std::size_t, std::align_val_t) noexcept { std::free(memory); }
void operator delete(void* memory, std::align_val_t, const std::nothrow_t&) noexcept { std::free(memory); }
void operator delete[](void* memory, std::align_val_t, const std::nothrow_t&) noexcept { std::free(memory); }
