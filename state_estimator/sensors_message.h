#pragma once
// robot_sensors_t against the estimator's model, before anything of it is trusted: the model it
// came from, every size, finite numbers, a unit orientation. The estimator's own check until the
// sim side's (issue 20, part 1) lands; its rejection names become counters
// ("sensors_rejected_" + name). And the message as the estimator's SensorReading.

#include <mujoco/mujoco.h>

#include <cstdint>
#include <string>

#include "hbmpc_msgs/robot_sensors_t.hpp"
#include "state_estimator/estimator.h"
#include "state_estimator/robot_layout.h"

namespace hbmpc::state_estimator {

enum class SensorsRejection { kNone, kWrongModel, kWrongSize, kNonFinite, kBadOrientation };
const char* RejectionName(SensorsRejection r);

struct SensorsCheck {
  SensorsRejection rejection = SensorsRejection::kNone;
  std::string detail;  // which field, what was expected
  bool ok() const { return rejection == SensorsRejection::kNone; }
};

SensorsCheck CheckSensors(const hbmpc_msgs::robot_sensors_t& msg, const mjModel* m,
                          const RobotLayout& layout, int64_t fingerprint);

// A checked message as the estimator reads it (reuses r's storage).
void ToReading(const hbmpc_msgs::robot_sensors_t& msg, SensorReading* r);

}  // namespace hbmpc::state_estimator
