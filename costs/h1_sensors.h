#pragma once
// The H1 sensors the task costs read (assets/README.md is the contract), resolved once by name so
// that a residual reads only sensordata, qpos, qvel and ctrl — never mjData.

#include <mujoco/mujoco.h>

namespace hbmpc::costs {

inline constexpr int kAbsent = -1;

// sensor_adr of each sensor; box_pos is kAbsent outside the push scene.
struct H1SensorAddresses {
  int head_pos = kAbsent;
  int torso_zaxis = kAbsent;
  int pelvis_subtreelinvel = kAbsent;
  int left_hand_pos = kAbsent;
  int right_hand_pos = kAbsent;
  int left_foot_pos = kAbsent;
  int right_foot_pos = kAbsent;
  int pelvis_pos = kAbsent;
  int torso_subtreecom = kAbsent;
  int torso_subtreelinvel = kAbsent;
  int pelvis_zaxis = kAbsent;
  int left_foot_zaxis = kAbsent;
  int right_foot_zaxis = kAbsent;
  int torso_xaxis = kAbsent;
  int pelvis_xaxis = kAbsent;
  int left_foot_xaxis = kAbsent;
  int right_foot_xaxis = kAbsent;
  int left_foot_linvel = kAbsent;
  int right_foot_linvel = kAbsent;
  int left_foot_force = kAbsent;
  int right_foot_force = kAbsent;
  int box_pos = kAbsent;
};

// Every sensor above must exist with its documented type and dim 3; box_pos only when need_box.
// Throws std::runtime_error naming each missing or mismatched sensor.
H1SensorAddresses ResolveH1Sensors(const mjModel* m, bool need_box);

// The same sensors as pointers into one step's sensordata (3 entries each).
struct H1Readings {
  const double* head_pos;
  const double* torso_zaxis;
  const double* pelvis_subtreelinvel;
  const double* left_hand_pos;
  const double* right_hand_pos;
  const double* left_foot_pos;
  const double* right_foot_pos;
  const double* pelvis_pos;
  const double* torso_subtreecom;
  const double* torso_subtreelinvel;
  const double* pelvis_zaxis;
  const double* left_foot_zaxis;
  const double* right_foot_zaxis;
  const double* torso_xaxis;
  const double* pelvis_xaxis;
  const double* left_foot_xaxis;
  const double* right_foot_xaxis;
  const double* left_foot_linvel;
  const double* right_foot_linvel;
  // Force between the ankle link (the foot) and the knee, in the foot site's frame: the foot's
  // contact force up to the ankle link's weight and inertia (0.55 kg).
  const double* left_foot_force;
  const double* right_foot_force;
  const double* box_pos;  // nullptr outside the push scene
};

H1Readings ReadH1Sensors(const H1SensorAddresses& adr, const double* sensordata);

}  // namespace hbmpc::costs
