#include "allocation_counter.hpp"

#include <atomic>
#include <cstddef>

extern "C" {
void* __libc_malloc(std::size_t size) noexcept;  // NOLINT(bugprone-reserved-identifier)
}

namespace {
std::atomic<long> g_allocations{0};
}  // namespace

extern "C" void* malloc(std::size_t size) noexcept {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  return __libc_malloc(size);
}

namespace react::test {

long heap_allocations() { return g_allocations.load(std::memory_order_relaxed); }

}  // namespace react::test
