#include "bus/sequence_tracker.h"

#include <gtest/gtest.h>

namespace hbmpc::bus {
namespace {

using Arrival = SequenceTracker::Arrival;

TEST(SequenceTracker, AnUnbrokenStreamLosesNothing) {
  SequenceTracker t;
  for (int64_t seq = 5; seq < 300; ++seq) EXPECT_EQ(t.Observe(seq), Arrival::kNext);
  EXPECT_EQ(t.lost(), 0);
}

TEST(SequenceTracker, HolesCountAsLost) {
  SequenceTracker t;
  t.Observe(0);
  t.Observe(1);
  EXPECT_EQ(t.Observe(4), Arrival::kNext);  // 2 and 3 missing
  EXPECT_EQ(t.lost(), 2);
  t.Observe(200);  // 195 more
  EXPECT_EQ(t.lost(), 197);
}

TEST(SequenceTracker, ALateMessageTakesItsLossBackOnce) {
  SequenceTracker t;
  t.Observe(10);
  t.Observe(12);
  EXPECT_EQ(t.lost(), 1);
  EXPECT_EQ(t.Observe(11), Arrival::kLate);
  EXPECT_EQ(t.lost(), 0);
  EXPECT_EQ(t.Observe(11), Arrival::kRepeat);
  EXPECT_EQ(t.Observe(12), Arrival::kRepeat);
  EXPECT_EQ(t.Observe(10), Arrival::kRepeat);
  EXPECT_EQ(t.lost(), 0);
}

TEST(SequenceTracker, LateWithinTheWindowIsRecognisedAtItsEdge) {
  SequenceTracker t;
  t.Observe(0);
  t.Observe(SequenceTracker::kWindow - 1);  // 1 .. 62 missing
  EXPECT_EQ(t.lost(), SequenceTracker::kWindow - 2);
  EXPECT_EQ(t.Observe(1), Arrival::kLate);
  EXPECT_EQ(t.Observe(0), Arrival::kRepeat);  // still inside: newest - 63
  EXPECT_EQ(t.lost(), SequenceTracker::kWindow - 3);
}

TEST(SequenceTracker, ARestartedPublisherIsCountedAfresh) {
  SequenceTracker t;
  for (int64_t seq = 0; seq < 500; ++seq) t.Observe(seq);
  EXPECT_EQ(t.Observe(0), Arrival::kRestart);
  EXPECT_EQ(t.Observe(1), Arrival::kNext);
  EXPECT_EQ(t.Observe(3), Arrival::kNext);
  EXPECT_EQ(t.lost(), 1);
}

}  // namespace
}  // namespace hbmpc::bus
