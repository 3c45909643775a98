// The wire check on a struct with every construct the generator supports (tests/lcmtypes/
// every_construct_t.lcm), including int16_t, byte, float, comma lists and a fixed dimension between
// two variable ones.

#include <gtest/gtest.h>

#include <climits>
#include <fstream>
#include <iterator>

#include "hbmpc_wire_sample/every_construct_t.hpp"
#include "hbmpc_wire_sample/wire_schemas.h"
#include "tests/support/known_messages.h"
#include "wire/lcm_fingerprint.h"
#include "wire/lcm_schema_parser.h"
#include "wire/wire_check.h"

namespace hbmpc::wire {
namespace {

using hbmpc_wire_sample::every_construct_t;
using testing::Encode;

every_construct_t Sample(int8_t n, int64_t m) {
  every_construct_t s{};
  s.a = -2;
  s.b = 300;
  for (int i = 0; i < 4; ++i) s.blob[i] = static_cast<uint8_t>(0xf0 + i);
  s.n = n;
  s.m = m;
  s.grid.assign(static_cast<size_t>(n), std::vector<std::vector<float>>(
                                            2, std::vector<float>(static_cast<size_t>(m), 1.5f)));
  s.flags[0] = 1;
  s.flags[1] = 0;
  for (int i = 0; i < n; ++i) s.names.push_back("name" + std::to_string(i));
  s.shorts.assign(static_cast<size_t>(n), int16_t{-7});
  s.more.assign(static_cast<size_t>(m), int16_t{9});
  s.tail = 0.125;
  return s;
}

// Offsets: hash 8, a 2, b 2, blob 4, n at 16, m at 17..24.
constexpr size_t kNOffset = 16;
constexpr size_t kMOffset = 17;

void PutInt64(std::vector<uint8_t>& bytes, size_t offset, int64_t value) {
  const auto u = static_cast<uint64_t>(value);
  for (int b = 0; b < 8; ++b)
    bytes.at(offset + static_cast<size_t>(b)) = static_cast<uint8_t>(u >> (56 - 8 * b));
}

TEST(WireSample, ParserFingerprintMatchesLcmGen) {
  std::ifstream in(HBMPC_SAMPLE_LCM);
  ASSERT_TRUE(in.good());
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const auto structs = ParseLcm(text, HBMPC_SAMPLE_LCM);
  ASSERT_EQ(structs.size(), 1u);
  EXPECT_EQ(structs[0].members.size(), 11u);
  EXPECT_EQ(LcmFingerprint(structs[0]), every_construct_t::getHash());
  EXPECT_EQ(WireSchemaOf<every_construct_t>::kSchema.fingerprint, every_construct_t::getHash());
  // Rotating the base hash is all lcm-gen adds for structs without nested types.
  const auto base = static_cast<uint64_t>(LcmBaseHash(structs[0]));
  EXPECT_EQ(static_cast<uint64_t>(every_construct_t::getHash()), (base << 1) | (base >> 63));
}

TEST(WireSample, RoundTripsAndRejectsTruncations) {
  const std::vector<uint8_t> bytes = Encode(Sample(3, 2));
  // 8 + 2 + 2 + 4 + 1 + 8 + grid 3*2*2*4 + flags 2 + names 3*(4+6) + shorts 3*2 + more 2*2 + 8
  ASSERT_EQ(bytes.size(), 8u + 2 + 2 + 4 + 1 + 8 + 48 + 2 + 30 + 6 + 4 + 8);
  WireCheck why;
  const auto decoded =
      DecodeChecked<every_construct_t>(bytes.data(), static_cast<int>(bytes.size()), &why);
  ASSERT_TRUE(decoded.has_value()) << why.detail;
  EXPECT_EQ(Encode(*decoded), bytes);
  EXPECT_EQ(decoded->names[2], "name2");
  for (size_t len = 0; len < bytes.size(); ++len) {
    EXPECT_FALSE(CheckWire<every_construct_t>(bytes.data(), static_cast<int>(len)).ok()) << len;
  }
}

TEST(WireSample, EmptyInnerDimensionIsValid) {
  const std::vector<uint8_t> bytes = Encode(Sample(4, 0));
  EXPECT_TRUE(CheckWire<every_construct_t>(bytes.data(), static_cast<int>(bytes.size())).ok());
}

TEST(WireSample, HostileInt64CountIsRejected) {
  std::vector<uint8_t> bytes = Encode(Sample(1, 1));
  PutInt64(bytes, kMOffset, INT64_MAX);
  EXPECT_EQ(CheckWire<every_construct_t>(bytes.data(), static_cast<int>(bytes.size())).error,
            WireError::kCountExceedsRemaining);
  PutInt64(bytes, kMOffset, INT64_MIN);
  EXPECT_EQ(CheckWire<every_construct_t>(bytes.data(), static_cast<int>(bytes.size())).error,
            WireError::kNegativeCount);
}

TEST(WireSample, NegativeInt8CountIsRejected) {
  std::vector<uint8_t> bytes = Encode(Sample(1, 1));
  bytes[kNOffset] = 0xff;  // n = -1
  EXPECT_EQ(CheckWire<every_construct_t>(bytes.data(), static_cast<int>(bytes.size())).error,
            WireError::kNegativeCount);
}

// grid[n][2][m] with m = 0 has 3n rows and no bytes; names[n] then needs 5n bytes.
TEST(WireSample, RowsOfAFixedMiddleDimensionCount) {
  std::vector<uint8_t> bytes = Encode(Sample(0, 0));
  bytes[kNOffset] = 100;
  const WireCheck check =
      CheckWire<every_construct_t>(bytes.data(), static_cast<int>(bytes.size()));
  EXPECT_EQ(check.error, WireError::kTooManyRows) << check.detail;
}

}  // namespace
}  // namespace hbmpc::wire
