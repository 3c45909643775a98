#pragma once
// Forward kinematics of the encoder angles on the MuJoCo model, with the base at the origin: where
// the IMU and the feet are relative to the base (pelvis) and to each other. The torso joint lies
// between the pelvis and the IMU's torso_link, so every pelvis <-> IMU mapping goes through it.

#include <mujoco/mujoco.h>

#include <Eigen/Core>
#include <array>
#include <vector>

#include "model/model.h"
#include "state_estimator/robot_layout.h"

namespace hbmpc::state_estimator {

struct LegKinematicsResult {
  // The IMU frame in the base frame.
  Eigen::Matrix3d imu_rotation;
  Eigen::Vector3d imu_position;
  // Per foot: its site in the IMU frame, and the eight sole-box corners relative to that site,
  // in the IMU frame.
  std::array<Eigen::Vector3d, 2> foot_in_imu;
  std::array<std::array<Eigen::Vector3d, 8>, 2> sole_corners_in_imu;
  // Point velocities the joints alone give, in the base frame (the base held still): the IMU
  // site's linear and angular velocity and each foot site's linear velocity.
  Eigen::Vector3d imu_joint_linear, imu_joint_angular;
  std::array<Eigen::Vector3d, 2> foot_joint_linear, foot_joint_angular;
  // Each foot site in the base frame.
  std::array<Eigen::Vector3d, 2> foot_in_base;

  // A point fixed on foot f, `offset` from its site (IMU frame): where it is in the IMU frame and
  // how fast the joints move it there (IMU frame, the IMU's own rotation left out).
  void PointOnFoot(int f, const Eigen::Vector3d& offset, Eigen::Vector3d* position,
                   Eigen::Vector3d* velocity) const;
};

class LegKinematics {
 public:
  LegKinematics(const mjModel* m, const RobotLayout& layout);
  // joint_pos and joint_vel in encoder (actuator) order; sizes are the caller's to check.
  LegKinematicsResult Compute(const std::vector<double>& joint_pos,
                              const std::vector<double>& joint_vel);

 private:
  const mjModel* m_;
  RobotLayout layout_;
  model::DataPtr d_;
  std::vector<double> jacp_, jacr_;
};

}  // namespace hbmpc::state_estimator
