#pragma once
// A model's interface fingerprint: a 64-bit hash of what a message exchanged about the model
// depends on — sizes, joint and actuator layout and names, control ranges, sensors, mocap bodies.
// Two models with equal fingerprints can exchange states and plans; physics options (timestep,
// contacts) do not enter, so a planner may use a cheaper copy of the sim's model.

#include <mujoco/mujoco.h>

#include <cstdint>

namespace hbmpc::model {

int64_t InterfaceFingerprint(const mjModel* m);

}  // namespace hbmpc::model
