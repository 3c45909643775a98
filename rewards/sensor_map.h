#pragma once
// Where the reward's inputs sit in sensordata, resolved once from the model by sensor name
// (assets/README.md lists them: they are the contract between the model and the rewards), and, for
// Push, where the box sits in qpos. After this, the reward reads only sensordata (and, for the
// score of Push, qpos), so the planner (sensordata of each rollout mj_step) and the task manager
// (sensordata and qpos carried in robot_state_t) evaluate the same function.

#include <mujoco/mujoco.h>

#include <vector>

#include "rewards/task_kind.h"

namespace hbmpc::rewards {

inline constexpr int kNotInModel = -1;

// Addresses into sensordata (mjModel::sensor_adr), kNotInModel when a sensor the task does not
// read is absent.
struct SensorMap {
  int head_pos = kNotInModel;              // framepos of site head, 3
  int torso_zaxis = kNotInModel;           // framezaxis of xbody torso_link, 3
  int pelvis_subtreelinvel = kNotInModel;  // subtreelinvel of pelvis, 3
  int left_hand_pos = kNotInModel;         // framepos of site left_hand, 3
  int box_pos = kNotInModel;               // framepos of xbody box, 3 (push scene only)
  // qpos address of the box's free joint (its position, 3, then its quaternion): HumanoidBench's
  // Push score reads the box from qpos after the step, not from a sensor (push scene only).
  int box_qpos = kNotInModel;
  // One actuatorfrc sensor per actuator, in actuator order, named "<actuator>_force".
  std::vector<int> actuator_force;
  int nsensordata = 0;
  int nq = 0;
  int nu = 0;
};

// Resolves every sensor the task reads, checking each one's type, dimension and (for the force
// sensors) that it measures the actuator its name says. Stand/Walk need head_pos, torso_zaxis,
// pelvis_subtreelinvel and all force sensors; Push needs left_hand_pos, box_pos and a body `box`
// whose only joint is a free joint. Sensors a task does not need are resolved when present.
// Throws std::runtime_error naming every missing or mismatched sensor.
SensorMap ResolveSensors(const mjModel* m, TaskKind kind);

}  // namespace hbmpc::rewards
