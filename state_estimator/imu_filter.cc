#include "state_estimator/imu_filter.h"

#include <Eigen/Cholesky>
#include <cmath>

namespace hbmpc::state_estimator {

Eigen::Matrix3d Skew(const Eigen::Vector3d& w) {
  Eigen::Matrix3d s;
  s << 0, -w.z(), w.y(), w.z(), 0, -w.x(), -w.y(), w.x(), 0;
  return s;
}

Eigen::Matrix3d ExpSO3(const Eigen::Vector3d& w) {
  const double angle = w.norm();
  const Eigen::Matrix3d k = Skew(w);
  // Below 1e-8 rad the series' next term is under 1e-16: Rodrigues' division would only add noise.
  if (angle < 1e-8) return Eigen::Matrix3d::Identity() + k + 0.5 * k * k;
  return Eigen::Matrix3d::Identity() + (std::sin(angle) / angle) * k +
         ((1 - std::cos(angle)) / (angle * angle)) * k * k;
}

ImuFilter::ImuFilter(const FilterNoise& noise, const Vec3& gravity)
    : noise_(noise), gravity_(gravity) {
  Reset(Mat3::Identity(), Vec3::Zero(), Vec3::Zero());
}

void ImuFilter::Reset(const Mat3& rotation, const Vec3& position, const Vec3& velocity,
                      const Vec3& gyro_bias, const Vec3& accel_bias) {
  rotation_ = rotation;
  position_ = position;
  velocity_ = velocity;
  gyro_bias_ = gyro_bias;
  accel_bias_ = accel_bias;
  in_contact_.fill(false);
  learn_yaw_bias_ = true;
  cov_.setZero();
  const auto sq = [](double x) { return x * x; };
  // Tilt and yaw are uncertain differently: gravity gives roll and pitch, nothing gives yaw. The
  // rotation error is in the IMU frame, so the yaw axis is the IMU's z seen from world.
  const Mat3 world_to_imu = rotation.transpose();
  const Vec3 up = world_to_imu * Vec3::UnitZ();
  cov_.block<3, 3>(kTheta, kTheta) =
      sq(noise_.initial_tilt) * (Mat3::Identity() - up * up.transpose()) +
      sq(noise_.initial_yaw) * up * up.transpose();
  cov_.block<3, 3>(kVel, kVel) = sq(noise_.initial_velocity) * Mat3::Identity();
  cov_.block<3, 3>(kPos, kPos) = sq(noise_.initial_position) * Mat3::Identity();
  cov_.block<3, 3>(kGyroBias, kGyroBias).diagonal() << sq(noise_.initial_gyro_bias),
      sq(noise_.initial_gyro_bias), sq(noise_.initial_gyro_bias_z);
  cov_.block<3, 3>(kAccelBias, kAccelBias) = sq(noise_.initial_accel_bias) * Mat3::Identity();
}

void ImuFilter::Propagate(const Vec3& gyro, const Vec3& accel, double dt) {
  const Vec3 omega = gyro - gyro_bias_;
  const Vec3 a = accel - accel_bias_;
  const Vec3 a_world = rotation_ * a + gravity_;
  const Mat3 step_rotation = ExpSO3(omega * dt);

  // Error-state Jacobian of the semi-implicit step (v first, then p with the new v).
  Cov f = Cov::Identity();
  const Mat3 r_skew_a = rotation_ * Skew(a);
  f.block<3, 3>(kTheta, kTheta) = step_rotation.transpose();
  f.block<3, 3>(kTheta, kGyroBias) = -dt * Mat3::Identity();
  f.block<3, 3>(kVel, kTheta) = -dt * r_skew_a;
  f.block<3, 3>(kVel, kAccelBias) = -dt * rotation_;
  f.block<3, 3>(kPos, kVel) = dt * Mat3::Identity();
  f.block<3, 3>(kPos, kTheta) = -dt * dt * r_skew_a;
  f.block<3, 3>(kPos, kAccelBias) = -dt * dt * rotation_;

  velocity_ += a_world * dt;
  position_ += velocity_ * dt;
  // Renormalised through a quaternion so that a million products stay a rotation.
  rotation_ = Eigen::Quaterniond(rotation_ * step_rotation).normalized().toRotationMatrix();

  cov_ = f * cov_ * f.transpose();
  const auto sq = [](double x) { return x * x; };
  cov_.block<3, 3>(kTheta, kTheta).diagonal().array() += sq(noise_.gyro) * dt;
  cov_.block<3, 3>(kVel, kVel).diagonal().array() += sq(noise_.accel) * dt;
  cov_(kGyroBias, kGyroBias) += sq(noise_.gyro_bias_walk) * dt;
  cov_(kGyroBias + 1, kGyroBias + 1) += sq(noise_.gyro_bias_walk) * dt;
  if (learn_yaw_bias_) cov_(kGyroBias + 2, kGyroBias + 2) += sq(noise_.gyro_bias_walk_z) * dt;
  cov_.block<3, 3>(kAccelBias, kAccelBias).diagonal().array() += sq(noise_.accel_bias_walk) * dt;
  for (int i = 0; i < kFeet; ++i) {
    if (in_contact_[i]) {
      cov_.block<3, 3>(kFoot + 3 * i, kFoot + 3 * i).diagonal().array() +=
          sq(noise_.stance_foot_walk) * dt;
    }
  }
}

void ImuFilter::PlaceFoot(int foot, const Vec3& foot_in_imu) {
  const int k = kFoot + 3 * foot;
  {
    // Touch-down: the foot's world position is p + R s, with the covariance that carries (its
    // errors are the base's, through dp - R [s]x dtheta, plus the kinematics' own).
    feet_[foot] = position_ + rotation_ * foot_in_imu;
    cov_.middleRows<3>(k).setZero();
    cov_.middleCols<3>(k).setZero();
    Eigen::Matrix<double, 3, kN> j = Eigen::Matrix<double, 3, kN>::Zero();
    j.block<3, 3>(0, kPos) = Mat3::Identity();
    j.block<3, 3>(0, kTheta) = -rotation_ * Skew(foot_in_imu);
    const Eigen::Matrix<double, 3, kN> jp = j * cov_;
    cov_.middleRows<3>(k) = jp;
    cov_.middleCols<3>(k) = jp.transpose();
    cov_.block<3, 3>(k, k) =
        jp * j.transpose() + noise_.kinematics * noise_.kinematics * Mat3::Identity();
    in_contact_[foot] = true;
  }
}

bool ImuFilter::CorrectFoot(int foot, const Vec3& foot_in_imu) {
  const int k = kFoot + 3 * foot;
  if (!in_contact_[foot]) {
    PlaceFoot(foot, foot_in_imu);
    return true;
  }
  const Mat3 rt = rotation_.transpose();
  const Vec3 predicted = rt * (feet_[foot] - position_);
  Eigen::Matrix<double, 3, kN> h = Eigen::Matrix<double, 3, kN>::Zero();
  h.block<3, 3>(0, kTheta) = Skew(predicted);
  h.block<3, 3>(0, kPos) = -rt;
  h.block<3, 3>(0, k) = rt;
  const Eigen::Matrix3d r = noise_.kinematics * noise_.kinematics * Mat3::Identity();
  const Vec3 residual = foot_in_imu - predicted;
  const Mat3 s = h * cov_ * h.transpose() + r;
  if (residual.dot(s.ldlt().solve(residual)) > noise_.foot_gate) {
    PlaceFoot(foot, foot_in_imu);
    return false;
  }
  Update<3>(residual, h, r);
  return true;
}

void ImuFilter::CorrectFloor(int foot, const Vec3& offset_in_imu, double floor_z) {
  if (!in_contact_[foot]) return;
  CorrectHeight(kFoot + 3 * foot, feet_[foot].z(), offset_in_imu, floor_z);
}

void ImuFilter::CorrectHeight(int anchor, double anchor_z, const Vec3& offset_in_imu,
                              double floor_z) {
  const double predicted = anchor_z + (rotation_ * offset_in_imu).z();
  Eigen::Matrix<double, 1, kN> h = Eigen::Matrix<double, 1, kN>::Zero();
  h.block<1, 3>(0, kTheta) = -(rotation_ * Skew(offset_in_imu)).row(2);
  h(0, anchor + 2) = 1;
  Eigen::Matrix<double, 1, 1> residual, r;
  residual(0) = floor_z - predicted;
  r(0) = noise_.floor * noise_.floor;
  Update<1>(residual, h, r);
}

void ImuFilter::LearnYawBias(bool learn) {
  const int z = kGyroBias + 2;
  if (learn && !learn_yaw_bias_) {
    // Standing again: the bias may move by its prior's width from the value it has.
    cov_.row(z).setZero();
    cov_.col(z).setZero();
    cov_(z, z) = noise_.initial_gyro_bias_z * noise_.initial_gyro_bias_z;
  }
  if (!learn) {
    // Walking: the value is held as known (no variance, no correlation), so no correction moves
    // it and none is made less certain by it.
    cov_.row(z).setZero();
    cov_.col(z).setZero();
  }
  learn_yaw_bias_ = learn;
}

bool ImuFilter::CorrectStill(const Vec3& point_in_imu, const Vec3& point_velocity_in_imu,
                             const Vec3& gyro) {
  const Vec3 omega = gyro - gyro_bias_;
  const Vec3 u = omega.cross(point_in_imu) + point_velocity_in_imu;
  const Vec3 predicted = velocity_ + rotation_ * u;
  Eigen::Matrix<double, 3, kN> h = Eigen::Matrix<double, 3, kN>::Zero();
  h.block<3, 3>(0, kVel) = Mat3::Identity();
  h.block<3, 3>(0, kTheta) = -rotation_ * Skew(u);
  // The gyro bias enters through w x r, with a lever of a leg's length: let a foot that is not
  // quite still move the bias and it turns a metre-long lever's error into rad/s. The bias is left
  // to the orientation corrections; its uncertainty goes into the measurement's instead.
  const double lever = noise_.gyro * point_in_imu.norm();
  const Mat3 r = (noise_.still_velocity * noise_.still_velocity + lever * lever) * Mat3::Identity();
  const Vec3 residual = -predicted;
  const Mat3 s = h * cov_ * h.transpose() + r;
  if (residual.dot(s.ldlt().solve(residual)) > noise_.velocity_gate) return false;
  Update<3>(residual, h, r);
  return true;
}

void ImuFilter::CorrectOnFloor(const Vec3& point_in_imu, double floor_z) {
  CorrectHeight(kPos, position_.z(), point_in_imu, floor_z);
}

template <int M>
void ImuFilter::Update(const Eigen::Matrix<double, M, 1>& residual,
                       const Eigen::Matrix<double, M, kN>& h,
                       const Eigen::Matrix<double, M, M>& r) {
  const Eigen::Matrix<double, kN, M> ph = cov_ * h.transpose();
  const Eigen::Matrix<double, M, M> s = h * ph + r;
  const Eigen::Matrix<double, kN, M> gain = s.ldlt().solve(ph.transpose()).transpose();
  const Eigen::Matrix<double, kN, 1> dx = gain * residual;
  // Joseph form: stays symmetric positive semi-definite over millions of updates.
  const Cov ikh = Cov::Identity() - gain * h;
  cov_ = ikh * cov_ * ikh.transpose() + gain * r * gain.transpose();
  rotation_ = rotation_ * ExpSO3(dx.template segment<3>(kTheta));
  velocity_ += dx.template segment<3>(kVel);
  position_ += dx.template segment<3>(kPos);
  gyro_bias_ += dx.template segment<3>(kGyroBias);
  accel_bias_ += dx.template segment<3>(kAccelBias);
  for (int i = 0; i < kFeet; ++i) {
    if (in_contact_[i]) feet_[i] += dx.template segment<3>(kFoot + 3 * i);
  }
}

double ImuFilter::Sigma(int block) const {
  return std::sqrt(cov_.block<3, 3>(block, block).trace());
}

}  // namespace hbmpc::state_estimator
