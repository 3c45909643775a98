#pragma once
// Logs a warning per key at most once per interval, saying how many were suppressed meanwhile, so
// that a flood of bad messages cannot flood the log (every one is still counted in Counters).

#include <spdlog/spdlog.h>

#include <map>
#include <string>

#include "bus/clock.h"

namespace hbmpc::bus {

class RateLimitedLog {
 public:
  explicit RateLimitedLog(double interval_s = 1.0) : interval_s_(interval_s) {}

  void Warn(const std::string& key, const std::string& message) {
    Entry& e = entries_[key];
    const double now = MonotonicSeconds();
    if (e.last_s >= 0 && now - e.last_s < interval_s_) {
      ++e.suppressed;
      return;
    }
    if (e.suppressed > 0) {
      spdlog::warn("{} ({} more like it since the last report)", message, e.suppressed);
    } else {
      spdlog::warn("{}", message);
    }
    e.last_s = now;
    e.suppressed = 0;
  }

 private:
  struct Entry {
    double last_s = -1;
    long suppressed = 0;
  };
  double interval_s_;
  std::map<std::string, Entry> entries_;
};

}  // namespace hbmpc::bus
