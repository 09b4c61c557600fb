// A counting malloc for the benchmark process: every malloc/calloc/realloc/aligned allocation
// (and so every operator new, which libstdc++ implements over malloc) is forwarded to glibc and,
// while counting is switched on, counted. Used to check that grasp_orient allocates nothing
// after the first call on a thread.
#pragma once

#include <cstdint>

namespace bench {
void alloc_count_start();      // reset and switch on
uint64_t alloc_count_stop();   // switch off, return allocations since start
}  // namespace bench
