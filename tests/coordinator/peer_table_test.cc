// The servers' peer table, driven with time as a value: liveness by
// heartbeat, the standing a peer keeps across HELLO, leaving and dying, the
// miss counters and the metrics row's "peers" object.
#include "coordinator/peer_table.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace strider::coordinator {
namespace {

struct TestPeer : Peer {
  TestPeer() = default;
  explicit TestPeer(int t) : tag(t) {}
  int tag = 0;
};

constexpr int64_t kHeartbeat = 1000;

struct TickLog {
  std::vector<std::string> dead, beats;
  std::vector<int64_t> silent;
};

TickLog Tick(PeerTable<TestPeer>& t, int64_t now) {
  TickLog log;
  t.Tick(
      now, kHeartbeat,
      [&](const std::string& id, const TestPeer&, int64_t silent) {
        log.dead.push_back(id);
        log.silent.push_back(silent);
      },
      [&](const std::string& id) {
        log.beats.push_back(id);
        t.Sent(id, now);
      });
  return log;
}

TEST(PeerTable, JoinMakesANewPeerFromTheRolesArgumentsAndKeepsAKnownOne) {
  PeerTable<TestPeer> t;
  auto [a, inserted] = t.Join("a", "alpha", "KEY", 100, 7);
  EXPECT_TRUE(inserted);
  EXPECT_EQ(a.tag, 7);
  EXPECT_EQ(a.name, "alpha");
  EXPECT_EQ(a.key, "KEY");
  EXPECT_EQ(a.last_seen_ms, 100);
  a.tag = 9;
  auto [again, inserted_again] = t.Join("a", "alpha2", "", 200, 1);
  EXPECT_FALSE(inserted_again);
  EXPECT_EQ(again.tag, 9);  // the server resets what it resets
  EXPECT_EQ(again.name, "alpha2");
  EXPECT_EQ(again.last_seen_ms, 200);
  EXPECT_EQ(t.size(), 1u);
  EXPECT_EQ(t.NameOf("a"), "alpha2");
  EXPECT_EQ(t.NameOf("b"), "(gone)");
}

TEST(PeerTable, ASilentPeerIsPresumedDeadAfterThreeHeartbeatsAndTheOthersGetHeartbeats) {
  PeerTable<TestPeer> t;
  t.Join("a", "a", "", 0);
  t.Join("b", "b", "", 0);
  t.Sent("a", 0);
  t.Sent("b", 0);
  EXPECT_TRUE(Tick(t, 999).beats.empty());  // nothing sent for less than a heartbeat
  const TickLog at_hb = Tick(t, 1000);
  EXPECT_EQ(at_hb.beats, (std::vector<std::string>{"a", "b"}));
  EXPECT_TRUE(at_hb.dead.empty());
  t.Seen(*t.Find("b"), 2500);
  EXPECT_TRUE(Tick(t, 3000).dead.empty());  // exactly three heartbeats: still alive
  const TickLog later = Tick(t, 3001);
  EXPECT_EQ(later.dead, std::vector<std::string>{"a"});
  EXPECT_EQ(later.silent, std::vector<int64_t>{3001});
  EXPECT_EQ(t.Find("a"), nullptr);
  ASSERT_NE(t.Find("b"), nullptr);
  EXPECT_EQ(t.departed().size(), 1u);
}

TEST(PeerTable, AStandingSurvivesLeavingDyingAndSayingHelloAgain) {
  PeerTable<TestPeer> t;
  TestPeer& a = t.Join("a", "a", "", 0).first;
  for (int k = 0; k < 3; ++k) a.standing.Accepted();  // room 8, trusted
  a.standing.Miss();                                  // room 4, on probation
  t.Depart("a");
  EXPECT_EQ(t.Find("a"), nullptr);
  const TestPeer& back = t.Join("a", "a", "", 10).first;
  EXPECT_EQ(back.standing.room(), 4);
  EXPECT_EQ(back.standing.misses(), 1u);
  EXPECT_EQ(t.departed().size(), 0u);  // taken back
  Tick(t, 10 + 3 * kHeartbeat + 1);    // dies
  EXPECT_EQ(t.Join("a", "a", "", 9000).first.standing.room(), 4);
  // A new connection starts afresh.
  EXPECT_EQ(t.Join("c", "c", "", 9000).first.standing.room(), 1);
}

TEST(PeerTable, MissesAreCountedForConnectedAndDepartedPeers) {
  PeerTable<TestPeer> t;
  t.Join("a", "a", "", 0);  // room 1
  bool cut = false;
  EXPECT_NE(t.Miss("a", &cut), nullptr);
  EXPECT_TRUE(cut);  // room 1 -> 0
  EXPECT_EQ(t.departed().misses(), 1u);
  EXPECT_EQ(t.departed().cut_off(), 1u);
  TestPeer& b = t.Join("b", "b", "", 0).first;
  b.standing.Accepted();  // room 2
  t.Depart("b");
  EXPECT_EQ(t.Miss("b", &cut), nullptr);  // gone: counted on the record it comes back to
  EXPECT_EQ(t.departed().misses(), 2u);
  EXPECT_EQ(t.departed().cut_off(), 1u);
  EXPECT_EQ(t.Join("b", "b", "", 1).first.standing.room(), 1);
  EXPECT_EQ(t.Miss("nobody", &cut), nullptr);  // never seen: not counted
  EXPECT_EQ(t.departed().misses(), 2u);
}

TEST(PeerTable, ABanHoldsOnceAndFollowsADepartedPeerBack) {
  PeerTable<TestPeer> t;
  t.Join("a", "a", "", 0);
  EXPECT_TRUE(t.Ban("a"));
  EXPECT_FALSE(t.Ban("a"));  // caught already
  t.Join("b", "b", "", 0);
  t.Depart("b");
  EXPECT_TRUE(t.Ban("b"));
  EXPECT_FALSE(t.Ban("b"));
  EXPECT_TRUE(t.Join("b", "b", "", 1).first.standing.banned());
  EXPECT_TRUE(t.Ban("never-seen"));  // a liar that left no record is still one
}

TEST(PeerTable, TheMetricsRowCountsPeersByStanding) {
  PeerTable<TestPeer> t;
  t.Join("trusted", "t", "", 0).first.standing.Accepted();
  t.Join("probation", "p", "", 0);
  bool cut = false;
  t.Join("no-room", "n", "", 0);
  t.Miss("no-room", &cut);
  t.Join("banned", "b", "", 0);
  t.Ban("banned");
  EXPECT_EQ(t.WithRoom(), 2);
  EXPECT_TRUE(t.AnyTrusted());
  EXPECT_EQ(t.Json().dump(),
            R"({"trusted":1,"probation":1,"no_room":1,"banned":1,"misses":1,"cut_off":1})");
  PeerTable<TestPeer> empty;
  EXPECT_FALSE(empty.AnyTrusted());
  EXPECT_EQ(empty.Json().dump(),
            R"({"trusted":0,"probation":0,"no_room":0,"banned":0,"misses":0,"cut_off":0})");
}

}  // namespace
}  // namespace strider::coordinator
