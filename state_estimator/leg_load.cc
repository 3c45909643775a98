#include "state_estimator/leg_load.h"

#include <Eigen/Cholesky>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace hbmpc::state_estimator {

LegLoad::LegLoad(const mjModel* m, const RobotLayout& layout)
    : m_(m), layout_(layout), d_(model::MakeData(m)), jacp_(3 * m->nv), bias_(m->nv) {
  for (int a = 0; a < m->nu; ++a) {
    if (m->actuator_gaintype[a] != mjGAIN_FIXED || m->actuator_biastype[a] != mjBIAS_AFFINE ||
        m->actuator_dyntype[a] != mjDYN_NONE) {
      throw std::runtime_error(std::string("state estimator: actuator '") +
                               mj_id2name(m, mjOBJ_ACTUATOR, a) +
                               "' is not a position servo (fixed gain, affine bias, no dynamics): "
                               "its torque cannot be told from ctrl and the encoders");
    }
  }
  // The encoders between each foot and the base: the joints of the foot body and its ancestors.
  for (int f = 0; f < 2; ++f) {
    for (int b = m->site_bodyid[layout.foot_sites[f]]; b != layout.base_body && b > 0;
         b = m->body_parentid[b]) {
      for (int i = 0; i < static_cast<int>(layout.joint_dof.size()); ++i) {
        const int dof = layout.joint_dof[i];
        if (m->dof_bodyid[dof] == b) leg_encoders_[f].push_back(i);
      }
    }
  }
  const int root = m->body_rootid[layout.base_body];
  double mass = 0;
  for (int b = 0; b < m->nbody; ++b) {
    if (m->body_rootid[b] == root) mass += m->body_mass[b];
  }
  weight_ = mass * std::sqrt(m->opt.gravity[0] * m->opt.gravity[0] +
                             m->opt.gravity[1] * m->opt.gravity[1] +
                             m->opt.gravity[2] * m->opt.gravity[2]);
  mju_zero(d_->qpos + layout.base_qpos, 3);
}

std::array<Eigen::Vector3d, 2> LegLoad::Forces(const std::vector<double>& joint_pos,
                                               const std::vector<double>& joint_vel,
                                               const std::vector<double>& ctrl,
                                               const Eigen::Matrix3d& base_rotation) {
  const Eigen::Quaterniond q(base_rotation);
  double* quat = d_->qpos + layout_.base_qpos + 3;
  quat[0] = q.w();
  quat[1] = q.x();
  quat[2] = q.y();
  quat[3] = q.z();
  const int nj = static_cast<int>(layout_.joint_qpos.size());
  for (int i = 0; i < nj; ++i) d_->qpos[layout_.joint_qpos[i]] = joint_pos[i];
  mju_zero(d_->qvel, m_->nv);  // gravity alone: the legs' own dynamics are left out
  mj_kinematics(m_, d_.get());
  mj_comPos(m_, d_.get());
  mj_rne(m_, d_.get(), 0, bias_.data());

  std::array<Eigen::Vector3d, 2> forces;
  for (int f = 0; f < 2; ++f) {
    const std::vector<int>& leg = leg_encoders_[f];
    mj_jacSite(m_, d_.get(), jacp_.data(), nullptr, layout_.foot_sites[f]);
    Eigen::MatrixXd jt(leg.size(), 3);
    Eigen::VectorXd residual(leg.size());
    for (size_t k = 0; k < leg.size(); ++k) {
      const int i = leg[k];  // encoder i drives actuator i
      const int dof = layout_.joint_dof[i];
      for (int r = 0; r < 3; ++r) jt(k, r) = jacp_[r * m_->nv + dof];
      double c = ctrl[i];
      if (m_->actuator_ctrllimited[i]) {
        c = std::clamp(c, m_->actuator_ctrlrange[2 * i], m_->actuator_ctrlrange[2 * i + 1]);
      }
      const double* gain = m_->actuator_gainprm + mjNGAIN * i;
      const double* bias = m_->actuator_biasprm + mjNBIAS * i;
      double tau = gain[0] * c + bias[0] + bias[1] * joint_pos[i] + bias[2] * joint_vel[i];
      if (m_->actuator_forcelimited[i]) {
        tau = std::clamp(tau, m_->actuator_forcerange[2 * i], m_->actuator_forcerange[2 * i + 1]);
      }
      tau = tau * m_->actuator_gear[6 * i] - m_->dof_damping[dof] * joint_vel[i];
      residual[k] = bias_[dof] - tau;
    }
    // Least squares over the leg's joints (five for three force components).
    const Eigen::Matrix3d normal = jt.transpose() * jt;
    forces[f] = normal.ldlt().solve(jt.transpose() * residual);
  }
  return forces;
}

}  // namespace hbmpc::state_estimator
