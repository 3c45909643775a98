#pragma once
// The checks every consumer of robot_sensors_t runs (the state estimator, the logger) before
// trusting a sensor message: the model it came from, its sizes against the receiver's model, finite
// numbers, a unit orientation and a known noise tag.

#include <mujoco/mujoco.h>

#include <cstdint>
#include <string>

#include "hbmpc_msgs/robot_sensors_t.hpp"
#include "sensors/sensors.h"

namespace hbmpc::state {

// Names are stable: they become counter names ("sensors_rejected_" + name).
enum class SensorsRejection { kNone, kWrongModel, kWrongSize, kNonFinite, kBadValue };
const char* RejectionName(SensorsRejection r);

struct SensorsCheck {
  SensorsRejection rejection = SensorsRejection::kNone;
  std::string detail;  // which field, what was expected
  bool ok() const { return rejection == SensorsRejection::kNone; }
};

// layout: sensors::MakeLayout of the receiver's model m (made once, not per message).
SensorsCheck CheckSensors(const hbmpc_msgs::robot_sensors_t& msg, const mjModel* m,
                          const sensors::SensorLayout& layout, int64_t fingerprint);

}  // namespace hbmpc::state
