#include "wire/wire_check.h"

#include <gtest/gtest.h>

#include <climits>
#include <cstdlib>
#include <cstring>
#include <new>
#include <stdexcept>

#include "tests/support/known_messages.h"
#include "tests/support/memory_limit.h"

namespace hbmpc::wire {
namespace {

using testing::Encode;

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

void PutInt32(std::vector<uint8_t>& bytes, size_t offset, int32_t value) {
  const auto u = static_cast<uint32_t>(value);
  for (int b = 0; b < 4; ++b)
    bytes.at(offset + static_cast<size_t>(b)) = static_cast<uint8_t>(u >> (24 - 8 * b));
}

int32_t GetInt32(const std::vector<uint8_t>& bytes, size_t offset) {
  uint32_t u = 0;
  for (int b = 0; b < 4; ++b) u = (u << 8) | bytes.at(offset + static_cast<size_t>(b));
  return static_cast<int32_t>(u);
}

template <class T>
class WireCheckAllTypes : public ::testing::Test {};
using AllTypes =
    ::testing::Types<hbmpc_msgs::robot_state_t, hbmpc_msgs::plan_t, hbmpc_msgs::episode_command_t,
                     hbmpc_msgs::episode_status_t, hbmpc_msgs::planner_status_t,
                     hbmpc_msgs::heartbeat_t, hbmpc_msgs::run_metadata_t, hbmpc_msgs::disturbance_t,
                     hbmpc_msgs::robot_sensors_t>;
TYPED_TEST_SUITE(WireCheckAllTypes, AllTypes);

// The generator computes the fingerprint from its own parse of the .lcm file; lcm-gen's equals it
// only if both read the same member names, types and dimensions in the same order.
TYPED_TEST(WireCheckAllTypes, GeneratedTableHasLcmGenFingerprint) {
  EXPECT_EQ(WireSchemaOf<TypeParam>::kSchema.fingerprint, TypeParam::getHash());
}

TYPED_TEST(WireCheckAllTypes, FilledMessageRoundTrips) {
  const std::vector<uint8_t> bytes = Encode(Known<TypeParam>());
  ASSERT_FALSE(bytes.empty());
  const WireCheck check = CheckWire<TypeParam>(bytes.data(), static_cast<int>(bytes.size()));
  EXPECT_TRUE(check.ok()) << check.reason << ": " << check.detail;
  EXPECT_EQ(check.reason, "ok");
  WireCheck why;
  const std::optional<TypeParam> decoded =
      DecodeChecked<TypeParam>(bytes.data(), static_cast<int>(bytes.size()), &why);
  ASSERT_TRUE(decoded.has_value()) << why.reason << ": " << why.detail;
  EXPECT_TRUE(why.ok());
  EXPECT_EQ(Encode(*decoded), bytes);
  EXPECT_EQ(decoded->utime, Known<TypeParam>().utime);
  EXPECT_EQ(decoded->seq, Known<TypeParam>().seq);
}

TYPED_TEST(WireCheckAllTypes, EveryTruncationIsRejected) {
  const std::vector<uint8_t> bytes = Encode(Known<TypeParam>());
  for (size_t len = 0; len < bytes.size(); ++len) {
    const WireCheck check = CheckWire<TypeParam>(bytes.data(), static_cast<int>(len));
    EXPECT_FALSE(check.ok()) << "accepted " << len << " of " << bytes.size() << " bytes";
    WireCheck why;
    EXPECT_FALSE(DecodeChecked<TypeParam>(bytes.data(), static_cast<int>(len), &why));
    EXPECT_FALSE(why.ok());
  }
}

TYPED_TEST(WireCheckAllTypes, TrailingByteIsRejected) {
  std::vector<uint8_t> bytes = Encode(Known<TypeParam>());
  bytes.push_back(0);
  const WireCheck check = CheckWire<TypeParam>(bytes.data(), static_cast<int>(bytes.size()));
  EXPECT_EQ(check.error, WireError::kTrailingBytes) << check.detail;
  EXPECT_EQ(check.reason, "trailing_bytes");
}

TYPED_TEST(WireCheckAllTypes, WrongFingerprintIsRejected) {
  std::vector<uint8_t> bytes = Encode(Known<TypeParam>());
  bytes[3] ^= 0x10;
  const WireCheck check = CheckWire<TypeParam>(bytes.data(), static_cast<int>(bytes.size()));
  EXPECT_EQ(check.error, WireError::kFingerprintMismatch);
  EXPECT_EQ(check.reason, "fingerprint_mismatch");
}

// Another type's valid message must not pass as this type.
TYPED_TEST(WireCheckAllTypes, OtherTypesAreRejected) {
  const std::vector<std::vector<uint8_t>> others = {
      Encode(testing::KnownRobotState()),     Encode(testing::KnownPlan()),
      Encode(testing::KnownEpisodeCommand()), Encode(testing::KnownEpisodeStatus()),
      Encode(testing::KnownPlannerStatus()),  Encode(testing::KnownHeartbeat()),
      Encode(testing::KnownRunMetadata()),    Encode(testing::KnownDisturbance()),
      Encode(testing::KnownRobotSensors())};
  const std::vector<uint8_t> own = Encode(Known<TypeParam>());
  int accepted = 0;
  for (const auto& bytes : others) {
    if (CheckWire<TypeParam>(bytes.data(), static_cast<int>(bytes.size())).ok()) ++accepted;
  }
  EXPECT_EQ(accepted, 1);  // only its own
  EXPECT_TRUE(CheckWire<TypeParam>(own.data(), static_cast<int>(own.size())).ok());
}

TEST(WireCheck, TableOfAnotherTypeIsASchemaMismatch) {
  const std::vector<uint8_t> bytes = Encode(testing::KnownPlan());
  const WireCheck check =
      CheckWireAgainst(WireSchemaOf<hbmpc_msgs::robot_state_t>::kSchema,
                       hbmpc_msgs::plan_t::getHash(), bytes.data(), static_cast<int>(bytes.size()));
  EXPECT_EQ(check.error, WireError::kSchemaMismatch);
}

TEST(WireCheck, NullOrNegativeLengthIsTruncated) {
  EXPECT_EQ(CheckWire<hbmpc_msgs::heartbeat_t>(nullptr, 0).error, WireError::kTruncated);
  EXPECT_EQ(CheckWire<hbmpc_msgs::heartbeat_t>(nullptr, 100).error, WireError::kTruncated);
  const std::vector<uint8_t> bytes = Encode(testing::KnownHeartbeat());
  EXPECT_EQ(CheckWire<hbmpc_msgs::heartbeat_t>(bytes.data(), -1).error, WireError::kTruncated);
}

// Byte offsets of the count fields, worked out from the .lcm layout:
// robot_state_t: hash 8 + six int64 48 + time 8 + awaiting_plan 1 + control_source 1 +
// applied_plan_seq 8 + diverged 1 + source 1 + trusted 1 + three double[3] 72 = 149.
constexpr size_t kRobotStateNqOffset = 149;
// plan_t (KnownPlan, planner "ilqg"): hash 8 + five int64 40 = 48 (planner length); text 52..56
// ("ilqg\0"); interpolation 57; num_knots 58; knot_times 62 + 4 x 8 = 94 (nu).
constexpr size_t kPlanPlannerLengthOffset = 48;
constexpr size_t kPlanNuOffset = 94;
// An empty plan_t (planner "", every count 0): num_knots 54, nu 58, num_feedback_knots 62, nq 66,
// nv 70, na 74, ndx 78, num_gain_knots 82, 86 bytes in all.
constexpr size_t kEmptyPlanNumFeedbackKnotsOffset = 62;
constexpr size_t kEmptyPlanNuOffset = 58;
constexpr size_t kEmptyPlanNumGainKnotsOffset = 82;

hbmpc_msgs::plan_t EmptyPlan() {
  hbmpc_msgs::plan_t plan{};
  plan.planner = "";
  return plan;
}

TEST(WireCheck, HandWorkedOffsetsHoldTheCounts) {
  EXPECT_EQ(GetInt32(Encode(testing::KnownRobotState()), kRobotStateNqOffset), 26);
  const std::vector<uint8_t> plan = Encode(testing::KnownPlan());
  EXPECT_EQ(GetInt32(plan, kPlanPlannerLengthOffset), 5);
  EXPECT_EQ(GetInt32(plan, kPlanNuOffset), 3);
  std::vector<uint8_t> empty = Encode(EmptyPlan());
  ASSERT_EQ(empty.size(), 86u);
  PutInt32(empty, kEmptyPlanNumFeedbackKnotsOffset, 2);
  PutInt32(empty, kEmptyPlanNuOffset, 5);
  PutInt32(empty, kEmptyPlanNumGainKnotsOffset, 1);
  WireCheck why;
  const auto decoded =
      DecodeChecked<hbmpc_msgs::plan_t>(empty.data(), static_cast<int>(empty.size()), &why);
  ASSERT_TRUE(decoded.has_value()) << why.detail;
  EXPECT_EQ(decoded->num_feedback_knots, 2);
  EXPECT_EQ(decoded->nu, 5);
  EXPECT_EQ(decoded->num_gain_knots, 1);
}

TEST(WireCheck, NegativeCountIsRejected) {
  std::vector<uint8_t> bytes = Encode(testing::KnownRobotState());
  PutInt32(bytes, kRobotStateNqOffset, -1);
  const WireCheck check =
      CheckWire<hbmpc_msgs::robot_state_t>(bytes.data(), static_cast<int>(bytes.size()));
  EXPECT_EQ(check.error, WireError::kNegativeCount);
  EXPECT_NE(check.detail.find("qpos"), std::string::npos) << check.detail;
}

TEST(WireCheck, HugeCountIsRejected) {
  std::vector<uint8_t> bytes = Encode(testing::KnownRobotState());
  PutInt32(bytes, kRobotStateNqOffset, INT32_MAX);
  const WireCheck check =
      CheckWire<hbmpc_msgs::robot_state_t>(bytes.data(), static_cast<int>(bytes.size()));
  EXPECT_EQ(check.error, WireError::kCountExceedsRemaining);
  EXPECT_EQ(check.reason, "count_exceeds_remaining");
}

TEST(WireCheck, CountOneTooLargeIsRejected) {
  std::vector<uint8_t> bytes = Encode(testing::KnownPlan());
  PutInt32(bytes, kPlanNuOffset, 4);  // actions[4][4] needs 32 more bytes than are there
  EXPECT_FALSE(CheckWire<hbmpc_msgs::plan_t>(bytes.data(), static_cast<int>(bytes.size())).ok());
}

TEST(WireCheck, StringLengthsAreChecked) {
  const std::vector<uint8_t> valid = Encode(testing::KnownPlan());
  const auto check = [](std::vector<uint8_t> bytes) {
    return CheckWire<hbmpc_msgs::plan_t>(bytes.data(), static_cast<int>(bytes.size())).error;
  };
  std::vector<uint8_t> bytes = valid;
  PutInt32(bytes, kPlanPlannerLengthOffset, INT32_MAX);
  EXPECT_EQ(check(bytes), WireError::kCountExceedsRemaining);
  PutInt32(bytes, kPlanPlannerLengthOffset, -2);
  EXPECT_EQ(check(bytes), WireError::kNegativeCount);
  PutInt32(bytes, kPlanPlannerLengthOffset, 0);  // no room for the terminator
  EXPECT_EQ(check(bytes), WireError::kBadString);
  bytes = valid;
  bytes[kPlanPlannerLengthOffset + 4 + 4] = 'x';  // the terminator of "ilqg"
  EXPECT_EQ(check(bytes), WireError::kBadString);
  bytes = valid;
  bytes[kPlanPlannerLengthOffset + 4 + 1] = 0;  // "i\0qg": re-encoding would be shorter
  EXPECT_EQ(check(bytes), WireError::kBadString);
}

// The rows of a 2-D or 3-D array cost the decoder a vector each even when they hold no bytes.
TEST(WireCheck, OuterCountOverEmptyRowsIsRejected) {
  std::vector<uint8_t> bytes = Encode(EmptyPlan());
  ASSERT_TRUE(CheckWire<hbmpc_msgs::plan_t>(bytes.data(), static_cast<int>(bytes.size())).ok());
  PutInt32(bytes, kEmptyPlanNumFeedbackKnotsOffset, 3);  // three empty rows: legitimate
  EXPECT_TRUE(CheckWire<hbmpc_msgs::plan_t>(bytes.data(), static_cast<int>(bytes.size())).ok());
  PutInt32(bytes, kEmptyPlanNumFeedbackKnotsOffset, INT32_MAX);
  const WireCheck check =
      CheckWire<hbmpc_msgs::plan_t>(bytes.data(), static_cast<int>(bytes.size()));
  EXPECT_EQ(check.error, WireError::kTooManyRows) << check.detail;
  EXPECT_NE(check.detail.find("qpos_ref"), std::string::npos) << check.detail;
}

TEST(WireCheck, MiddleCountOverEmptyRowsIsRejected) {
  std::vector<uint8_t> bytes = Encode(EmptyPlan());
  PutInt32(bytes, kEmptyPlanNumFeedbackKnotsOffset, 1);
  PutInt32(bytes, kEmptyPlanNumGainKnotsOffset, 1);
  PutInt32(bytes, kEmptyPlanNuOffset, INT32_MAX);  // gains[1][nu][0]; actions[0][nu] is empty
  const WireCheck check =
      CheckWire<hbmpc_msgs::plan_t>(bytes.data(), static_cast<int>(bytes.size()));
  EXPECT_EQ(check.error, WireError::kTooManyRows) << check.detail;
  EXPECT_NE(check.detail.find("gains"), std::string::npos) << check.detail;
}

TEST(WireCheck, StringArrayCountIsBoundedByTheirMinimumSize) {
  hbmpc_msgs::episode_command_t command = testing::KnownEpisodeCommand();
  std::vector<uint8_t> bytes = Encode(command);
  // num_params sits right before the first name: 4 bytes + the two names and two doubles after it.
  const size_t tail =
      (4 + command.param_names[0].size() + 1) + (4 + command.param_names[1].size() + 1) + 16;
  const size_t offset = bytes.size() - tail - 4;
  ASSERT_EQ(GetInt32(bytes, offset), 2);
  PutInt32(bytes, offset, 1 << 30);
  EXPECT_EQ(
      CheckWire<hbmpc_msgs::episode_command_t>(bytes.data(), static_cast<int>(bytes.size())).error,
      WireError::kCountExceedsRemaining);
}

// Runs in a child whose address space is capped at 256 MiB above its current size.
constexpr size_t kHeadroom = size_t{256} << 20;

std::vector<uint8_t> HostileRobotState() {
  std::vector<uint8_t> bytes = Encode(testing::KnownRobotState());
  PutInt32(bytes, kRobotStateNqOffset, INT32_MAX);
  return bytes;
}

std::vector<uint8_t> HostileEmptyRowsPlan() {
  std::vector<uint8_t> bytes = Encode(EmptyPlan());
  PutInt32(bytes, kEmptyPlanNumFeedbackKnotsOffset, INT32_MAX);
  return bytes;
}

// The control: lcm-gen's decode of these bytes really does try to allocate gigabytes.
TEST(WireCheckDeathTest, PlainDecodeOfHugeCountsExhaustsAMemoryLimit) {
  EXPECT_EXIT(
      {
        if (!testing::LimitAddressSpace(kHeadroom)) std::_Exit(3);
        const std::vector<uint8_t> state = HostileRobotState();
        const std::vector<uint8_t> plan = HostileEmptyRowsPlan();
        int bad_allocs = 0;
        try {
          hbmpc_msgs::robot_state_t m;
          m.decode(state.data(), 0, static_cast<int>(state.size()));
        } catch (const std::bad_alloc&) {
          ++bad_allocs;
        }
        try {
          hbmpc_msgs::plan_t m;
          m.decode(plan.data(), 0, static_cast<int>(plan.size()));
        } catch (const std::bad_alloc&) {
          ++bad_allocs;
        }
        std::_Exit(bad_allocs == 2 ? 0 : 1);
      },
      ::testing::ExitedWithCode(0), "");
}

TEST(WireCheckDeathTest, CheckedDecodeOfHugeCountsStaysWithinAMemoryLimit) {
  EXPECT_EXIT(
      {
        if (!testing::LimitAddressSpace(kHeadroom)) std::_Exit(3);
        const std::vector<uint8_t> state = HostileRobotState();
        const std::vector<uint8_t> plan = HostileEmptyRowsPlan();
        WireCheck why_state;
        WireCheck why_plan;
        const bool state_rejected = !DecodeChecked<hbmpc_msgs::robot_state_t>(
            state.data(), static_cast<int>(state.size()), &why_state);
        const bool plan_rejected = !DecodeChecked<hbmpc_msgs::plan_t>(
            plan.data(), static_cast<int>(plan.size()), &why_plan);
        const bool by_check = why_state.error == WireError::kCountExceedsRemaining &&
                              why_plan.error == WireError::kTooManyRows;
        std::_Exit(state_rejected && plan_rejected && by_check ? 0 : 1);
      },
      ::testing::ExitedWithCode(0), "");
}

// A stand-in type whose decode fails, to show DecodeChecked contains it.
struct ThrowingMessage {
  static int64_t getHash() { return 0x0102030405060708LL; }
  int64_t utime = 0;
  int decode(const void*, int, int) { throw std::runtime_error("boom"); }
};
struct RefusingMessage {
  static int64_t getHash() { return 0x0102030405060708LL; }
  int decode(const void*, int, int) { return -1; }
};

}  // namespace

inline constexpr WireField kOneByteFields[] = {{"b", WireType::kInt8, 0, {}}};
template <>
struct WireSchemaOf<ThrowingMessage> {
  static constexpr WireSchema kSchema = {"test.throwing", 0x0102030405060708LL, kOneByteFields, 1};
};
template <>
struct WireSchemaOf<RefusingMessage> {
  static constexpr WireSchema kSchema = {"test.refusing", 0x0102030405060708LL, kOneByteFields, 1};
};

namespace {

TEST(DecodeChecked, ContainsDecodeFailures) {
  const uint8_t bytes[9] = {1, 2, 3, 4, 5, 6, 7, 8, 42};
  ASSERT_TRUE(CheckWire<ThrowingMessage>(bytes, 9).ok());
  WireCheck why;
  EXPECT_FALSE(DecodeChecked<ThrowingMessage>(bytes, 9, &why).has_value());
  EXPECT_EQ(why.error, WireError::kDecodeFailed);
  EXPECT_EQ(why.reason, "decode_failed");
  EXPECT_NE(why.detail.find("boom"), std::string::npos);
  EXPECT_FALSE(DecodeChecked<RefusingMessage>(bytes, 9, &why).has_value());
  EXPECT_EQ(why.error, WireError::kDecodeFailed);
  EXPECT_FALSE(DecodeChecked<RefusingMessage>(bytes, 9, nullptr).has_value());
}

TEST(WireErrorName, NamesAreStable) {
  EXPECT_EQ(WireErrorName(WireError::kOk), "ok");
  EXPECT_EQ(WireErrorName(WireError::kTruncated), "truncated");
  EXPECT_EQ(WireErrorName(WireError::kFingerprintMismatch), "fingerprint_mismatch");
  EXPECT_EQ(WireErrorName(WireError::kSchemaMismatch), "schema_mismatch");
  EXPECT_EQ(WireErrorName(WireError::kNegativeCount), "negative_count");
  EXPECT_EQ(WireErrorName(WireError::kCountExceedsRemaining), "count_exceeds_remaining");
  EXPECT_EQ(WireErrorName(WireError::kTooManyRows), "too_many_rows");
  EXPECT_EQ(WireErrorName(WireError::kBadString), "bad_string");
  EXPECT_EQ(WireErrorName(WireError::kTrailingBytes), "trailing_bytes");
  EXPECT_EQ(WireErrorName(WireError::kDecodeFailed), "decode_failed");
}

}  // namespace
}  // namespace hbmpc::wire
