#pragma once
// The physics part of a received robot_state_t as the state a planner plans from.

#include "hbmpc_msgs/robot_state_t.hpp"
#include "mpc_server/planner.h"

namespace hbmpc::mpc_server {

// msg must have passed state::CheckState against the planner's model.
void FromStateMessage(const hbmpc_msgs::robot_state_t& msg, PlannerState* out);

}  // namespace hbmpc::mpc_server
