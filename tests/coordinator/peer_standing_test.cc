// How much work the coordinator lets a peer hold, by its conduct.
#include "coordinator/peer_standing.h"

#include <gtest/gtest.h>

namespace strider::coordinator {
namespace {

TEST(PeerStanding, ANewPeerIsOnProbationWithRoomForOneUnit) {
  PeerStanding p;
  EXPECT_EQ(p.room(), 1);
  EXPECT_FALSE(p.trusted());
}

TEST(PeerStanding, AcceptedResultsEarnTrustAndDoubleTheRoomUpToTheCap) {
  PeerStanding p;
  p.Accepted();
  EXPECT_TRUE(p.trusted());
  EXPECT_EQ(p.room(), 2);
  for (int k = 0; k < 20; ++k) p.Accepted();
  EXPECT_EQ(p.room(), kMaxUnitsInFlight);
}

TEST(PeerStanding, AHoarderIsGivenLessThenNothing) {
  PeerStanding p;
  for (int k = 0; k < 3; ++k) p.Accepted();  // room 8
  EXPECT_FALSE(p.Miss());
  EXPECT_EQ(p.room(), 4);
  EXPECT_FALSE(p.trusted());  // back on probation
  EXPECT_FALSE(p.Miss());
  EXPECT_FALSE(p.Miss());
  EXPECT_EQ(p.room(), 1);
  EXPECT_TRUE(p.Miss());  // this one cuts it off
  EXPECT_EQ(p.room(), 0);
  EXPECT_FALSE(p.Miss());
  EXPECT_EQ(p.misses(), 5u);
}

TEST(PeerStanding, ASlowPeerThatStillAnswersGetsRoomAgain) {
  PeerStanding p;
  EXPECT_TRUE(p.Miss());
  p.Alive();
  EXPECT_EQ(p.room(), 1);
  EXPECT_FALSE(p.trusted());
  p.Accepted();
  EXPECT_TRUE(p.trusted());
}

TEST(PeerStanding, ABannedPeerGetsNothingWhateverItDoes) {
  PeerStanding p;
  p.Accepted();
  p.Ban();
  p.Accepted();
  p.Alive();
  EXPECT_EQ(p.room(), 0);
  EXPECT_FALSE(p.trusted());
}

}  // namespace
}  // namespace strider::coordinator
