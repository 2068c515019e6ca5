// The ES coordinator's dispatch without sockets: waiting workers get units up
// to their room, trusted ones first, each generation's data once; the
// workers are walked when woken or every 50 ms; a miss takes room away.
#include "coordinator/es_dispatch.h"

#include <gtest/gtest.h>

#include <string>
#include <utility>
#include <vector>

namespace strider::coordinator {
namespace {

struct Dispatched {
  std::string identity;
  uint64_t unit = 0;
  bool has_data = false;
};

class EsDispatchTest : public ::testing::Test {
 protected:
  EsDispatchTest() : state_(Config().config) {
    scheduler_.StartGeneration(state_.generation(), state_.MakeUnits());
  }
  static CoordinatorOptions Config() {
    CoordinatorOptions o;
    o.config.population = 10;  // 5 pairs
    o.config.pairs_per_unit = 1;
    o.config.eval_every = 0;  // 5 train units, no eval units
    return o;
  }
  EsWorker& Join(const std::string& identity, int wants, int accepted = 0) {
    EsWorker& w = workers_.Join(identity, identity, "", 0).first;
    w.wants = wants;  // as WORK_REQUESTs do, which the dispatch hears of
    if (wants > 0) dispatch_.Asked(identity);
    for (int k = 0; k < accepted; ++k) w.standing.Accepted();
    return w;
  }

