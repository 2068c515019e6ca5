// The coordinator's scheduling rules, without sockets or real time.
#include "coordinator/unit_scheduler.h"

#include <gtest/gtest.h>

#include "tests/support/unit_specs.h"

namespace strider::coordinator {
namespace {

using testing::Units;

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

TEST(UnitScheduler, AResultFromAPeerNeverGivenTheUnitIsRefused) {
  UnitScheduler s;
  s.StartGeneration(0, Units(2));
  s.Assign("a", 0, 100);  // unit 0
  EXPECT_EQ(s.Check(0, 0, "forger"), Completion::kNotHolder);
  EXPECT_EQ(s.Complete(0, 1, "forger"), Completion::kNotHolder);  // unit 1 is still pending
  EXPECT_EQ(s.num_completed(), 0u);
  EXPECT_EQ(s.Complete(0, 0, "a"), Completion::kAccepted);
  EXPECT_EQ(s.Complete(0, 0, "forger"), Completion::kNotHolder);  // also once it is done
  EXPECT_EQ(s.Complete(0, 0, "a"), Completion::kDuplicate);
}

TEST(UnitScheduler, AProbationPeersUnitIsAlsoGivenToATrustedPeer) {
  UnitScheduler s;
  s.StartGeneration(0, Units(1));
  EXPECT_EQ(s.Assign("new", 0, 100, Standing::kProbation)->id, 0u);
  EXPECT_EQ(s.Assign("new", 0, 100, Standing::kProbation), nullptr);
  // The hoarder may never answer: a trusted peer gets the unit as if pending.
  ASSERT_NE(s.Assign("trusted", 1, 100), nullptr);
  EXPECT_EQ(s.Assign("other", 1, 100), nullptr);  // covered by a trusted copy, backed up once
  EXPECT_EQ(s.Complete(0, 0, "trusted"), Completion::kAccepted);
  EXPECT_TRUE(s.done());
  EXPECT_EQ(s.Complete(0, 0, "new"), Completion::kBackupDuplicate);
}

TEST(UnitScheduler, ProbationPeersGetOnlyPendingUnitsWhileATrustedPeerIsConnected) {
  UnitScheduler s;
  s.StartGeneration(0, Units(1));
  s.Assign("trusted", 0, 100);
  EXPECT_EQ(s.Assign("new", 0, 100, Standing::kProbation), nullptr);
  EXPECT_EQ(s.backups(), 0);
}

TEST(UnitScheduler, WithoutATrustedPeerProbationPeersShareTheUnits) {
  UnitScheduler s;
  s.StartGeneration(0, Units(2));
  // Hoarders that asked first cannot take everything: each newcomer still
  // gets a copy, the least-copied unit first.
  std::vector<uint64_t> got;
  for (const char* p : {"h1", "h2", "h3", "h4", "honest"}) {
    const UnitSpec* u = s.Assign(p, 0, 100, Standing::kProbationAlone);
    ASSERT_NE(u, nullptr) << p;
    got.push_back(u->id);
  }
  EXPECT_EQ(got, (std::vector<uint64_t>{0, 1, 0, 1, 0}));
  EXPECT_EQ(s.Complete(0, 0, "honest"), Completion::kAccepted);
}

TEST(UnitScheduler, SlackersAreThePeersThatAnsweredNothingWhileTheOthersWorked) {
  UnitScheduler s;
  s.StartGeneration(0, Units(4));
  s.Assign("hoarder", 0, 100);  // unit 0, with all of the generation to do
  s.Assign("worker", 0, 100);   // unit 1
  EXPECT_EQ(s.Complete(0, 1, "worker"), Completion::kAccepted);
  s.Assign("worker", 0, 100);  // unit 2
  s.Assign("slow", 0, 100);    // unit 3, with three quarters of the generation to do
  EXPECT_EQ(s.Complete(0, 2, "worker"), Completion::kAccepted);
  EXPECT_EQ(s.Held("hoarder"), 1);
  EXPECT_EQ(s.Held("worker"), 0);
  EXPECT_EQ(s.Slackers(), (std::vector<std::string>{"hoarder", "slow"}));
  EXPECT_EQ(s.Complete(0, 3, "slow"), Completion::kAccepted);
  EXPECT_EQ(s.Slackers(), std::vector<std::string>{"hoarder"});
  ASSERT_NE(s.Assign("newcomer", 0, 100), nullptr);  // a backup, with a quarter to do
  EXPECT_EQ(s.Slackers(), std::vector<std::string>{"hoarder"});
}

TEST(UnitScheduler, ExpiredLeasesNameTheirPeers) {
  UnitScheduler s;
  s.StartGeneration(0, Units(2));
  s.Assign("a", 0, 10);
  s.Assign("b", 0, 20);
  std::vector<std::string> whose;
  EXPECT_EQ(s.ExpireLeases(10, &whose), 1);
  EXPECT_EQ(whose, std::vector<std::string>{"a"});
  EXPECT_EQ(s.Held("a"), 0);
}

TEST(UnitScheduler, ADisownedPeersResultsAreRefusedAndItsUnitsRedone) {
  UnitScheduler s;
  s.StartGeneration(0, Units(2));
  s.Assign("liar", 0, 100);  // unit 0
  s.Assign("liar", 0, 100);  // unit 1
  EXPECT_EQ(s.Complete(0, 0, "liar"), Completion::kAccepted);
  s.Disown("liar");
  s.Reopen(0);
  EXPECT_EQ(s.num_completed(), 0u);
  EXPECT_EQ(s.Check(0, 1, "liar"), Completion::kNotHolder);
  EXPECT_EQ(s.Assign("honest", 1, 100)->id, 0u);
  EXPECT_EQ(s.Assign("honest", 1, 100)->id, 1u);
  EXPECT_EQ(s.reassigned(), 2);
}

TEST(UnitScheduler, AVerifiedUnitGoesToTwoDifferentPeers) {
  UnitScheduler s;
  s.StartGeneration(0, Units(1));
  s.RequireTwoResults(0);
  EXPECT_EQ(s.Assign("a", 0, 100)->id, 0u);
  EXPECT_EQ(s.Assign("a", 0, 100), nullptr);  // never twice to the same peer
  EXPECT_EQ(s.Assign("b", 0, 100)->id, 0u);   // its second copy, before any backup
  EXPECT_EQ(s.Assign("c", 0, 100), nullptr);
  s.Returned(0, "a");  // the first result: the unit stays open
  EXPECT_FALSE(s.done());
  EXPECT_EQ(s.Check(0, 0, "b"), Completion::kAccepted);
  s.Hold(0);  // say the two disagree: no more copies while it is computed again
  EXPECT_EQ(s.Assign("c", 0, 100), nullptr);
  EXPECT_EQ(s.Complete(0, 0), Completion::kAccepted);
  EXPECT_TRUE(s.done());
}

}  // namespace
}  // namespace strider::coordinator
