#pragma once
// disturbance_t from a started disturbance, and the check a receiver runs on one.

#include <cstdint>
#include <string>

#include "disturbances/schedule.h"
#include "hbmpc_msgs/disturbance_t.hpp"

namespace hbmpc::disturbances {

// The message sim_server publishes when `d` starts; utime is round(start_time * 1e6).
hbmpc_msgs::disturbance_t ToMessage(const Disturbance& d, int64_t seq, int64_t episode_id);

// Empty when the (wire-checked, decoded) message is consistent; else why not ("kind 7 is neither
// PUSH nor KICK", "force[1] is not finite", ...).
std::string CheckMessage(const hbmpc_msgs::disturbance_t& m);

}  // namespace hbmpc::disturbances