  CoordinatorOptions options_ = Config();
  EsState state_;
  UnitScheduler scheduler_;
  PeerTable<EsWorker> workers_;
  std::vector<Dispatched> sent_;
  EsDispatch dispatch_{
      {options_, scheduler_, state_, workers_,
       [this](const std::string& identity, const wire::WorkUnit& u, zmq::message_t* data) {
         EXPECT_FALSE(u.has_data());  // it travels in the shared frame
         sent_.push_back({identity, u.unit_id(), data != nullptr});
         if (data == nullptr) return;
         frames_.push_back(data);
         // The unit's bytes and the frame: the unit with its data.
         wire::WorkUnit whole;
         EXPECT_TRUE(whole.ParseFromString(u.SerializeAsString() + data->to_string()));
         EXPECT_EQ(whole.unit_id(), u.unit_id());
         wire::GenerationData want;
         state_.FillGenerationData(&want);
         EXPECT_EQ(whole.data().SerializeAsString(), want.SerializeAsString());
       }}};
  std::vector<const zmq::message_t*> frames_;
};

TEST_F(EsDispatchTest, WaitingWorkersGetUnitsUpToTheirRoomTrustedFirst) {
  Join("probation", 3);                // room 1
  Join("trusted", 3, /*accepted=*/2);  // room 4
  dispatch_.Serve(1000);
  ASSERT_EQ(sent_.size(), 4u);
  for (size_t k = 0; k < 3; ++k) EXPECT_EQ(sent_[k].identity, "trusted") << k;
  EXPECT_EQ(sent_[3].identity, "probation");
  // A worker's first unit of the generation carries its data, no other.
  EXPECT_TRUE(sent_[0].has_data);
  EXPECT_FALSE(sent_[1].has_data);
  EXPECT_FALSE(sent_[2].has_data);
  EXPECT_TRUE(sent_[3].has_data);
  ASSERT_EQ(frames_.size(), 2u);
  EXPECT_EQ(frames_[0], frames_[1]);  // one frame for the generation, shared
  EXPECT_EQ(workers_.Find("trusted")->wants, 0);
  EXPECT_EQ(workers_.Find("probation")->wants, 2);  // no room for more
  EXPECT_EQ(scheduler_.num_pending(), 1u);
}

TEST_F(EsDispatchTest, TheWorkersAreWalkedWhenWokenOrEvery50Ms) {
  dispatch_.Serve(1000);  // nobody waits yet
  Join("late", 1);
  dispatch_.Serve(1010);
  dispatch_.Serve(1049);
  EXPECT_TRUE(sent_.empty());  // not woken, less than 50 ms since the last walk
  dispatch_.Serve(1050);
  ASSERT_EQ(sent_.size(), 1u);
  Join("later", 1);
  dispatch_.Wake();
  dispatch_.Serve(1051);
  ASSERT_EQ(sent_.size(), 2u);
  EXPECT_EQ(sent_[1].identity, "later");
}

TEST_F(EsDispatchTest, OnlyWorkersThatAskedAreServedAndNoneOnceNothingIsLeft) {
  EsWorker& quiet = workers_.Join("quiet", "quiet", "", 0).first;
  quiet.wants = 1;                   // wants, but the dispatch never heard it ask
  quiet.standing.Accepted();         // trusted: served beside the asker if it were walked
  Join("asker", 9, /*accepted=*/3);  // trusted, room 8
  Join("gone", 1);
  workers_.Depart("gone");
  dispatch_.Serve(1000);
  ASSERT_EQ(sent_.size(), 5u);  // every unit
  for (const Dispatched& d : sent_) EXPECT_EQ(d.identity, "asker");
  EXPECT_EQ(quiet.wants, 1);
  // Each unit is backed up to the one other trusted worker, then there is
  // nothing left for anyone: a walk sends nothing.
  Join("helper", 9, /*accepted=*/3);
  dispatch_.Wake();
  dispatch_.Serve(1001);
  EXPECT_EQ(sent_.size(), 10u);
  EXPECT_FALSE(scheduler_.HasWork());
  dispatch_.Wake();
  dispatch_.Serve(1002);
  EXPECT_EQ(sent_.size(), 10u);
}

TEST_F(EsDispatchTest, MissesTakeRoomAwayUntilTheWorkerGetsNothing) {
  EsWorker& w = Join("hoarder", 5);   // room 1
  Join("honest", 0, /*accepted=*/1);  // busy (asks nothing now), with room
  dispatch_.Miss("hoarder", "let a lease run out");
  EXPECT_EQ(w.standing.room(), 0);
  dispatch_.Miss("gone", "let a lease run out");  // never connected: no record to count it on
  EXPECT_EQ(workers_.departed().misses(), 1u);
  dispatch_.Wake();
  dispatch_.Serve(1000);
  EXPECT_TRUE(sent_.empty());
  EXPECT_EQ(w.standing.room(), 0);  // someone else has room: no second chance
  EXPECT_EQ(dispatch_.second_chances(), 0u);
}

// Every connected worker missed (their units were lost, say) while work
// waits: nothing could ever finish the generation, so each gets room for one
// unit again, once per such stall; banned workers get nothing.
TEST_F(EsDispatchTest, WhenNoConnectedWorkerHasRoomEachGetsRoomForOneAgain) {
  EsWorker& a = Join("a", 2);
  EsWorker& b = Join("b", 2);
  EsWorker& liar = Join("liar", 2);
  workers_.Ban("liar");
  dispatch_.Miss("a", "took units and returned nothing");
  dispatch_.Miss("b", "took units and returned nothing");
  ASSERT_EQ(a.standing.room(), 0);
  ASSERT_EQ(b.standing.room(), 0);
  dispatch_.Serve(1000);
  EXPECT_EQ(dispatch_.second_chances(), 1u);
  EXPECT_EQ(a.standing.room(), 1);
  EXPECT_EQ(b.standing.room(), 1);
  EXPECT_EQ(liar.standing.room(), 0);
  dispatch_.Serve(1001);  // woken by the second chance: each gets its one unit
  ASSERT_EQ(sent_.size(), 2u);
  EXPECT_EQ(sent_[0].identity, "a");
  EXPECT_EQ(sent_[1].identity, "b");
  dispatch_.Wake();
  dispatch_.Serve(1002);  // both have room (held in full): no second chance more
  EXPECT_EQ(dispatch_.second_chances(), 1u);
  EXPECT_EQ(sent_.size(), 2u);
}

TEST_F(EsDispatchTest, UnitsPastTheirLeaseAreTakenBackAndTheHolderMisses) {
  Join("slow", 1, /*accepted=*/1);  // trusted, room 2
  dispatch_.Serve(1000);
  ASSERT_EQ(sent_.size(), 1u);
  dispatch_.ExpireLeases(1000 + options_.config.lease_ms + 1);
  EXPECT_EQ(workers_.Find("slow")->standing.room(), 1);  // halved
  EXPECT_EQ(scheduler_.num_pending(), 5u);               // its unit is back
}

}  // namespace
}  // namespace strider::coordinator
