#pragma once
// The floating-base filter: an error-state EKF in the style of Bloesch et al. ("State estimation
// for legged robots", RSS 2012; Pronto's leg odometry for Atlas): the IMU frame's orientation,
// velocity and position are propagated with the gyro and accelerometer (bias-corrected), and
// corrected by where the feet in contact are, as forward kinematics of the encoders sees them
// from the IMU, and by the floor they stand on. The stance feet are states (world positions): a
// foot that touches down is added at the position the kinematics give it, and a foot in the air
// is not measured. No MuJoCo here: kinematics come in as vectors (state_estimator/README.md has
// the equations and the frames).

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>

namespace hbmpc::state_estimator {

// Noise densities and initial uncertainties (SI units; densities per sqrt(Hz)).
struct FilterNoise {
  double gyro = 1e-3;            // rad/s/sqrt(Hz): BMI088's 0.014 deg/s/sqrt(Hz) is 2.4e-4
  double accel = 2e-2;           // m/s^2/sqrt(Hz)
  double gyro_bias_walk = 1e-4;  // rad/s^2/sqrt(Hz)
  // The gyro's z (the IMU's up, the torso's yaw axis): its bias is seen only through the stance
  // feet's yaw, which a walking robot's re-placed feet barely hold; learnt while walking it soaked
  // up kinematic errors (2.0 deg yaw RMS on a recorded 15 s Walk; README). It is learnt only
  // while the robot stands still (ImuFilter::LearnYawBias).
  double initial_gyro_bias_z = 0.01;  // rad/s
  double gyro_bias_walk_z = 1e-5;     // rad/s^2/sqrt(Hz)
  double accel_bias_walk = 1e-3;      // m/s^3/sqrt(Hz)
  double stance_foot_walk = 2e-3;     // m/sqrt(s): how much a stance foot may slip or roll
  double kinematics = 1e-2;      // m: foot position from the encoders (model error, compliance)
  double floor = 3e-3;           // m: the lowest sole point against the floor (penetration, edges)
  double foot_gate = 16.3;       // chi-square, 3 degrees of freedom, 99.9 %
  double still_velocity = 0.05;  // m/s: a stance point's velocity (rolling, slip, compliance)
  double velocity_gate = 16.3;   // chi-square, 3 degrees of freedom, 99.9 %
  double initial_tilt = 0.02;    // rad, roll and pitch at initialisation
  double initial_yaw = 1e-3;     // rad
  double initial_velocity = 0.05;    // m/s
  double initial_position = 5e-3;    // m
  double initial_gyro_bias = 0.01;   // rad/s
  double initial_accel_bias = 0.05;  // m/s^2
};

class ImuFilter {
 public:
  static constexpr int kFeet = 2;
  static constexpr int kN = 15 + 3 * kFeet;  // error state: theta, v, p, b_g, b_a, feet
  // Offsets of each block in the error state (rotation error is in the IMU frame: R = R^ Exp(th)).
  static constexpr int kTheta = 0, kVel = 3, kPos = 6, kGyroBias = 9, kAccelBias = 12, kFoot = 15;
  using Vec3 = Eigen::Vector3d;
  using Mat3 = Eigen::Matrix3d;
  using Cov = Eigen::Matrix<double, kN, kN>;

  explicit ImuFilter(const FilterNoise& noise = {}, const Vec3& gravity = Vec3(0, 0, -9.81));

  // Starts over at the IMU frame's pose and velocity (world), with zero biases unless given, no
  // foot in contact and the initial uncertainties of FilterNoise.
  void Reset(const Mat3& rotation, const Vec3& position, const Vec3& velocity,
             const Vec3& gyro_bias = Vec3::Zero(), const Vec3& accel_bias = Vec3::Zero());

  // One IMU interval of dt seconds: gyro (rad/s) and specific force (m/s^2), both in the IMU frame,
  // taken as constant over the interval (semi-implicit Euler, as MuJoCo's integrator).
  void Propagate(const Vec3& gyro, const Vec3& accel, double dt);

