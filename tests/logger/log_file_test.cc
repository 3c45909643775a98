// The log reader against files written by lcm::LogFile itself, cut at every byte, empty, random and
// hostile; the gate and the check's verdicts on them.

#include "logger/log_file.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "logger/check.h"
#include "logger/decoded_log.h"
#include "tests/logger/raw_event.h"

namespace hbmpc::logger {
namespace {

using testing::ReadBytes;
using testing::WriteBytes;

std::string TempPath(const std::string& name) {
  return (std::filesystem::temp_directory_path() /
          ("log_file_test_" + std::to_string(getpid()) + "_" + name))
      .string();
}

// Three heartbeats written by LCM's own writer.
std::string WriteHeartbeatLog(const std::string& name,
                              std::vector<std::vector<uint8_t>>* payloads) {
  const std::string path = TempPath(name);
  std::vector<RawEvent> events;
  for (int i = 0; i < 3; ++i) {
    hbmpc_msgs::heartbeat_t hb{};
    hb.seq = i;
    hb.process = "proc" + std::to_string(i);
    hb.detail = std::string(static_cast<size_t>(10 * i), 'x');
    events.push_back(testing::Event("HBMPC_HEARTBEAT", hb, i));
    payloads->push_back(events.back().data);
  }
  testing::WriteLcmLog(path, events);
  return path;
}

TEST(LogFile, ReadsWhatLcmWrote) {
  std::vector<std::vector<uint8_t>> payloads;
  const std::string path = WriteHeartbeatLog("basic", &payloads);
  LogFileVerdict verdict;
  const auto events = ReadLogFile(path, &verdict);
  ASSERT_EQ(events.size(), 3u);
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(events[i].eventnum, i);
    EXPECT_EQ(events[i].timestamp, 1000 + i);
    EXPECT_EQ(events[i].channel, "HBMPC_HEARTBEAT");
    EXPECT_EQ(events[i].data, payloads[i]);
  }
  EXPECT_EQ(verdict.truncated_tail_bytes, 0);
  EXPECT_EQ(verdict.skipped_bytes, 0);
  // Header 28 bytes + channel 15 + payload, per event.
  int64_t expected = 0;
  for (const auto& p : payloads) expected += 28 + 15 + static_cast<int64_t>(p.size());
  EXPECT_EQ(verdict.file_bytes, expected);
  std::filesystem::remove(path);
}

TEST(LogFile, CutAtEveryByteKeepsTheCompleteEvents) {
  std::vector<std::vector<uint8_t>> payloads;
  const std::string path = WriteHeartbeatLog("cut", &payloads);
  const std::vector<uint8_t> bytes = ReadBytes(path);
  std::vector<size_t> ends;  // file offset after each event
  size_t at = 0;
  for (const auto& p : payloads) ends.push_back(at += 28 + 15 + p.size());
  for (size_t len = 0; len <= bytes.size(); ++len) {
    const std::vector<uint8_t> cut(bytes.begin(), bytes.begin() + static_cast<long>(len));
    LogFileVerdict verdict;
    const auto events = ParseLog(cut, &verdict);
    size_t complete = 0;
    while (complete < ends.size() && ends[complete] <= len) ++complete;
    ASSERT_EQ(events.size(), complete) << "cut at " << len;
    const size_t kept = complete ? ends[complete - 1] : 0;
    EXPECT_EQ(verdict.truncated_tail_bytes, static_cast<int64_t>(len - kept)) << "cut at " << len;
  }
  std::filesystem::remove(path);
}

TEST(LogFile, HostileLengthIsATruncationNotAnAllocation) {
  // A header claiming 2 GiB of data in a 40-byte file.
  const std::vector<uint8_t> b = {0xED, 0xA1, 0xDA, 0x01,  // sync
                                  0,    0,    0,    0,    0, 0, 0, 0, 0, 0, 0, 0,
                                  0,    0,    0,    0,     // event number, timestamp
                                  0,    0,    0,    4,     // channel length
                                  0x7F, 0xFF, 0xFF, 0xFF,  // data length
                                  'A',  'B',  'C',  'D',  1, 2, 3, 4, 5, 6, 7, 8};
  LogFileVerdict verdict;
  EXPECT_TRUE(ParseLog(b, &verdict).empty());
  EXPECT_EQ(verdict.truncated_tail_bytes, static_cast<int64_t>(b.size()));
}

TEST(LogGate, EmptyRandomTruncatedAndForeignFilesAreRefusedWithAReason) {
  const bus::Channels channels;
  const std::string empty = TempPath("empty");
  WriteBytes(empty, {});
  EXPECT_NE(UsableProblem(LoadLog(empty, channels), empty, false).find("empty"), std::string::npos);

  const std::string random = TempPath("random");
  WriteBytes(random, testing::RandomBytes(100000, 7));
  EXPECT_NE(UsableProblem(LoadLog(random, channels), random, false).find("not an LCM log"),
            std::string::npos);

  std::vector<std::vector<uint8_t>> payloads;
  const std::string good = WriteHeartbeatLog("good", &payloads);
  const std::string truncated = TempPath("truncated");
  testing::WriteTruncatedCopy(good, truncated, 5);
  const DecodedLog cut = LoadLog(truncated, channels);
  EXPECT_NE(UsableProblem(cut, truncated, false).find("truncated"), std::string::npos);
  EXPECT_EQ(UsableProblem(cut, truncated, true), "");
  EXPECT_EQ(cut.events.size(), 2u);
  EXPECT_FALSE(CheckLog(cut, truncated).ok);

  // Another project's log: valid LCM events whose payloads are no hbmpc type.
  const std::string foreign = TempPath("foreign");
  testing::WriteLcmLog(foreign, testing::ForeignEvents(4));
  const DecodedLog other = LoadLog(foreign, channels);
  EXPECT_EQ(other.unknown_count(), 4);
  EXPECT_NE(UsableProblem(other, foreign, false).find("no hbmpc message"), std::string::npos);
  const CheckResult verdict = CheckLog(other, foreign);
  EXPECT_FALSE(verdict.ok);
  EXPECT_NE(verdict.verdict.find("skipped 4 events of unknown types"), std::string::npos);
  for (const auto& p : {empty, random, good, truncated, foreign}) std::filesystem::remove(p);
}

TEST(LogGate, MissingFileSaysSo) {
  const std::string path = TempPath("does_not_exist");
  EXPECT_NE(UsableProblem(LoadLog(path, {}), path, false).find("cannot open"), std::string::npos);
}

}  // namespace
}  // namespace hbmpc::logger
