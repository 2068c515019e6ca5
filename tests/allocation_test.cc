// Step() allocates nothing: neither the environment's own code (operator new)
// nor Box2D underneath it (malloc, which b2Alloc uses) once its pools are warm.
#include <malloc.h>

#include <atomic>
#include <cstdlib>
#include <new>

#include <gtest/gtest.h>

#include "env/scripted_policy.h"
#include "env/walker.h"

extern "C" void* __libc_malloc(size_t);
extern "C" void* __libc_calloc(size_t, size_t);
extern "C" void* __libc_realloc(void*, size_t);
extern "C" void __libc_free(void*);

namespace {
std::atomic<long> g_mallocs{0};
}  // namespace

// Interposes the C allocator for this test binary (Box2D links to it too).
extern "C" void* malloc(size_t n) {
  g_mallocs.fetch_add(1, std::memory_order_relaxed);
  return __libc_malloc(n);
}
extern "C" void* calloc(size_t n, size_t size) {
  g_mallocs.fetch_add(1, std::memory_order_relaxed);
  return __libc_calloc(n, size);
}
extern "C" void* realloc(void* p, size_t n) {
  g_mallocs.fetch_add(1, std::memory_order_relaxed);
  return __libc_realloc(p, n);
}
extern "C" void free(void* p) { __libc_free(p); }

namespace strider::env {
namespace {

TEST(Allocation, StepAllocatesNothingOverWholeEpisodes) {
  for (bool hardcore : {false, true}) {
    BipedalWalker w({.hardcore = hardcore});
    ScriptedPolicy policy(ScriptedPolicyKind::kHeuristic);
    for (uint64_t seed = 0; seed < 3; ++seed) {
      Observation obs = w.Reset(seed);
      policy.Reset(seed);
      // A few steps to warm Box2D's block allocator, then count.
      for (int t = 0; t < 5; ++t) obs = w.Step(policy.Act(obs))->obs;
      const long before = g_mallocs.load();
      long steps = 0;
      for (;;) {
        const auto r = w.Step(policy.Act(obs));
        ++steps;
        obs = r->obs;
        if (r->terminated || r->truncated) break;
      }
      EXPECT_EQ(g_mallocs.load() - before, 0) << (hardcore ? "hardcore" : "normal") << " seed "
                                              << seed << " over " << steps << " steps";
    }
  }
}

TEST(Allocation, CounterSeesAllocations) {
  const long before = g_mallocs.load();
  void* p = std::malloc(64);
  EXPECT_GT(g_mallocs.load(), before);
  std::free(p);
}

}  // namespace
}  // namespace strider::env
