#pragma once
// The checks every consumer of robot_state_t runs (planner, task manager, logger) before trusting a
// state: the model it came from, its sizes against the receiver's model, and finite numbers.

#include <mujoco/mujoco.h>

#include <cstdint>
#include <string>

#include "hbmpc_msgs/robot_state_t.hpp"

namespace hbmpc::state {

// Names are stable: they become counter names ("state_rejected_" + name).
// kBadValue: a source that is none of the SOURCE_* constants, or a negative standard deviation.
enum class StateRejection { kNone, kWrongModel, kWrongSize, kNonFinite, kBadValue };
const char* RejectionName(StateRejection r);

struct StateCheck {
  StateRejection rejection = StateRejection::kNone;
  std::string detail;  // which field, what was expected
  bool ok() const { return rejection == StateRejection::kNone; }
};

StateCheck CheckState(const hbmpc_msgs::robot_state_t& msg, const mjModel* m, int64_t fingerprint);

}  // namespace hbmpc::state
