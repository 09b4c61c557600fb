#include "alloc_hook.h"

#include <execinfo.h>
#include <unistd.h>

#include <atomic>
#include <cstddef>
#include <cstdlib>

extern "C" {
void* __libc_malloc(size_t);
void* __libc_calloc(size_t, size_t);
void* __libc_realloc(void*, size_t);
void* __libc_memalign(size_t, size_t);
}

namespace {
std::atomic<bool> g_on{false};
std::atomic<uint64_t> g_count{0};
std::atomic<bool> g_in_trace{false};
// With GRASP_BENCH_ALLOC_TRACE set, each counted allocation prints its call stack to stderr
// (backtrace_symbols_fd does not allocate).
inline void note() {
  if (!g_on.load(std::memory_order_relaxed)) return;
  g_count.fetch_add(1, std::memory_order_relaxed);
  static const bool trace = std::getenv("GRASP_BENCH_ALLOC_TRACE") != nullptr;
  if (trace && !g_in_trace.exchange(true)) {
    void* frames[24];
    const int n = backtrace(frames, 24);
    backtrace_symbols_fd(frames, n, 2);
    (void)!write(2, "--\n", 3);
    g_in_trace.store(false);
  }
}
}  // namespace

namespace bench {
void alloc_count_start() {
  g_count.store(0);
  g_on.store(true);
}
uint64_t alloc_count_stop() {
  g_on.store(false);
  return g_count.load();
}
}  // namespace bench

extern "C" {
void* malloc(size_t n) {
  note();
  return __libc_malloc(n);
}
void* calloc(size_t a, size_t b) {
  note();
  return __libc_calloc(a, b);
}
void* realloc(void* p, size_t n) {
  note();
  return __libc_realloc(p, n);
}
void* memalign(size_t a, size_t n) {
  note();
  return __libc_memalign(a, n);
}
void* aligned_alloc(size_t a, size_t n) {
  note();
  return __libc_memalign(a, n);
}
int posix_memalign(void** out, size_t a, size_t n) {
  note();
  void* p = __libc_memalign(a, n);
  if (!p) return 12;  // ENOMEM
  *out = p;
  return 0;
}
}
