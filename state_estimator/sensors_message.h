#pragma once
// robot_sensors_t as the estimator reads it. The message is checked first by the check every
// consumer of it runs (state/sensors_check.h).

#include "hbmpc_msgs/robot_sensors_t.hpp"
#include "state_estimator/estimator.h"

namespace hbmpc::state_estimator {

// A checked message as the estimator reads it (reuses r's storage).
void ToReading(const hbmpc_msgs::robot_sensors_t& msg, SensorReading* r);

}  // namespace hbmpc::state_estimator
