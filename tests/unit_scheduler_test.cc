// The coordinator's scheduling rules, without sockets or real time.
#include "coordinator/unit_scheduler.h"

#include <gtest/gtest.h>

namespace strider::coordinator {
namespace {

std::vector<UnitSpec> Units(int n) {
  std::vector<UnitSpec> u(n);
  for (int k = 0; k < n; ++k) u[k].id = static_cast<uint64_t>(k);
  return u;
}

TEST(UnitScheduler, HandsOutEachUnitOnceInOrder) {
  UnitScheduler s;
  s.StartGeneration(0, Units(3));
  EXPECT_EQ(s.Assign("a", 0, 100)->id, 0u);
  EXPECT_EQ(s.Assign("b", 0, 100)->id, 1u);
  EXPECT_EQ(s.Assign("a", 0, 100)->id, 2u);
  EXPECT_EQ(s.Assign("a", 0, 100)->id, 1u);   // a backup of b's unit
  EXPECT_EQ(s.Assign("a", 0, 100), nullptr);  // its own units are never backed up to it
}

TEST(UnitScheduler, BackupGoesToTheOldestLeaseOnceAndItsSecondResultIsExpected) {
  UnitScheduler s;
  s.StartGeneration(0, Units(2));
  s.Assign("busy", 0, 100);  // unit 0, deadline 100
  s.Assign("busy", 5, 100);  // unit 1, deadline 105
  const UnitSpec* backup = s.Assign("idle", 10, 100);
  ASSERT_NE(backup, nullptr);
  EXPECT_EQ(backup->id, 0u);
  EXPECT_EQ(s.Assign("idle", 10, 100)->id, 1u);
  EXPECT_EQ(s.Assign("third", 10, 100), nullptr);  // each unit is backed up once
  EXPECT_EQ(s.backups(), 2);
  EXPECT_EQ(s.Complete(0, 0), Completion::kAccepted);
  EXPECT_EQ(s.Complete(0, 0), Completion::kBackupDuplicate);
  EXPECT_EQ(s.Complete(0, 1), Completion::kAccepted);
  s.StartGeneration(1, Units(2));
  EXPECT_TRUE(s.BackedUpInPreviousGeneration(0, 1));  // its slow copy arrives late: expected
  EXPECT_FALSE(s.BackedUpInPreviousGeneration(1, 1));
  s.StartGeneration(2, Units(2));
  EXPECT_FALSE(s.BackedUpInPreviousGeneration(1, 0));  // generation 1 had no backups
  EXPECT_FALSE(s.BackedUpInPreviousGeneration(0, 1));  // too old: stale
}

TEST(UnitScheduler, FirstResultWinsLaterOnesAreDuplicates) {
  UnitScheduler s;
  s.StartGeneration(4, Units(1));
  s.Assign("a", 0, 100);
  EXPECT_EQ(s.Complete(4, 0), Completion::kAccepted);
  EXPECT_EQ(s.Complete(4, 0), Completion::kDuplicate);
  EXPECT_TRUE(s.done());
}

TEST(UnitScheduler, ResultsOfOtherGenerationsAreStale) {
  UnitScheduler s;
  s.StartGeneration(5, Units(2));
  EXPECT_EQ(s.Complete(4, 0), Completion::kStale);
  EXPECT_EQ(s.Complete(5, 9), Completion::kUnknownUnit);
  EXPECT_EQ(s.num_completed(), 0u);
}

TEST(UnitScheduler, ExpiredLeaseGoesToAnotherWorkerAndEitherResultCounts) {
  UnitScheduler s;
  s.StartGeneration(0, Units(2));
  EXPECT_EQ(s.Assign("slow", 0, 100)->id, 0u);
  EXPECT_EQ(s.ExpireLeases(99), 0);
  EXPECT_EQ(s.ExpireLeases(100), 1);
  EXPECT_EQ(s.Assign("fast", 100, 100)->id, 0u);       // requeued units go first
  EXPECT_EQ(s.Complete(0, 0), Completion::kAccepted);  // the slow worker's late result
  EXPECT_EQ(s.Complete(0, 0), Completion::kDuplicate);
  EXPECT_EQ(s.reassigned(), 1);
}

TEST(UnitScheduler, DeadWorkersUnitsAreReassigned) {
  UnitScheduler s;
  s.StartGeneration(0, Units(3));
  s.Assign("dead", 0, 1000);
  s.Assign("dead", 0, 1000);
  s.Assign("alive", 0, 1000);
  EXPECT_EQ(s.ReleaseWorker("dead"), 2);
  EXPECT_EQ(s.Assign("alive", 1, 1000)->id, 0u);
  EXPECT_EQ(s.Assign("alive", 1, 1000)->id, 1u);
  EXPECT_EQ(s.Assign("alive", 1, 1000), nullptr);
}

TEST(UnitScheduler, CompletedUnitIsNotHandedOutAgainAfterRequeue) {
  UnitScheduler s;
  s.StartGeneration(0, Units(1));
  s.Assign("a", 0, 10);
  s.ExpireLeases(10);                                  // back to pending...
  EXPECT_EQ(s.Complete(0, 0), Completion::kAccepted);  // ...but its result arrives
  EXPECT_EQ(s.Assign("b", 11, 10), nullptr);
}

}  // namespace
}  // namespace strider::coordinator
