#include "state_estimator/leg_kinematics.h"

#include <Eigen/Geometry>

namespace hbmpc::state_estimator {
namespace {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;

Vec3 V(const double* p) { return Vec3(p[0], p[1], p[2]); }
// MuJoCo's xmat is row-major.
Mat3 M(const double* p) {
  return Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(p);
}

}  // namespace

void LegKinematicsResult::PointOnFoot(int f, const Vec3& offset, Vec3* position,
                                      Vec3* velocity) const {
  const Vec3 offset_base = imu_rotation * offset;
  const Vec3 point_base = foot_in_base[f] + offset_base;
  const Vec3 point_velocity_base = foot_joint_linear[f] + foot_joint_angular[f].cross(offset_base);
  *position = foot_in_imu[f] + offset;
  // Relative to the IMU frame, which the joints move and turn too (the torso joint).
  *velocity = imu_rotation.transpose() * (point_velocity_base - imu_joint_linear -
                                          imu_joint_angular.cross(point_base - imu_position));
}

LegKinematics::LegKinematics(const mjModel* m, const RobotLayout& layout)
    : m_(m), layout_(layout), d_(model::MakeData(m)), jacp_(3 * m->nv), jacr_(3 * m->nv) {
  // The base at the origin, unrotated: world coordinates of this data are base coordinates.
  mju_zero(d_->qpos + layout_.base_qpos, 3);
  mju_zero(d_->qpos + layout_.base_qpos + 3, 4);
  d_->qpos[layout_.base_qpos + 3] = 1;
}

LegKinematicsResult LegKinematics::Compute(const std::vector<double>& joint_pos,
                                           const std::vector<double>& joint_vel) {
  const int nj = static_cast<int>(layout_.joint_qpos.size());
  for (int i = 0; i < nj; ++i) d_->qpos[layout_.joint_qpos[i]] = joint_pos[i];
  // Positions and the com-based dof frames mj_jacSite needs; nothing else (no contacts, no
  // dynamics): this runs at every sensor message.
  mj_kinematics(m_, d_.get());
  mj_comPos(m_, d_.get());

  LegKinematicsResult r;
  const int s = layout_.imu_site;
  r.imu_rotation = M(d_->site_xmat + 9 * s);
  r.imu_position = V(d_->site_xpos + 3 * s);
  const Mat3 base_to_imu = r.imu_rotation.transpose();

  // Joint part of a site's velocity: the Jacobian's encoder columns times the encoder rates.
  const auto joint_velocity = [&](int site, Vec3* linear, Vec3* angular) {
    mj_jacSite(m_, d_.get(), jacp_.data(), angular ? jacr_.data() : nullptr, site);
    linear->setZero();
    if (angular) angular->setZero();
    for (int i = 0; i < nj; ++i) {
      const int dof = layout_.joint_dof[i];
      for (int k = 0; k < 3; ++k) {
        (*linear)[k] += jacp_[k * m_->nv + dof] * joint_vel[i];
        if (angular) (*angular)[k] += jacr_[k * m_->nv + dof] * joint_vel[i];
      }
    }
  };
  joint_velocity(s, &r.imu_joint_linear, &r.imu_joint_angular);

  for (int f = 0; f < 2; ++f) {
    const int site = layout_.foot_sites[f];
    const Vec3 foot = V(d_->site_xpos + 3 * site);
    r.foot_in_base[f] = foot;
    r.foot_in_imu[f] = base_to_imu * (foot - r.imu_position);
    joint_velocity(site, &r.foot_joint_linear[f], &r.foot_joint_angular[f]);
    const int g = layout_.sole_geoms[f];
    const Vec3 centre = V(d_->geom_xpos + 3 * g);
    const Mat3 rot = M(d_->geom_xmat + 9 * g);
    const double* half = m_->geom_size + 3 * g;
    for (int c = 0; c < 8; ++c) {
      const Vec3 local((c & 1 ? 1 : -1) * half[0], (c & 2 ? 1 : -1) * half[1],
                       (c & 4 ? 1 : -1) * half[2]);
      r.sole_corners_in_imu[f][c] = base_to_imu * (centre + rot * local - foot);
    }
  }
  return r;
}

}  // namespace hbmpc::state_estimator
