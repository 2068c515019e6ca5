// The indexed UnitScheduler chooses exactly as its walk over every unit
// (UnitScheduler::Lookup::kScan, the definition): on random sequences of
// every call the coordinator makes, each answer of the two is compared.
#include <gtest/gtest.h>

#include <random>
#include <string>
#include <vector>

#include "coordinator/unit_scheduler.h"
#include "tests/support/unit_specs.h"

namespace strider::coordinator {
namespace {

using testing::Units;

int64_t IdOf(const UnitSpec* u) { return u == nullptr ? -1 : static_cast<int64_t>(u->id); }

// One random history of `steps` calls on both schedulers; a fatal failure,
// naming the seed and step, at the first answer that differs.
void CompareOnRandomHistory(uint32_t seed, int steps) {
  std::mt19937 rng(seed);
  auto pick = [&](int n) { return static_cast<int>(rng() % static_cast<uint32_t>(n)); };
  UnitScheduler a;
  UnitScheduler b(UnitScheduler::Lookup::kScan);
  const int num_workers = 2 + pick(6);
  std::vector<std::string> workers;
  for (int k = 0; k < num_workers; ++k) workers.push_back("w" + std::to_string(k));
  uint64_t generation = 0;
  int num_units = 1 + pick(12);
  int64_t now = 0;
  a.StartGeneration(generation, Units(num_units));
  b.StartGeneration(generation, Units(num_units));
  for (int step = 0; step < steps; ++step) {
    SCOPED_TRACE("seed " + std::to_string(seed) + ", step " + std::to_string(step));
    const std::string& w = workers[pick(num_workers)];
    const auto unit = static_cast<uint64_t>(pick(num_units + 1));  // one past the end, too
    const int op = pick(100);
    if (op < 35) {
      const int64_t lease = 1 + pick(40);
      const auto standing = static_cast<Standing>(pick(3));
      ASSERT_EQ(IdOf(a.Assign(w, now, lease, standing)), IdOf(b.Assign(w, now, lease, standing)));
    } else if (op < 55) {
      const uint64_t g = pick(10) == 0 ? generation + 1 : generation;
      ASSERT_EQ(a.Check(g, unit, w), b.Check(g, unit, w));
      ASSERT_EQ(a.Complete(g, unit, w), b.Complete(g, unit, w));
    } else if (op < 60) {
      a.Returned(unit, w);
      b.Returned(unit, w);
    } else if (op < 63) {
      ASSERT_EQ(a.Complete(generation, unit), b.Complete(generation, unit));
    } else if (op < 66) {
      a.Hold(unit);
      b.Hold(unit);
    } else if (op < 70) {
      a.Reopen(unit);
      b.Reopen(unit);
    } else if (op < 73) {
      a.RequireTwoResults(unit);
      b.RequireTwoResults(unit);
    } else if (op < 77) {
      ASSERT_EQ(a.ReleaseWorker(w), b.ReleaseWorker(w));
    } else if (op < 79) {
      ASSERT_EQ(a.Disown(w), b.Disown(w));
    } else if (op < 92) {
      now += pick(15);
      std::vector<std::string> wa, wb;
      ASSERT_EQ(a.ExpireLeases(now, &wa), b.ExpireLeases(now, &wb));
      ASSERT_EQ(wa, wb);
    } else if (op < 95 || a.done()) {
      generation += pick(8) == 0 ? 2 : 1;
      num_units = 1 + pick(12);
      a.StartGeneration(generation, Units(num_units));
      b.StartGeneration(generation, Units(num_units));
    } else {
      now += pick(5);
    }
    ASSERT_EQ(a.num_pending(), b.num_pending());
    ASSERT_EQ(a.num_completed(), b.num_completed());
    ASSERT_EQ(a.done(), b.done());
    ASSERT_EQ(a.reassigned(), b.reassigned());
    ASSERT_EQ(a.backups(), b.backups());
    ASSERT_EQ(a.Slackers(), b.Slackers());
    for (const std::string& x : workers) ASSERT_EQ(a.Held(x), b.Held(x)) << x;
    ASSERT_EQ(a.BackedUpInPreviousGeneration(generation - 1, unit, w),
              b.BackedUpInPreviousGeneration(generation - 1, unit, w));
    if (!a.HasWork()) {  // then no one gets anything
      for (const std::string& x : workers) {
        UnitScheduler copy = a;
        ASSERT_EQ(copy.Assign(x, now, 10), nullptr) << x;
      }
    }
  }
}

TEST(UnitSchedulerIndex, ChoosesAsTheScanOverEveryUnitOnRandomHistories) {
  for (uint32_t seed = 1; seed <= 3000; ++seed) {
    CompareOnRandomHistory(seed, 300);
    if (HasFatalFailure()) return;
  }
}

// A generation's tail at scale: many workers asking while every unit is
// leased, the choices still the scan's.
TEST(UnitSchedulerIndex, ChoosesAsTheScanAtAGenerationsTail) {
  UnitScheduler a;
  UnitScheduler b(UnitScheduler::Lookup::kScan);
  a.StartGeneration(7, Units(300));
  b.StartGeneration(7, Units(300));
  for (int k = 0; k < 300; ++k) a.RequireTwoResults(k % 3 == 0 ? k : 0);
  for (int k = 0; k < 300; ++k) b.RequireTwoResults(k % 3 == 0 ? k : 0);
  std::mt19937 rng(42);
  for (int round = 0; round < 4000; ++round) {
    const std::string w = "w" + std::to_string(rng() % 200);
    const auto now = static_cast<int64_t>(round / 10);
    const auto standing = rng() % 5 == 0 ? Standing::kProbationAlone : Standing::kTrusted;
    ASSERT_EQ(IdOf(a.Assign(w, now, 50, standing)), IdOf(b.Assign(w, now, 50, standing)))
        << "round " << round;
    if (rng() % 3 == 0) {
      const uint64_t u = rng() % 300;
      ASSERT_EQ(a.Complete(7, u, w), b.Complete(7, u, w)) << "round " << round;
    }
    std::vector<std::string> wa, wb;
    ASSERT_EQ(a.ExpireLeases(now, &wa), b.ExpireLeases(now, &wb)) << "round " << round;
    ASSERT_EQ(wa, wb);
  }
  EXPECT_GT(a.backups(), 0);
  EXPECT_GT(a.reassigned(), 0);
}

}  // namespace
}  // namespace strider::coordinator
