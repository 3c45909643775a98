#pragma once
// A heartbeat's named counter (0 when the process did not report it).

#include <cstdint>
#include <string>

#include "hbmpc_msgs/heartbeat_t.hpp"

namespace hbmpc::testing {

inline int64_t Counter(const hbmpc_msgs::heartbeat_t& h, const std::string& name) {
  for (int i = 0; i < h.num_counters; ++i) {
    if (h.counter_names[i] == name) return h.counter_values[i];
  }
  return 0;
}

}  // namespace hbmpc::testing
