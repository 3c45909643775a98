#pragma once
// The wall clocks the project uses: CLOCK_REALTIME for timestamps that cross processes (utime of
// commands and heartbeats), CLOCK_MONOTONIC for measuring and pacing within a process.

#include <cstdint>
#include <ctime>

namespace hbmpc::bus {

inline int64_t WallMicros() {
  timespec ts;
  clock_gettime(CLOCK_REALTIME, &ts);
  return static_cast<int64_t>(ts.tv_sec) * 1000000 + ts.tv_nsec / 1000;
}

inline double MonotonicSeconds() {
  timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

}  // namespace hbmpc::bus
