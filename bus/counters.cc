#include "bus/counters.h"

namespace hbmpc::bus {

void Counters::Fill(hbmpc_msgs::heartbeat_t* msg) const {
  msg->num_counters = static_cast<int32_t>(values_.size());
  msg->counter_names.clear();
  msg->counter_values.clear();
  for (const auto& [name, value] : values_) {
    msg->counter_names.push_back(name);
    msg->counter_values.push_back(value);
  }
}

}  // namespace hbmpc::bus
