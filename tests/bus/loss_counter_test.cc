#include "bus/loss_counter.h"

#include <gtest/gtest.h>

namespace hbmpc::bus {
namespace {

using Arrival = LossCounter::Arrival;

TEST(LossCounter, AnUnbrokenStreamLosesNothing) {
  LossCounter t;
  for (int64_t seq = 5; seq < 300; ++seq) EXPECT_EQ(t.Observe(seq), Arrival::kNext);
  EXPECT_EQ(t.lost(), 0);
}

TEST(LossCounter, HolesCountAsLost) {
  LossCounter t;
  t.Observe(0);
  t.Observe(1);
  EXPECT_EQ(t.Observe(4), Arrival::kNext);  // 2 and 3 missing
  EXPECT_EQ(t.lost(), 2);
  t.Observe(200);  // 195 more
  EXPECT_EQ(t.lost(), 197);
}

TEST(LossCounter, ALateMessageTakesItsLossBackOnce) {
  LossCounter t;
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

TEST(LossCounter, LateWithinTheWindowIsRecognisedAtItsEdge) {
  LossCounter t;
  t.Observe(0);
  t.Observe(LossCounter::kWindow - 1);  // 1 .. 62 missing
  EXPECT_EQ(t.lost(), LossCounter::kWindow - 2);
  EXPECT_EQ(t.Observe(1), Arrival::kLate);
  EXPECT_EQ(t.Observe(0), Arrival::kRepeat);  // still inside: newest - 63
  EXPECT_EQ(t.lost(), LossCounter::kWindow - 3);
}

TEST(LossCounter, ARestartedPublisherIsCountedAfresh) {
  LossCounter t;
  for (int64_t seq = 0; seq < 500; ++seq) t.Observe(seq);
  EXPECT_EQ(t.Observe(0), Arrival::kRestart);
  EXPECT_EQ(t.Observe(1), Arrival::kNext);
  EXPECT_EQ(t.Observe(3), Arrival::kNext);
  EXPECT_EQ(t.lost(), 1);
}

}  // namespace
}  // namespace hbmpc::bus
