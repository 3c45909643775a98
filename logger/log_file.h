#pragma once
// Reads LCM log files (the format lcm-logger, lcm::LogFile and lcm-logplayer share) without
// trusting them: every length is checked against what the file still holds before anything is
// allocated, so an empty, truncated or random file yields a verdict instead of a crash or a
// gigabyte allocation. Writing goes through lcm::LogFile itself (see recorder.h).
//
// One event on disk, big-endian: sync word 0xEDA1DA01, int64 event number, int64 timestamp (us),
// int32 channel length, int32 data length, the channel (no NUL), the data.

#include <cstdint>
#include <string>
#include <vector>

namespace hbmpc::logger {

inline constexpr uint32_t kLcmLogSync = 0xEDA1DA01u;
// lcm-logger refuses channels this long or longer; a longer one means the header is garbage.
inline constexpr int32_t kMaxChannelLength = 1000;

struct RawEvent {
  int64_t eventnum = 0;
  int64_t timestamp = 0;  // microseconds since the Unix epoch, when the logger received it
  std::string channel;
  std::vector<uint8_t> data;
};

// What reading the whole file found besides its events.
struct LogFileVerdict {
  bool opened = false;
  int64_t file_bytes = 0;
  // Bytes after the last complete event that do not form one (a crash mid-write leaves these).
  int64_t truncated_tail_bytes = 0;
  // Bytes skipped looking for the next sync word (corruption inside the file).
  int64_t skipped_bytes = 0;
  // Headers whose lengths are impossible (negative, channel too long, beyond the end of the file).
  int64_t bad_headers = 0;
  std::string error;  // set when the file could not be opened or read
};

// Reads every complete event of the log in file order.
std::vector<RawEvent> ReadLogFile(const std::string& path, LogFileVerdict* verdict);

// The same, from bytes already in memory (tests, and the file reader itself).
std::vector<RawEvent> ParseLog(const std::vector<uint8_t>& bytes, LogFileVerdict* verdict);

}  // namespace hbmpc::logger
