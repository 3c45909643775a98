#pragma once
// Log events and log files built for the logger's tests: message m encoded on channel, with event
// number eventnum and a timestamp that rises with it; files written by LCM's own writer (the format
// under test is LCM's, not ours); and the bad files every reader must refuse.

#include <cstdint>
#include <fstream>
#include <lcm/lcm-cpp.hpp>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "logger/log_file.h"

namespace hbmpc::logger::testing {

template <class T>
RawEvent Event(const std::string& channel, const T& m, int64_t eventnum) {
  RawEvent e;
  e.eventnum = eventnum;
  e.timestamp = 1000 + eventnum;
  e.channel = channel;
  e.data.resize(static_cast<size_t>(m.getEncodedSize()));
  m.encode(e.data.data(), 0, static_cast<int>(e.data.size()));
  return e;
}

// Writes `events` through lcm::LogFile.
inline void WriteLcmLog(const std::string& path, const std::vector<RawEvent>& events) {
  lcm::LogFile file(path, "w");
  if (!file.good()) throw std::runtime_error("cannot write " + path);
  for (const RawEvent& r : events) {
    lcm::LogEvent e;
    e.eventnum = r.eventnum;
    e.timestamp = r.timestamp;
    e.channel = r.channel;
    e.datalen = static_cast<int32_t>(r.data.size());
    e.data = const_cast<uint8_t*>(r.data.data());
    if (file.writeEvent(&e) != 0) throw std::runtime_error("cannot write an event to " + path);
  }
}

inline std::vector<uint8_t> ReadBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

inline void WriteBytes(const std::string& path, const std::vector<uint8_t>& bytes) {
  std::ofstream(path, std::ios::binary)
      .write(reinterpret_cast<const char*>(bytes.data()),
             static_cast<std::streamsize>(bytes.size()));
}

// Seeded noise: a file of random bytes holds no sync word at an event boundary.
inline std::vector<uint8_t> RandomBytes(size_t n, uint32_t seed) {
  std::mt19937 rng(seed);
  std::vector<uint8_t> bytes(n);
  for (auto& x : bytes) x = static_cast<uint8_t>(rng());
  return bytes;
}

// Another project's log: valid LCM events whose payloads are no hbmpc type.
inline std::vector<RawEvent> ForeignEvents(int n) {
  std::vector<RawEvent> events;
  for (int i = 0; i < n; ++i) {
    RawEvent e;
    e.eventnum = i;
    e.timestamp = i;
    e.channel = "POSE";
    e.data = {1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12};
    events.push_back(e);
  }
  return events;
}

// The file at `from` less its last `bytes` bytes, at `to`: a log cut off mid-event, as a crash
// leaves it.
inline void WriteTruncatedCopy(const std::string& from, const std::string& to, size_t bytes) {
  std::vector<uint8_t> b = ReadBytes(from);
  if (b.size() < bytes) throw std::runtime_error(from + " is shorter than the cut");
  b.resize(b.size() - bytes);
  WriteBytes(to, b);
}

}  // namespace hbmpc::logger::testing
