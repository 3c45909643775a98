#pragma once
// Periodic liveness messages: a process that stops publishing them for longer than its declared
// period is presumed dead by its peers.

#include <string>

#include "bus/bus.h"
#include "hbmpc_msgs/heartbeat_t.hpp"

namespace hbmpc::bus {

class Heartbeat {
 public:
  Heartbeat(Bus* bus, std::string channel, std::string process, double period_s,
            int64_t model_fingerprint);

  // Publishes when a period has passed since the last heartbeat (or state changed).
  void Tick(int8_t state, const std::string& detail);
  // Publishes now.
  void Publish(int8_t state, const std::string& detail);

 private:
  Bus* bus_;
  std::string channel_;
  std::string process_;
  double period_s_;
  int64_t model_fingerprint_;
  double last_s_ = -1e300;
  int8_t last_state_ = -1;
};

}  // namespace hbmpc::bus
