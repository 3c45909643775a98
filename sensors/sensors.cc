#include "sensors/sensors.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace hbmpc::sensors {
namespace {

int QposSize(int type) {
  switch (type) {
    case mjJNT_FREE:
      return 7;
    case mjJNT_BALL:
      return 4;
    default:
      return 1;
  }
}

int DofSize(int type) {
  switch (type) {
    case mjJNT_FREE:
      return 6;
    case mjJNT_BALL:
      return 3;
    default:
      return 1;
  }
}

bool InSubtree(const mjModel* m, int body, int root) {
  for (int b = body; b > 0; b = m->body_parentid[b]) {
    if (b == root) return true;
  }
  return root == 0;
}

}  // namespace

SensorLayout MakeLayout(const mjModel* m) {
  SensorLayout layout;
  const int pelvis = mj_name2id(m, mjOBJ_BODY, "pelvis");
  if (pelvis < 0) {
    throw std::runtime_error(
        "sensors: the model has no body 'pelvis' (the robot is the subtree of pelvis)");
  }
  layout.imu_site = mj_name2id(m, mjOBJ_SITE, "imu");
  if (layout.imu_site < 0 || !InSubtree(m, m->site_bodyid[layout.imu_site], pelvis)) {
    throw std::runtime_error("sensors: the model has no site 'imu' on the robot (under pelvis)");
  }
  layout.nu = m->nu;
  layout.nmocap = m->nmocap;
  for (int i = 0; i < m->nu; ++i) {
    const int joint = m->actuator_trntype[i] == mjTRN_JOINT ? m->actuator_trnid[2 * i] : -1;
    const char* name = mj_id2name(m, mjOBJ_ACTUATOR, i);
    if (joint < 0 || (m->jnt_type[joint] != mjJNT_HINGE && m->jnt_type[joint] != mjJNT_SLIDE) ||
        !InSubtree(m, m->jnt_bodyid[joint], pelvis)) {
      throw std::runtime_error("sensors: actuator '" + std::string(name ? name : "?") +
                               "' does not drive a hinge or slide joint of the robot, so it has "
                               "no joint encoder");
    }
    layout.joint_qpos.push_back(m->jnt_qposadr[joint]);
    layout.joint_dof.push_back(m->jnt_dofadr[joint]);
  }
  for (int j = 0; j < m->njnt; ++j) {
    if (InSubtree(m, m->jnt_bodyid[j], pelvis)) continue;
    for (int k = 0; k < QposSize(m->jnt_type[j]); ++k) {
      layout.object_qpos.push_back(m->jnt_qposadr[j] + k);
    }
    for (int k = 0; k < DofSize(m->jnt_type[j]); ++k) {
      layout.object_dof.push_back(m->jnt_dofadr[j] + k);
    }
  }
  return layout;
}

SensorReader::SensorReader(const mjModel* m)
    : m_(m), layout_(MakeLayout(m)), scratch_(model::MakeData(m)) {}

void SensorReader::Read(const mjData* d, bool stepped, hbmpc_msgs::robot_sensors_t* out) {
  // After mj_step, mjData's positions-derived fields (site_xmat, cvel, ...) still describe the
  // state before the step; the sensors read the state after it, so the kinematics are redone on
  // the scratch copy.
  mjData* s = scratch_.get();
  std::copy(d->qpos, d->qpos + m_->nq, s->qpos);
  std::copy(d->qvel, d->qvel + m_->nv, s->qvel);
  mj_kinematics(m_, s);
  mj_comPos(m_, s);
  mj_comVel(m_, s);

  out->utime = std::llround(d->time * 1e6);

  const int n = static_cast<int>(layout_.joint_qpos.size());
  out->num_joints = n;
  out->joint_pos.resize(static_cast<size_t>(n));
  out->joint_vel.resize(static_cast<size_t>(n));
  for (int i = 0; i < n; ++i) {
    out->joint_pos[static_cast<size_t>(i)] = d->qpos[layout_.joint_qpos[static_cast<size_t>(i)]];
    out->joint_vel[static_cast<size_t>(i)] = d->qvel[layout_.joint_dof[static_cast<size_t>(i)]];
  }

  const int site = layout_.imu_site;
  const mjtNum* rot = s->site_xmat + 9 * site;
  mjtNum local[6], world[6];
  mj_objectVelocity(m_, s, mjOBJ_SITE, site, local, 1);
  mj_objectVelocity(m_, s, mjOBJ_SITE, site, world, 0);
  std::copy(local, local + 3, out->gyro);
  // The acceleration integrated during the step that led here: the difference of the site's world
  // velocity over the step, so that v_prev + h (R f + g) is exactly this state's velocity.
  mjtNum accel[3] = {0, 0, 0};
  if (stepped && has_last_) {
    for (int k = 0; k < 3; ++k) accel[k] = (world[3 + k] - last_velocity_[k]) / m_->opt.timestep;
  }
  mjtNum specific[3];
  for (int k = 0; k < 3; ++k) specific[k] = accel[k] - m_->opt.gravity[k];
  mju_mulMatTVec(out->accelerometer, rot, specific, 3, 3);
  for (int k = 0; k < 3; ++k) last_velocity_[k] = world[3 + k];
  has_last_ = true;

  out->has_orientation = 1;
  mju_mat2Quat(out->orientation, rot);

  out->nu = m_->nu;
  out->ctrl.assign(d->ctrl, d->ctrl + m_->nu);

  out->num_object_qpos = static_cast<int32_t>(layout_.object_qpos.size());
  out->object_qpos.resize(layout_.object_qpos.size());
  for (size_t i = 0; i < layout_.object_qpos.size(); ++i) {
    out->object_qpos[i] = d->qpos[layout_.object_qpos[i]];
  }
  out->num_object_qvel = static_cast<int32_t>(layout_.object_dof.size());
  out->object_qvel.resize(layout_.object_dof.size());
  for (size_t i = 0; i < layout_.object_dof.size(); ++i) {
    out->object_qvel[i] = d->qvel[layout_.object_dof[i]];
  }
  out->nmocap = m_->nmocap;
  out->mocap_pos.resize(static_cast<size_t>(m_->nmocap));
  out->mocap_quat.resize(static_cast<size_t>(m_->nmocap));
  for (int i = 0; i < m_->nmocap; ++i) {
    out->mocap_pos[static_cast<size_t>(i)].assign(d->mocap_pos + 3 * i, d->mocap_pos + 3 * i + 3);
    out->mocap_quat[static_cast<size_t>(i)].assign(d->mocap_quat + 4 * i,
                                                   d->mocap_quat + 4 * i + 4);
  }
  out->noise = hbmpc_msgs::robot_sensors_t::NOISE_OFF;
}

}  // namespace hbmpc::sensors
