#pragma once
// `logger replay`: publishes a log's events onto a bus with their original spacing (the log's
// receive timestamps) scaled by 1/speed, byte for byte as recorded, so any subscriber — the
// project's own or LCM's tools — sees the run again.

#include <cstdint>
#include <functional>
#include <string>

#include "logger/log_file.h"

namespace hbmpc::logger {

struct ReplayOptions {
  std::string lcm_url;
  double speed = 1.0;  // 0: as fast as possible
};

struct ReplayResult {
  int64_t published = 0;
  int64_t publish_failed = 0;
  double wall_seconds = 0;
};

// Throws std::runtime_error if the bus cannot be opened. Stops early when `stop` holds.
ReplayResult Replay(const std::vector<RawEvent>& events, const ReplayOptions& options,
                    const std::function<bool()>& stop);

}  // namespace hbmpc::logger
