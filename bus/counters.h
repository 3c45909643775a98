#pragma once
// Named monotonic counters (messages received, rejected by reason, fallback steps, ...). They are
// published in heartbeats so that every rejection is visible on the bus and in logs.

#include <cstdint>
#include <map>
#include <string>

#include "hbmpc_msgs/heartbeat_t.hpp"

namespace hbmpc::bus {

class Counters {
 public:
  void Increment(const std::string& name, int64_t by = 1) { values_[name] += by; }
  int64_t Get(const std::string& name) const {
    const auto it = values_.find(name);
    return it == values_.end() ? 0 : it->second;
  }
  const std::map<std::string, int64_t>& values() const { return values_; }
  void Fill(hbmpc_msgs::heartbeat_t* msg) const;

 private:
  std::map<std::string, int64_t> values_;  // ordered: heartbeats list counters stably
};

}  // namespace hbmpc::bus
