#include "alloc_counter.h"

#include <cstdlib>
#include <new>

namespace grasp_test {
std::atomic<bool> g_counting{false};
std::atomic<long> g_allocations{0};
}  // namespace grasp_test

void* operator new(std::size_t size) {
  if (grasp_test::g_counting.load(std::memory_order_relaxed))
    grasp_test::g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(size ? size : 1)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t size) { return operator new(size); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
