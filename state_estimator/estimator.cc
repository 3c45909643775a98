#include "state_estimator/estimator.h"

#include <cmath>
#include <limits>

namespace hbmpc::state_estimator {
namespace {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;

Mat3 Rz(double yaw) { return Eigen::AngleAxisd(yaw, Vec3::UnitZ()).toRotationMatrix(); }

}  // namespace

Estimator::Estimator(const mjModel* m, const EstimatorConfig& config, const RobotNames& names)
    : m_(m),
      config_(config),
      layout_(MakeRobotLayout(m, names)),
      kinematics_(m, layout_),
      load_(m, layout_),
      filter_(config.noise, Vec3(m->opt.gravity[0], m->opt.gravity[1], m->opt.gravity[2])),
      contacts_(config.contact) {
  estimate_.qpos.assign(m->qpos0, m->qpos0 + m->nq);
  estimate_.qvel.assign(m->nv, 0.0);
}

// The base (pelvis, B) and the IMU site (S) on torso_link: R_S = R_B R_BS, p_S = p_B + R_B p_BS,
// with R_BS, p_BS from the encoders (the torso joint among them).
Mat3 Estimator::BaseRotation() const { return filter_.rotation() * kin_.imu_rotation.transpose(); }
Vec3 Estimator::BasePosition() const {
  return filter_.position() - BaseRotation() * kin_.imu_position;
}

void Estimator::BaseVelocity(const SensorReading& s, Vec3* linear, Vec3* angular) const {
  // The IMU's angular velocity is the pelvis's plus what the joints between them add (the torso
  // joint): w_B = R_BS w_S - J_S,ang qdot (base frame); the pelvis origin's velocity is the IMU's
  // less the rotation and joint motion that separate them.
  *angular = kin_.imu_rotation * (s.gyro - filter_.gyro_bias()) - kin_.imu_joint_angular;
  *linear = filter_.velocity() -
            BaseRotation() * (angular->cross(kin_.imu_position) + kin_.imu_joint_linear);
}

Vec3 Estimator::FootVelocity(int foot, const Vec3& base_linear, const Vec3& base_angular) const {
  return base_linear + BaseRotation() * (base_angular.cross(kin_.foot_in_base[foot]) +
                                         kin_.foot_joint_linear[foot]);
}

void Estimator::Initialize(const SensorReading& s, const BaseGuess& guess) {
  kin_ = kinematics_.Compute(s.joint_pos, s.joint_vel);
  Mat3 imu_rotation;
  if (s.has_orientation) {
    imu_rotation = s.orientation.normalized().toRotationMatrix();
  } else {
    // At rest the specific force is gravity's reaction, "up" in the IMU frame: the smallest
    // rotation taking it to world z gives roll and pitch; the yaw is then set on the pelvis.
    const Mat3 tilt =
        Eigen::Quaterniond::FromTwoVectors(s.accel.normalized(), Vec3::UnitZ()).toRotationMatrix();
    const Mat3 base = tilt * kin_.imu_rotation.transpose();
    const double yaw = std::atan2(base(1, 0), base(0, 0));
    imu_rotation = Rz(guess.yaw - yaw) * tilt;
  }
  const Mat3 base_rotation = imu_rotation * kin_.imu_rotation.transpose();
  double lowest = std::numeric_limits<double>::infinity();
  int lowest_foot = 0;
  for (int f = 0; f < 2; ++f) {
    for (const Vec3& c : kin_.sole_corners_in_imu[f]) {
      const double z =
          (base_rotation * kin_.imu_position + imu_rotation * (kin_.foot_in_imu[f] + c)).z();
      if (z < lowest) {
        lowest = z;
        lowest_foot = f;
      }
    }
  }
  const Vec3 base_position(guess.x, guess.y, config_.floor_z - lowest);
  // The lowest foot stands still: 0 = v_B + R_B (w_B x p_Bf + J_f qdot), w_B in the base frame.
  const Vec3 omega_base = kin_.imu_rotation * s.gyro - kin_.imu_joint_angular;
  const Vec3 base_velocity = -base_rotation * (omega_base.cross(kin_.foot_in_base[lowest_foot]) +
                                               kin_.foot_joint_linear[lowest_foot]);
  const Vec3 imu_velocity =
      base_velocity + base_rotation * (omega_base.cross(kin_.imu_position) + kin_.imu_joint_linear);
  filter_.Reset(imu_rotation, base_position + base_rotation * kin_.imu_position, imu_velocity);
  contacts_.Reset();
  tracked_.fill(-1);
  standing_time_ = 0;
  Correct(s, 0.0);
  Output(s);
}

void Estimator::Update(const SensorReading& s, double dt) {
  filter_.Propagate(s.gyro, s.accel, dt);
  kin_ = kinematics_.Compute(s.joint_pos, s.joint_vel);
  Correct(s, dt);
  Output(s);
}

double Estimator::CornerHeight(int foot, int corner) const {
  return (filter_.position() +
          filter_.rotation() * (kin_.foot_in_imu[foot] + kin_.sole_corners_in_imu[foot][corner]))
             .z() -
         config_.floor_z;
}

void Estimator::Correct(const SensorReading& s, double dt) {
  std::array<std::array<double, 8>, 2> heights;
  std::array<double, 2> lowest{};
  for (int f = 0; f < 2; ++f) {
    lowest[f] = std::numeric_limits<double>::infinity();
    for (int c = 0; c < 8; ++c) {
      heights[f][c] = CornerHeight(f, c);
      lowest[f] = std::min(lowest[f], heights[f][c]);
    }
  }
  // The servo-torque load costs a second pass of kinematics and dynamics: only for its detector.
  if (config_.contact.detector == ContactConfig::Detector::kLoad) {
    const std::array<Eigen::Vector3d, 2> forces =
        load_.Forces(s.joint_pos, s.joint_vel, s.ctrl, BaseRotation());
    for (int f = 0; f < 2; ++f) estimate_.load[f] = forces[f].z() / load_.weight();
  }
  Vec3 base_linear, base_angular;
  BaseVelocity(s, &base_linear, &base_angular);
  std::array<double, 2> speeds;
  for (int f = 0; f < 2; ++f) {
    speeds[f] = FootVelocity(f, base_linear, base_angular).norm();
    estimate_.foot_speed[f] = speeds[f];
  }
  const std::array<bool, 2>& contact = contacts_.Update(lowest, estimate_.load, speeds);
  // Both feet down and still for a while: the yaw against the planted feet is seen well enough to
  // learn the gyro's yaw-rate bias. Walking, the re-placed feet would teach it their kinematic
  // errors — and a double support's moment of still feet must not re-arm it (a Walk on the
  // estimate fell when it did).
  const bool standing = contact[0] && contact[1] && speeds[0] < config_.standing_speed &&
                        speeds[1] < config_.standing_speed;
  standing_time_ = standing ? standing_time_ + dt : 0.0;
  filter_.LearnYawBias(standing_time_ >= config_.standing_time);
  if (config_.odometry == EstimatorConfig::Odometry::kVelocity) {
    for (int f = 0; f < 2; ++f) {
      if (!contact[f]) continue;
      // The corners on the floor stand still whether the sole is flat or rolls over an edge or
      // a corner; so does their centroid. Each of them is at floor height.
      Vec3 centroid = Vec3::Zero();
      int on_floor = 0;
      for (int c = 0; c < 8; ++c) {
        if (heights[f][c] >= lowest[f] + config_.flat_tolerance) continue;
        centroid += kin_.sole_corners_in_imu[f][c];
        ++on_floor;
        if (config_.use_floor) {
          filter_.CorrectOnFloor(kin_.foot_in_imu[f] + kin_.sole_corners_in_imu[f][c],
                                 config_.floor_z);
        }
      }
      Vec3 point, point_velocity;
      kin_.PointOnFoot(f, centroid / on_floor, &point, &point_velocity);
      filter_.CorrectStill(point, point_velocity, s.gyro);
    }
    return;
  }
  for (int f = 0; f < 2; ++f) {
    if (!contact[f]) {
      filter_.ReleaseFoot(f);
      tracked_[f] = -1;
      continue;
    }
    // The corners on the floor: a flat sole has four, a sole rolling over an edge two, over a
    // corner one. Their centroid stands still while the set lasts (the foot site does not: it
    // swings over the edge a rolling sole turns about), so the filter holds that point, and a
    // new set places the foot anew.
    int set = 0, on_floor = 0;
    Vec3 centroid = Vec3::Zero();
    for (int c = 0; c < 8; ++c) {
      if (heights[f][c] >= lowest[f] + config_.flat_tolerance) continue;
      set |= 1 << c;
      centroid += kin_.sole_corners_in_imu[f][c];
      ++on_floor;
    }
    if (set != tracked_[f]) {
      filter_.ReleaseFoot(f);
      tracked_[f] = set;
    }
    const Vec3 point_in_imu = kin_.foot_in_imu[f] + centroid / on_floor;
    if (!filter_.CorrectFoot(f, point_in_imu)) ++estimate_.foot_outliers;
    if (!config_.use_floor) continue;
    // Each corner on the floor is at floor height: several of them fix the sole's tilt, which
    // separates the IMU's tilt from an accelerometer bias (gravity alone cannot).
    for (int c = 0; c < 8; ++c) {
      if (heights[f][c] >= lowest[f] + config_.flat_tolerance) continue;
      filter_.CorrectFloor(f, kin_.foot_in_imu[f] + kin_.sole_corners_in_imu[f][c] - point_in_imu,
                           config_.floor_z);
    }
  }
}

void Estimator::Output(const SensorReading& s) {
  const Mat3 rb = BaseRotation();
  const Vec3 pb = BasePosition();
  double* qpos = estimate_.qpos.data();
  double* qvel = estimate_.qvel.data();
  const int bq = layout_.base_qpos, bv = layout_.base_dof;
  for (int k = 0; k < 3; ++k) qpos[bq + k] = pb[k];
  const Eigen::Quaterniond q(rb);
  qpos[bq + 3] = q.w();
  qpos[bq + 4] = q.x();
  qpos[bq + 5] = q.y();
  qpos[bq + 6] = q.z();
  Vec3 vb, omega_base;
  BaseVelocity(s, &vb, &omega_base);
  for (int k = 0; k < 3; ++k) {
    qvel[bv + k] = vb[k];
    qvel[bv + 3 + k] = omega_base[k];
  }
  for (size_t i = 0; i < layout_.joint_qpos.size(); ++i) {
    qpos[layout_.joint_qpos[i]] = s.joint_pos[i];
    qvel[layout_.joint_dof[i]] = s.joint_vel[i];
  }
  size_t at = 0;
  for (const auto& span : layout_.object_qpos) {
    for (int k = 0; k < span.size; ++k) qpos[span.adr + k] = s.object_qpos[at++];
  }
  at = 0;
  for (const auto& span : layout_.object_dof) {
    for (int k = 0; k < span.size; ++k) qvel[span.adr + k] = s.object_qvel[at++];
  }
  estimate_.contact = contacts_.contact();
  estimate_.position_sigma = filter_.Sigma(ImuFilter::kPos);
  estimate_.orientation_sigma = filter_.Sigma(ImuFilter::kTheta);
  estimate_.velocity_sigma = filter_.Sigma(ImuFilter::kVel);
  const ImuFilter::Cov& cov = filter_.covariance();
  const Eigen::Matrix3d theta_world = filter_.rotation() *
                                      cov.block<3, 3>(ImuFilter::kTheta, ImuFilter::kTheta) *
                                      filter_.rotation().transpose();
  for (int i = 0; i < 3; ++i) {
    estimate_.position_std[i] = std::sqrt(cov(ImuFilter::kPos + i, ImuFilter::kPos + i));
    estimate_.velocity_std[i] = std::sqrt(cov(ImuFilter::kVel + i, ImuFilter::kVel + i));
    estimate_.orientation_std[i] = std::sqrt(theta_world(i, i));
  }
}

}  // namespace hbmpc::state_estimator
