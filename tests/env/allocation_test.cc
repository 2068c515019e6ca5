// Step() allocates nothing: neither the environment's own code (operator new)
// nor Box2D underneath it (malloc, which b2Alloc uses) once its pools are warm.
#include <malloc.h>

#include <cstdlib>
#include <new>

#include <gtest/gtest.h>

#include "env/scripted_policy.h"
#include "env/walker.h"
#include "tests/support/malloc_counter.h"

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
      const long before = testing::MallocCount();
      long steps = 0;
      for (;;) {
        const auto r = w.Step(policy.Act(obs));
        ++steps;
        obs = r->obs;
        if (r->terminated || r->truncated) break;
      }
      EXPECT_EQ(testing::MallocCount() - before, 0)
          << (hardcore ? "hardcore" : "normal") << " seed " << seed << " over " << steps
          << " steps";
    }
  }
}

TEST(Allocation, CounterSeesAllocations) {
  const long before = testing::MallocCount();
  void* p = std::malloc(64);
  EXPECT_GT(testing::MallocCount(), before);
  std::free(p);
}

}  // namespace
}  // namespace strider::env
