#pragma once
// Test-only: exact sensor readings from a MuJoCo simulation, as the sim's sensors would give them
// with noise off (h4's sensors/ library replaces this). The IMU reads the state a step starts
// from, with that step's controls (mjData.sensordata's convention), the encoders the state after.

#include <mujoco/mujoco.h>

#include <Eigen/Core>
#include <cmath>
#include <cstdint>
#include <vector>

#include "hbmpc_msgs/robot_sensors_t.hpp"
#include "model/fingerprint.h"
#include "state_estimator/estimator.h"
#include "state_estimator/robot_layout.h"

namespace hbmpc::state_estimator::testing {

// The IMU at the imu site of state d (mj_forward and mj_rnePostConstraint already run).
inline void ReadImu(const mjModel* m, const mjData* d, const RobotLayout& l, SensorReading* r) {
  double v[6], a[6];
  mj_objectVelocity(m, d, mjOBJ_SITE, l.imu_site, v, /*flg_local=*/1);
  mj_objectAcceleration(m, d, mjOBJ_SITE, l.imu_site, a, /*flg_local=*/1);
  r->gyro = Eigen::Vector3d(v[0], v[1], v[2]);
  r->accel = Eigen::Vector3d(a[3], a[4], a[5]);
  const double* q = d->site_xmat + 9 * l.imu_site;
  Eigen::Matrix3d rot;
  rot << q[0], q[1], q[2], q[3], q[4], q[5], q[6], q[7], q[8];
  r->orientation = Eigen::Quaterniond(rot);
}

inline void ReadEncoders(const mjModel* m, const mjData* d, const RobotLayout& l,
                         SensorReading* r) {
  r->joint_pos.clear();
  r->joint_vel.clear();
  for (size_t i = 0; i < l.joint_qpos.size(); ++i) {
    r->joint_pos.push_back(d->qpos[l.joint_qpos[i]]);
    r->joint_vel.push_back(d->qvel[l.joint_dof[i]]);
  }
  r->ctrl.assign(d->ctrl, d->ctrl + m->nu);
  r->object_qpos.clear();
  r->object_qvel.clear();
  for (const auto& s : l.object_qpos) {
    for (int k = 0; k < s.size; ++k) r->object_qpos.push_back(d->qpos[s.adr + k]);
  }
  for (const auto& s : l.object_dof) {
    for (int k = 0; k < s.size; ++k) r->object_qvel.push_back(d->qvel[s.adr + k]);
  }
}

// One physics step under the controls already in d->ctrl; returns the reading of the step.
inline SensorReading Step(const mjModel* m, mjData* d, const RobotLayout& l) {
  SensorReading r;
  mj_forward(m, d);
  mj_rnePostConstraint(m, d);
  ReadImu(m, d, l, &r);
  mj_step(m, d);
  ReadEncoders(m, d, l, &r);
  return r;
}

// The reading of the state d is in now (for an initialisation: the IMU at d itself).
inline SensorReading Now(const mjModel* m, mjData* d, const RobotLayout& l) {
  SensorReading r;
  mj_forward(m, d);
  mj_rnePostConstraint(m, d);
  ReadImu(m, d, l, &r);
  ReadEncoders(m, d, l, &r);
  return r;
}

// Whether the sole geom touches the floor in d's contacts.
inline bool SoleOnFloor(const mjModel* m, const mjData* d, int sole, int floor) {
  for (int i = 0; i < d->ncon; ++i) {
    const mjContact& c = d->contact[i];
    if ((c.geom1 == sole && c.geom2 == floor) || (c.geom2 == sole && c.geom1 == floor)) {
      return true;
    }
  }
  (void)m;
  return false;
}

// A reading as the sensors message that carries it (noise off; no objects, no mocap unless the
// model has them: zeros then).
inline hbmpc_msgs::robot_sensors_t ToMessage(const mjModel* m, const mjData* d,
                                             const RobotLayout& l, const SensorReading& r,
                                             int64_t episode_id, int64_t physics_step,
                                             int64_t state_seq, bool awaiting_plan) {
  hbmpc_msgs::robot_sensors_t msg{};
  msg.utime = std::llround(d->time * 1e6);
  msg.seq = physics_step;
  msg.model_fingerprint = model::InterfaceFingerprint(m);
  msg.episode_id = episode_id;
  msg.physics_step = physics_step;
  msg.state_seq = state_seq;
  msg.awaiting_plan = awaiting_plan;
  msg.num_joints = static_cast<int32_t>(r.joint_pos.size());
  msg.joint_pos = r.joint_pos;
  msg.joint_vel = r.joint_vel;
  for (int k = 0; k < 3; ++k) {
    msg.gyro[k] = r.gyro[k];
    msg.accelerometer[k] = r.accel[k];
  }
  msg.has_orientation = true;
  msg.orientation[0] = r.orientation.w();
  msg.orientation[1] = r.orientation.x();
  msg.orientation[2] = r.orientation.y();
  msg.orientation[3] = r.orientation.z();
  msg.nu = m->nu;
  msg.ctrl.assign(d->ctrl, d->ctrl + m->nu);
  msg.num_object_qpos = static_cast<int32_t>(r.object_qpos.size());
  msg.object_qpos = r.object_qpos;
  msg.num_object_qvel = static_cast<int32_t>(r.object_qvel.size());
  msg.object_qvel = r.object_qvel;
  msg.nmocap = m->nmocap;
  for (int i = 0; i < m->nmocap; ++i) {
    msg.mocap_pos.emplace_back(d->mocap_pos + 3 * i, d->mocap_pos + 3 * i + 3);
    msg.mocap_quat.emplace_back(d->mocap_quat + 4 * i, d->mocap_quat + 4 * i + 4);
  }
  msg.noise = hbmpc_msgs::robot_sensors_t::NOISE_OFF;
  (void)l;
  return msg;
}

}  // namespace hbmpc::state_estimator::testing
