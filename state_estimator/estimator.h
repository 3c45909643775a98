#pragma once
// The state estimator: the floating-base filter (imu_filter.h) fed by the leg kinematics of the
// encoders (leg_kinematics.h) and a contact detector, and its output as a whole MuJoCo state —
// the pelvis pose and velocity mapped from the IMU through the torso joint, the joints from the
// encoders, the rest of the scene copied from the sensors. Pure: no LCM, no clock; the process
// (state_estimator/main.cc) feeds it messages.

#include <mujoco/mujoco.h>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <vector>

#include "state_estimator/contact_detector.h"
#include "state_estimator/imu_filter.h"
#include "state_estimator/leg_kinematics.h"
#include "state_estimator/leg_load.h"
#include "state_estimator/robot_layout.h"

namespace hbmpc::state_estimator {

// What one sensor message gives the estimator (robot_sensors_t's fields, in SI units and frames).
struct SensorReading {
  std::vector<double> joint_pos, joint_vel;         // encoder (actuator) order
  Eigen::Vector3d gyro = Eigen::Vector3d::Zero();   // IMU frame, rad/s
  Eigen::Vector3d accel = Eigen::Vector3d::Zero();  // IMU frame, specific force, m/s^2
  bool has_orientation = false;
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();  // IMU frame in world
  std::vector<double> object_qpos, object_qvel;                     // the non-robot joints, exact
  std::vector<double> ctrl;  // the controls of the step that led here (actuator order)
};

struct EstimatorConfig {
  // Leg odometry: a stance foot's contact point is a filter state the kinematics measure
  // (position, the default), or stands still (velocity). Measured on a recorded MPC Walk
  // (state_estimator/README.md): position 0.044 m/s base velocity RMS, velocity 0.85 m/s.
  enum class Odometry { kPosition, kVelocity };
  Odometry odometry = Odometry::kPosition;
  FilterNoise noise;
  ContactConfig contact;
  double floor_z = 0;     // the scenes' floor plane
  bool use_floor = true;  // correct the stance feet's height against the floor
  // m: sole corners this close to the lowest one are on the floor too (three or more: flat)
  double flat_tolerance = 0.003;
  // Both feet in contact and slower than standing_speed (m/s) for standing_time (s) is standing:
  // the yaw-rate bias is learnt.
  double standing_speed = 0.05;
  double standing_time = 0.5;
};

// The base's pose where sensors cannot tell it: position x, y and (without an IMU orientation)
// yaw of the pelvis, world frame.
struct BaseGuess {
  double x = 0, y = 0, yaw = 0;
};

struct Estimate {
  std::vector<double> qpos, qvel;  // the whole model's
  std::array<bool, 2> contact{false, false};
  // Each foot's vertical ground force / the robot's weight (the load detector's only: 0 else).
  std::array<double, 2> load{0, 0};
  std::array<double, 2> foot_speed{0, 0};  // each foot site's estimated world speed (m/s)
  int64_t foot_outliers = 0;  // stance-foot measurements the filter refused (since the start)
  // One-sigma figures of the filter (root of the covariance block's trace): IMU position (m),
  // orientation (rad), velocity (m/s).
  double position_sigma = 0, orientation_sigma = 0, velocity_sigma = 0;
  // The same per axis, as robot_state_t carries them: the IMU frame's position and velocity error
  // in world x y z (m, m/s), its orientation error as a small rotation about the world axes (rad;
  // the filter's body-frame error rotated into the world). The base follows the IMU through the
  // torso joint's encoder.
  std::array<double, 3> position_std{0, 0, 0}, orientation_std{0, 0, 0}, velocity_std{0, 0, 0};
};

class Estimator {
 public:
  // Throws std::runtime_error (MakeRobotLayout's) if the model lacks a part the estimator needs.
  Estimator(const mjModel* m, const EstimatorConfig& config = {}, const RobotNames& names = {});

  // Starts over from one reading: roll and pitch from the IMU's orientation if it has one (yaw
  // too), else from the accelerometer as gravity (the robot at rest); height from the lowest sole
  // corner on the floor; velocity from the lowest foot standing still; x, y (and yaw without an
  // IMU orientation) from guess.
  void Initialize(const SensorReading& s, const BaseGuess& guess);
  // dt: simulated seconds since the last reading (several physics steps after a lost message).
  void Update(const SensorReading& s, double dt);

  const Estimate& estimate() const { return estimate_; }
  const ImuFilter& filter() const { return filter_; }
  const RobotLayout& layout() const { return layout_; }
  // The base pose of the current estimate: pelvis frame in world.
  Eigen::Matrix3d BaseRotation() const;
  Eigen::Vector3d BasePosition() const;

 private:
  void Correct(const SensorReading& s, double dt);
  void Output(const SensorReading& s);
  // The pelvis's velocity (linear in world, angular in the pelvis frame) in the current estimate,
  // and a foot site's world velocity from it.
  void BaseVelocity(const SensorReading& s, Eigen::Vector3d* linear,
                    Eigen::Vector3d* angular) const;
  Eigen::Vector3d FootVelocity(int foot, const Eigen::Vector3d& base_linear,
                               const Eigen::Vector3d& base_angular) const;
  // A sole corner's height above the floor in the current estimate.
  double CornerHeight(int foot, int corner) const;

  const mjModel* m_;
  EstimatorConfig config_;
  RobotLayout layout_;
  LegKinematics kinematics_;
  LegKinematicsResult kin_;
  LegLoad load_;
  ImuFilter filter_;
  ContactDetector contacts_;
  Estimate estimate_;
  // Per stance foot, the sole corners on the floor (a bit set) whose centroid the filter holds.
  std::array<int, 2> tracked_{-1, -1};
  double standing_time_ = 0;  // s both feet have stood still
};

}  // namespace hbmpc::state_estimator
