// Random buffers and random byte flips of valid messages: the check never crashes, and whatever it
// accepts decodes into a message whose re-encoding has the length that was received.

#include <gtest/gtest.h>

#include <cstdio>

#include "random/rng.h"
#include "tests/support/known_messages.h"
#include "tests/support/memory_limit.h"
#include "wire/wire_check.h"

namespace hbmpc::wire {
namespace {

using testing::Encode;

constexpr int kTrials = 10000;

template <class T>
T Known();
template <>
hbmpc_msgs::robot_state_t Known() {
  return testing::KnownRobotState();
}
template <>
hbmpc_msgs::plan_t Known() {
  return testing::KnownPlan();
}
template <>
hbmpc_msgs::episode_command_t Known() {
  return testing::KnownEpisodeCommand();
}
template <>
hbmpc_msgs::episode_status_t Known() {
  return testing::KnownEpisodeStatus();
}
template <>
hbmpc_msgs::planner_status_t Known() {
  return testing::KnownPlannerStatus();
}
template <>
hbmpc_msgs::heartbeat_t Known() {
  return testing::KnownHeartbeat();
}
template <>
hbmpc_msgs::run_metadata_t Known() {
  return testing::KnownRunMetadata();
}
template <>
hbmpc_msgs::disturbance_t Known() {
  return testing::KnownDisturbance();
}
template <>
hbmpc_msgs::robot_sensors_t Known() {
  return testing::KnownRobotSensors();
}

struct Tally {
  int accepted = 0;
  int rejected = 0;
};

// Accepted buffers must decode (the check is complete) and re-encode to the same length.
template <class T>
void Probe(const std::vector<uint8_t>& bytes, Tally& tally) {
  const int len = static_cast<int>(bytes.size());
  WireCheck why;
  const std::optional<T> decoded = DecodeChecked<T>(bytes.data(), len, &why);
  if (!decoded) {
    EXPECT_NE(why.error, WireError::kDecodeFailed)
        << "the check passed a buffer decode refused: " << why.detail;
    EXPECT_NE(why.error, WireError::kOk);
    ++tally.rejected;
    return;
  }
  ++tally.accepted;
  EXPECT_EQ(decoded->getEncodedSize(), len);
  EXPECT_EQ(Encode(*decoded).size(), bytes.size());
}

template <class T>
class WireFuzz : public ::testing::Test {
 protected:
  // A bug that let a hostile count through would fail with bad_alloc instead of taking the machine.
  void SetUp() override { ASSERT_TRUE(testing::LimitAddressSpace(size_t{1} << 30)); }
};
using AllTypes =
    ::testing::Types<hbmpc_msgs::robot_state_t, hbmpc_msgs::plan_t, hbmpc_msgs::episode_command_t,
                     hbmpc_msgs::episode_status_t, hbmpc_msgs::planner_status_t,
                     hbmpc_msgs::heartbeat_t, hbmpc_msgs::run_metadata_t, hbmpc_msgs::disturbance_t,
                     hbmpc_msgs::robot_sensors_t>;
TYPED_TEST_SUITE(WireFuzz, AllTypes);

TYPED_TEST(WireFuzz, RandomBuffersNeverCrash) {
  const std::vector<uint8_t> valid = Encode(Known<TypeParam>());
  random::Rng rng(0x5eed0001);
  Tally tally;
  for (int trial = 0; trial < kTrials; ++trial) {
    std::vector<uint8_t> bytes(rng.Bits() % (2 * valid.size() + 1));
    for (uint8_t& b : bytes) b = static_cast<uint8_t>(rng.Bits());
    // Half carry the right fingerprint, so that the walk itself gets exercised.
    if (trial % 2 == 0 && bytes.size() >= 8)
      std::copy(valid.begin(), valid.begin() + 8, bytes.begin());
    Probe<TypeParam>(bytes, tally);
  }
  EXPECT_EQ(tally.accepted + tally.rejected, kTrials);
  EXPECT_GT(tally.rejected, kTrials / 2);
  std::printf("%s random buffers: %d accepted, %d rejected\n", TypeParam::getTypeName(),
              tally.accepted, tally.rejected);
}

TYPED_TEST(WireFuzz, ByteFlipsOfValidMessagesNeverCrash) {
  const std::vector<uint8_t> valid = Encode(Known<TypeParam>());
  random::Rng rng(0x5eed0002);
  Tally tally;
  for (int trial = 0; trial < kTrials; ++trial) {
    std::vector<uint8_t> bytes = valid;
    // Past the fingerprint (a flip there is always a mismatch); one to three bytes per trial.
    const int flips = 1 + static_cast<int>(rng.Bits() % 3);
    for (int f = 0; f < flips; ++f) {
      const size_t at = 8 + rng.Bits() % (bytes.size() - 8);
      bytes[at] ^= static_cast<uint8_t>(1 + rng.Bits() % 255);
    }
    Probe<TypeParam>(bytes, tally);
  }
  EXPECT_EQ(tally.accepted + tally.rejected, kTrials);
  // Most flips land in values (doubles, strings' text), which stay valid.
  EXPECT_GT(tally.accepted, 0);
  std::printf("%s byte flips: %d accepted, %d rejected\n", TypeParam::getTypeName(), tally.accepted,
              tally.rejected);
}

}  // namespace
}  // namespace hbmpc::wire
