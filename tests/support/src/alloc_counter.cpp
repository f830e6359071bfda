#include "grapple/test_support/alloc_counter.hpp"

#include <atomic>
#include <cstdlib>

namespace {
std::atomic<long> g_allocs{0};
}

extern "C" {
void* __libc_malloc(std::size_t);
void* __libc_calloc(std::size_t, std::size_t);
void* __libc_realloc(void*, std::size_t);
void* malloc(std::size_t n) {
  g_allocs.fetch_add(1, std::memory_order_relaxed);
  return __libc_malloc(n);
}
void* calloc(std::size_t n, std::size_t k) {
  g_allocs.fetch_add(1, std::memory_order_relaxed);
  return __libc_calloc(n, k);
}
void* realloc(void* p, std::size_t n) {
  g_allocs.fetch_add(1, std::memory_order_relaxed);
  return __libc_realloc(p, n);
}
}

namespace grapple::test_support {

long allocationCount() { return g_allocs.load(); }

}  // namespace grapple::test_support
