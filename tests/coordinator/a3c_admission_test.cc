// Which of an A3C learner's pulls and pushes the server answers, and when:
// one push in flight, answering the parameters sent; pulls and pushes beyond
// the rate answered later, once. Time is passed in.
#include "coordinator/a3c_admission.h"
#include "proto/codec.h"
#include "tests/support/status_matchers.h"

#include <gtest/gtest.h>

namespace strider::coordinator {
namespace {

constexpr int64_t kHeartbeat = 1000;

TEST(PushAdmission, APullIsAnsweredAtOnceUnlessTheParametersAreFresh) {
  PushAdmission a(100, kHeartbeat);
  EXPECT_TRUE(a.Pull(0));  // nothing sent yet
  a.Sent(1, 0);
  EXPECT_FALSE(a.Pull(10));    // fresh parameters: answered a heartbeat after they were sent
  EXPECT_FALSE(a.Pull(20));    // once: held back already
  EXPECT_FALSE(a.Due(999));    // not yet
  EXPECT_EQ(a.Due(1000), 0u);  // a pull's answer
  EXPECT_FALSE(a.Due(1001));   // answered once
}

TEST(PushAdmission, APushIsTakenOnlyAsTheAnswerToTheParametersSent) {
  PushAdmission a(100, kHeartbeat);
  bool answer = true;
  EXPECT_EQ(proto::RejectOf(a.Push(1, 0, 0, &answer)), proto::Reject::kInFlight);  // nothing sent
  EXPECT_FALSE(answer);
  a.Sent(3, 0);
  EXPECT_OK(a.Push(1, 3, 5, &answer));
  EXPECT_EQ(proto::RejectOf(a.Push(2, 3, 6, &answer)), proto::Reject::kInFlight);  // one in flight
  EXPECT_FALSE(a.AnswerRefused(6));  // it holds no parameters to go on with
  a.Sent(4, 7);
  const Status other = a.Push(3, 3, 8, &answer);  // computed on 3, sent 4
  EXPECT_EQ(proto::RejectOf(other), proto::Reject::kInvalid);
  EXPECT_TRUE(answer);
  EXPECT_EQ(other.message(), "computed on version 3, but it was sent version 4");
}

TEST(PushAdmission, PushesBeyondTheRateAreAnsweredOnceItAllows) {
  PushAdmission a(1, kHeartbeat);  // 1 a second, bursts of 4
  bool answer = false;
  for (uint64_t seq = 1; seq <= 4; ++seq) {
    a.Sent(seq, 0);
    ASSERT_TRUE(a.Push(seq, seq, 0, &answer).ok()) << seq;
  }
  a.Sent(5, 0);
  const Status limited = a.Push(5, 5, 0, &answer);
  EXPECT_EQ(proto::RejectOf(limited), proto::Reject::kRateLimited);
  EXPECT_FALSE(answer);
  EXPECT_FALSE(a.Due(500));    // half a token
  EXPECT_EQ(a.Due(1000), 5u);  // the push's answer, once the rate allows
  EXPECT_FALSE(a.Due(5000));   // once
}

TEST(PushAdmission, RegisteringAgainForgetsWhatWasSentAndHeldBack) {
  PushAdmission a(100, kHeartbeat);
  a.Sent(1, 0);
  EXPECT_FALSE(a.Pull(10));  // held back
  a.Registered();
  EXPECT_FALSE(a.Due(5000));  // nothing held back now
  bool answer = false;
  EXPECT_EQ(proto::RejectOf(a.Push(1, 1, 5000, &answer)),
            proto::Reject::kInFlight);  // it pulls first
  EXPECT_TRUE(a.Pull(5000));
}

}  // namespace
}  // namespace strider::coordinator
