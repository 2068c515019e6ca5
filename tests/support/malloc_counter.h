// Counts every heap allocation of the test binary that includes it: it
// interposes the C allocator (operator new and Box2D's b2Alloc both end in
// malloc). Include it from exactly one source file of a test binary.
#pragma once

#include <atomic>
#include <cstddef>

extern "C" void* __libc_malloc(size_t);
extern "C" void* __libc_calloc(size_t, size_t);
extern "C" void* __libc_realloc(void*, size_t);
extern "C" void __libc_free(void*);

namespace strider::testing {
inline std::atomic<long> g_mallocs{0};
// Allocations so far (malloc, calloc and realloc calls).
inline long MallocCount() { return g_mallocs.load(std::memory_order_relaxed); }
}  // namespace strider::testing

extern "C" void* malloc(size_t n) {
  strider::testing::g_mallocs.fetch_add(1, std::memory_order_relaxed);
  return __libc_malloc(n);
}
extern "C" void* calloc(size_t n, size_t size) {
  strider::testing::g_mallocs.fetch_add(1, std::memory_order_relaxed);
  return __libc_calloc(n, size);
}
extern "C" void* realloc(void* p, size_t n) {
  strider::testing::g_mallocs.fetch_add(1, std::memory_order_relaxed);
  return __libc_realloc(p, n);
}
extern "C" void free(void* p) { __libc_free(p); }
