#pragma once
// What a robot's own sensors measure, read from the simulator's mjData after a physics step: joint
// encoders on the actuated joints, the IMU at the model's `imu` site, the controls applied, and the
// rest of the scene (not the robot) as motion capture gives it. Pure: no LCM, no noise (noise.h
// adds it). README.md in this folder gives the definitions and why they are these.

#include <mujoco/mujoco.h>

#include <array>
#include <vector>

#include "hbmpc_msgs/robot_sensors_t.hpp"
#include "model/model.h"

namespace hbmpc::sensors {

// Where each reading comes from in a model. The robot is the bodies in the subtree of `pelvis`;
// every other joint (the Push box's free joint) is the scene's, read as object_qpos/object_qvel.
struct SensorLayout {
  std::vector<int> joint_qpos;   // per actuator (the model's actuator order): its joint's qpos
  std::vector<int> joint_dof;    // ... and dof address
  std::vector<int> object_qpos;  // qpos addresses of the non-robot joints, in the model's order
  std::vector<int> object_dof;   // dof addresses of the same joints
  int imu_site = -1;
  int nu = 0;
  int nmocap = 0;
};

// Throws std::runtime_error naming what is missing: a `pelvis` body, an `imu` site on the robot,
// an actuator that does not drive a hinge or slide joint of the robot.
SensorLayout MakeLayout(const mjModel* m);

// Reads one model's sensors. Keeps a scratch mjData of its own (the sim's data is only read, so a
// run with sensors steps bit for bit as one without) and the IMU's velocity at the last reading,
// which the accelerometer differences.
class SensorReader {
 public:
  // m must outlive the reader; its kinematic tree must not change (a plant does not change it).
  explicit SensorReader(const mjModel* m);

  const SensorLayout& layout() const { return layout_; }

  // The readings of the state in d into *out (every field but seq, publish_wall_utime,
  // model_fingerprint, episode_id, state_seq, awaiting_plan and noise). `stepped`: d is the state
  // after an mj_step from the state of the previous call; false for a state no step led to (a
  // reset), whose accelerometer reads no acceleration, only gravity. Allocates only the first
  // time *out is filled.
  void Read(const mjData* d, bool stepped, hbmpc_msgs::robot_sensors_t* out);

  // The IMU site's linear velocity in world (m/s) at the last reading: what the accelerometer
  // differences.
  const std::array<double, 3>& imu_velocity() const { return last_velocity_; }

 private:
  const mjModel* m_;
  SensorLayout layout_;
  model::DataPtr scratch_;
  std::array<double, 3> last_velocity_ = {0, 0, 0};
  bool has_last_ = false;
};

}  // namespace hbmpc::sensors
