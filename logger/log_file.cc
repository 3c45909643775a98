#include "logger/log_file.h"

#include <cerrno>
#include <cstring>
#include <fstream>
#include <iterator>

namespace hbmpc::logger {
namespace {

constexpr size_t kHeaderBytes = 4 + 8 + 8 + 4 + 4;

uint64_t BigEndian(const uint8_t* p, int n) {
  uint64_t v = 0;
  for (int i = 0; i < n; ++i) v = (v << 8) | p[i];
  return v;
}

bool SyncAt(const std::vector<uint8_t>& b, size_t at) {
  return at + 4 <= b.size() && BigEndian(&b[at], 4) == kLcmLogSync;
}

}  // namespace

std::vector<RawEvent> ParseLog(const std::vector<uint8_t>& bytes, LogFileVerdict* verdict) {
  std::vector<RawEvent> events;
  verdict->file_bytes = static_cast<int64_t>(bytes.size());
  size_t at = 0;
  while (at < bytes.size()) {
    if (!SyncAt(bytes, at)) {
      // Resynchronise on the next sync word; what lies before it is corruption (or, when no sync
      // word follows, a torn tail).
      size_t next = at + 1;
      while (next < bytes.size() && !SyncAt(bytes, next)) ++next;
      if (next >= bytes.size()) {
        verdict->truncated_tail_bytes += static_cast<int64_t>(bytes.size() - at);
        break;
      }
      verdict->skipped_bytes += static_cast<int64_t>(next - at);
      at = next;
      continue;
    }
    const size_t left = bytes.size() - at;
    if (left < kHeaderBytes) {
      verdict->truncated_tail_bytes += static_cast<int64_t>(left);
      break;
    }
    const uint8_t* h = &bytes[at];
    const auto channel_len = static_cast<int32_t>(BigEndian(h + 20, 4));
    const auto data_len = static_cast<int32_t>(BigEndian(h + 24, 4));
    if (channel_len <= 0 || channel_len >= kMaxChannelLength || data_len < 0) {
      ++verdict->bad_headers;
      verdict->skipped_bytes += 1;
      at += 1;  // look for the next sync word after this one
      continue;
    }
    const size_t body = static_cast<size_t>(channel_len) + static_cast<size_t>(data_len);
    if (body > left - kHeaderBytes) {
      // Either the last event was cut off, or a corrupt header claims more than the file holds.
      size_t next = at + 1;
      while (next < bytes.size() && !SyncAt(bytes, next)) ++next;
      if (next >= bytes.size()) {
        verdict->truncated_tail_bytes += static_cast<int64_t>(left);
        break;
      }
      ++verdict->bad_headers;
      verdict->skipped_bytes += static_cast<int64_t>(next - at);
      at = next;
      continue;
    }
    RawEvent e;
    e.eventnum = static_cast<int64_t>(BigEndian(h + 4, 8));
    e.timestamp = static_cast<int64_t>(BigEndian(h + 12, 8));
    const uint8_t* c = h + kHeaderBytes;
    e.channel.assign(reinterpret_cast<const char*>(c), static_cast<size_t>(channel_len));
    e.data.assign(c + channel_len, c + channel_len + data_len);
    events.push_back(std::move(e));
    at += kHeaderBytes + body;
  }
  return events;
}

std::vector<RawEvent> ReadLogFile(const std::string& path, LogFileVerdict* verdict) {
  *verdict = LogFileVerdict{};
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    verdict->error = "cannot open " + path + ": " + std::strerror(errno);
    return {};
  }
  std::vector<uint8_t> bytes((std::istreambuf_iterator<char>(in)),
                             std::istreambuf_iterator<char>());
  if (in.bad()) {
    verdict->error = "cannot read " + path;
    return {};
  }
  verdict->opened = true;
  return ParseLog(bytes, verdict);
}

}  // namespace hbmpc::logger
