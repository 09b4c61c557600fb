// Counts heap allocations (operator new) made while counting is on; replaces the global
// operator new of the test executable (alloc_counter.cpp).
#pragma once

#include <atomic>

namespace grasp_test {
extern std::atomic<bool> g_counting;
extern std::atomic<long> g_allocations;
}  // namespace grasp_test