  // Foot `foot` is in contact with its point at `foot_in_imu` (IMU frame, from the encoders). A
  // foot that was not in contact is added at that point; one that was is corrected against it,
  // unless the measurement is an outlier (its squared Mahalanobis distance over FilterNoise's
  // foot_gate: the foot slid or was never down) — then the foot is placed anew and false returned.
  bool CorrectFoot(int foot, const Vec3& foot_in_imu);
  // A point of a stance foot is on the floor at height floor_z: world z of (the foot's point +
  // R * offset_in_imu) = floor_z, offset_in_imu being the point's offset from the foot's point
  // (IMU frame). Only for a foot in contact (CorrectFoot first).
  void CorrectFloor(int foot, const Vec3& offset_in_imu, double floor_z);
  // Leg odometry by velocity: a point of a foot in contact stands still. point_in_imu and
  // point_velocity_in_imu are its position and its velocity relative to the IMU frame (from the
  // encoders, IMU frame); gyro the raw rate. v + R (w x r + rdot) = 0, w = gyro - b_g. An outlier
  // (FilterNoise's velocity_gate) is not applied: false returned.
  bool CorrectStill(const Vec3& point_in_imu, const Vec3& point_velocity_in_imu, const Vec3& gyro);
  // A point in the IMU frame is on the floor at floor_z: p_z + (R point).z = floor_z.
  void CorrectOnFloor(const Vec3& point_in_imu, double floor_z);
  // Whether corrections may move the gyro's z bias. Not learning, the bias is held as known; on
  // learning again its variance starts from FilterNoise's initial_gyro_bias_z. The estimator
  // allows it while both feet stand still.
  void LearnYawBias(bool learn);
  // The foot left the floor: its state is dropped until it touches down again.
  void ReleaseFoot(int foot) { in_contact_[foot] = false; }

  const Mat3& rotation() const { return rotation_; }  // IMU frame in world
  const Vec3& position() const { return position_; }  // IMU origin in world
  const Vec3& velocity() const { return velocity_; }  // IMU origin, world frame
  const Vec3& gyro_bias() const { return gyro_bias_; }
  const Vec3& accel_bias() const { return accel_bias_; }
  const Vec3& foot(int i) const { return feet_[i]; }
  bool in_contact(int i) const { return in_contact_[i]; }
  const Cov& covariance() const { return cov_; }
  // Standard deviations summed over a block's three axes, for a quality figure.
  double Sigma(int block) const;

 private:
  void PlaceFoot(int foot, const Vec3& foot_in_imu);
  // The floor's height measured at a point `offset_in_imu` from an anchor the state holds (the
  // IMU position or a stance foot: its error index and its z).
  void CorrectHeight(int anchor, double anchor_z, const Vec3& offset_in_imu, double floor_z);
  template <int M>
  void Update(const Eigen::Matrix<double, M, 1>& residual, const Eigen::Matrix<double, M, kN>& h,
              const Eigen::Matrix<double, M, M>& r);

  FilterNoise noise_;
  Vec3 gravity_;
  Mat3 rotation_ = Mat3::Identity();
  Vec3 position_ = Vec3::Zero(), velocity_ = Vec3::Zero();
  Vec3 gyro_bias_ = Vec3::Zero(), accel_bias_ = Vec3::Zero();
  std::array<Vec3, kFeet> feet_{Vec3::Zero(), Vec3::Zero()};
  std::array<bool, kFeet> in_contact_{false, false};
  Cov cov_ = Cov::Identity();
  bool learn_yaw_bias_ = true;
};

// SO(3) helpers: the skew matrix of w, and Exp(w) (Rodrigues).
Eigen::Matrix3d Skew(const Eigen::Vector3d& w);
Eigen::Matrix3d ExpSO3(const Eigen::Vector3d& w);

}  // namespace hbmpc::state_estimator
