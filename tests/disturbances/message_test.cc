// disturbances/message.h: disturbance_t's encoded fields, its wire check and CheckMessage.

#include "disturbances/message.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <vector>

#include "wire/wire_check.h"

namespace hbmpc::disturbances {
namespace {

Disturbance RandomPush() {
  Disturbance d;
  d.kind = Kind::kPush;
  d.source = "random_pushes";
  d.source_index = 3;
  d.body = "pelvis";
  d.body_id = 1;
  d.start_step = 3001;
  d.num_steps = 50;
  d.start_time = 3001 * 0.002;
  d.duration = 50 * 0.002;
  d.force = {120.0, -160.0, 0.0};
  d.impulse = 20.0;
  return d;
}

std::vector<uint8_t> Encode(const hbmpc_msgs::disturbance_t& m) {
  std::vector<uint8_t> bytes(static_cast<size_t>(m.getEncodedSize()));
  EXPECT_EQ(m.encode(bytes.data(), 0, static_cast<int>(bytes.size())),
            static_cast<int>(bytes.size()));
  return bytes;
}

TEST(ToMessage, CarriesEveryField) {
  const hbmpc_msgs::disturbance_t m = ToMessage(RandomPush(), 17, 4);
  EXPECT_EQ(m.utime, 6'002'000);
  EXPECT_EQ(m.seq, 17);
  EXPECT_EQ(m.episode_id, 4);
  EXPECT_EQ(m.physics_step, 3001);
  EXPECT_EQ(m.kind, int8_t{hbmpc_msgs::disturbance_t::PUSH});
  EXPECT_EQ(m.source, "random_pushes");
  EXPECT_EQ(m.source_index, 3);
  EXPECT_EQ(m.body, "pelvis");
  EXPECT_EQ(m.start_time, 3001 * 0.002);
  EXPECT_EQ(m.duration, 50 * 0.002);
  EXPECT_EQ(m.force[0], 120.0);
  EXPECT_EQ(m.force[1], -160.0);
  EXPECT_EQ(m.delta_v[0], 0.0);
  EXPECT_EQ(m.impulse, 20.0);
  EXPECT_EQ(CheckMessage(m), "");
  EXPECT_EQ(static_cast<int>(Kind::kPush), int{hbmpc_msgs::disturbance_t::PUSH});
  EXPECT_EQ(static_cast<int>(Kind::kKick), int{hbmpc_msgs::disturbance_t::KICK});
}

TEST(ToMessage, EncodesToTheHandWorkedSizeAndPassesTheWireCheck) {
  const hbmpc_msgs::disturbance_t m = ToMessage(RandomPush(), 17, 4);
  const std::vector<uint8_t> bytes = Encode(m);
  // hash 8, utime seq episode_id physics_step 4 x 8, kind 1, source 4 + 13 + 1, source_index 4,
  // body 4 + 6 + 1, start_time duration 2 x 8, force delta_v 2 x 24, impulse 8.
  EXPECT_EQ(bytes.size(), 8u + 32 + 1 + 18 + 4 + 11 + 16 + 48 + 8);
  wire::WireCheck why;
  const auto decoded = wire::DecodeChecked<hbmpc_msgs::disturbance_t>(
      bytes.data(), static_cast<int>(bytes.size()), &why);
  ASSERT_TRUE(decoded) << why.reason << " " << why.detail;
  EXPECT_EQ(decoded->source, "random_pushes");
  EXPECT_EQ(decoded->force[1], -160.0);
  EXPECT_EQ(Encode(*decoded), bytes);
  // Field order on the wire: utime right after the hash, big-endian.
  int64_t utime = 0;
  for (int i = 8; i < 16; ++i) utime = (utime << 8) | bytes[i];
  EXPECT_EQ(utime, 6'002'000);

  const std::vector<uint8_t> truncated(bytes.begin(), bytes.end() - 1);
  EXPECT_EQ(wire::CheckWire<hbmpc_msgs::disturbance_t>(truncated.data(),
                                                       static_cast<int>(truncated.size()))
                .reason,
            "truncated");
  std::vector<uint8_t> hostile = bytes;
  hostile[8 + 32 + 1] = 0x7f;  // source's length: 2^31 - 1 bytes
  EXPECT_EQ(
      wire::CheckWire<hbmpc_msgs::disturbance_t>(hostile.data(), static_cast<int>(hostile.size()))
          .reason,
      "count_exceeds_remaining");
}

TEST(CheckMessage, RejectsInconsistentMessages) {
  const hbmpc_msgs::disturbance_t good = ToMessage(RandomPush(), 0, 0);
  auto reason = [&](auto edit) {
    hbmpc_msgs::disturbance_t m = good;
    edit(m);
    return CheckMessage(m);
  };
  EXPECT_NE(reason([](auto& m) { m.kind = 0; }).find("neither PUSH"), std::string::npos);
  EXPECT_NE(reason([](auto& m) { m.force[1] = NAN; }).find("force[1]"), std::string::npos);
  EXPECT_NE(reason([](auto& m) { m.duration = 0; }).find("duration"), std::string::npos);
  EXPECT_NE(reason([](auto& m) { m.delta_v[0] = 1; }).find("delta_v"), std::string::npos);
  EXPECT_NE(reason([](auto& m) { m.body = ""; }).find("body"), std::string::npos);
  EXPECT_NE(reason([](auto& m) { m.impulse = -1; }).find("impulse"), std::string::npos);
  Disturbance kick;
  kick.kind = Kind::kKick;
  kick.source = "velocity_kicks";
  kick.body = "pelvis";
  kick.start_step = 7500;
  kick.start_time = 15.0;
  kick.delta_v = {0.5, -0.25, 0.0};
  kick.impulse = 51.6499 * std::hypot(0.5, 0.25);
  const hbmpc_msgs::disturbance_t k = ToMessage(kick, 1, 0);
  EXPECT_EQ(k.kind, int8_t{hbmpc_msgs::disturbance_t::KICK});
  EXPECT_EQ(k.delta_v[1], -0.25);
  EXPECT_EQ(k.utime, 15'000'000);
  EXPECT_EQ(CheckMessage(k), "");
  hbmpc_msgs::disturbance_t kick_with_force = k;
  kick_with_force.force[2] = 1.0;
  EXPECT_NE(CheckMessage(kick_with_force).find("force"), std::string::npos);
}

}  // namespace
}  // namespace hbmpc::disturbances
