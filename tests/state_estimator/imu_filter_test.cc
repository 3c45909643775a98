// The floating-base filter on hand-built trajectories: free fall, a pure rotation, and a standing
// robot (two feet fixed on the floor) whose gyro has a bias the filter must find.

#include "state_estimator/imu_filter.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <cstdio>

namespace hbmpc::state_estimator {
namespace {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;
constexpr double kDt = 0.002;
constexpr double kG = 9.81;

double AngleBetween(const Mat3& a, const Mat3& b) {
  return Eigen::AngleAxisd(a.transpose() * b).angle();
}

TEST(ImuFilterTest, FreeFallGainsGTimesTInVelocity) {
  ImuFilter filter;
  filter.Reset(Mat3::Identity(), Vec3(0, 0, 10), Vec3(1, 0, 0));
  // Falling, an accelerometer reads no specific force; no foot is ever in contact.
  for (int i = 0; i < 500; ++i) filter.Propagate(Vec3::Zero(), Vec3::Zero(), kDt);
  // After 1 s: v_z = -g t = -9.81; semi-implicit Euler puts z at 10 - g dt^2 n(n+1)/2 =
  // 10 - 9.81 * 4e-6 * 125250 = 10 - 4.914810 (the exact parabola's 4.905 plus g t dt / 2).
  EXPECT_NEAR(filter.velocity().z(), -9.81, 1e-9);
  EXPECT_NEAR(filter.velocity().x(), 1.0, 1e-12);
  EXPECT_NEAR(filter.position().z(), 10 - 4.914810, 1e-9);
  EXPECT_NEAR(filter.position().x(), 1.0, 1e-9);
  EXPECT_TRUE(filter.rotation().isApprox(Mat3::Identity(), 1e-12));
}

TEST(ImuFilterTest, PureRotationAtAKnownRate) {
  ImuFilter filter;
  filter.Reset(Mat3::Identity(), Vec3(0, 0, 1), Vec3::Zero());
  // Rolling at 0.5 rad/s about the IMU's x for 2 s, in place: the accelerometer reads gravity's
  // reaction turning in the IMU frame, R^T (0, 0, g) with R the true orientation at the step.
  const Vec3 rate(0.5, 0, 0);
  for (int i = 0; i < 1000; ++i) {
    const Mat3 truth = Eigen::AngleAxisd(0.5 * i * kDt, Vec3::UnitX()).toRotationMatrix();
    filter.Propagate(rate, truth.transpose() * Vec3(0, 0, kG), kDt);
  }
  const Mat3 expected = Eigen::AngleAxisd(1.0, Vec3::UnitX()).toRotationMatrix();  // 0.5 * 2 s
  EXPECT_LT(AngleBetween(filter.rotation(), expected), 1e-9);
  EXPECT_LT(filter.velocity().norm(), 1e-9);
  EXPECT_LT((filter.position() - Vec3(0, 0, 1)).norm(), 1e-9);
}

// A robot standing still, level, IMU 1 m above two feet at (0.05, +-0.1, 0.02) whose lowest sole
// point is 2 cm below each foot point. The gyro reads only its bias.
struct Standing {
  Vec3 imu = Vec3(0, 0, 1);
  std::array<Vec3, 2> feet{Vec3(0.05, 0.1, 0.02), Vec3(0.05, -0.1, 0.02)};
  Vec3 lowest = Vec3(0, 0, -0.02);

  // Runs `seconds`; returns the largest orientation error after the first second.
  double Run(ImuFilter* filter, const Vec3& gyro_bias, double seconds) const {
    double worst = 0;
    for (int i = 0; i < static_cast<int>(seconds / kDt); ++i) {
      filter->Propagate(gyro_bias, Vec3(0, 0, kG), kDt);
      for (int f = 0; f < 2; ++f) {
        filter->CorrectFoot(f, feet[f] - imu);  // truth is unrotated: IMU frame = world
        filter->CorrectFloor(f, lowest, 0.0);
      }
      if (i * kDt > 1.0)
        worst = std::max(worst, AngleBetween(filter->rotation(), Mat3::Identity()));
    }
    return worst;
  }
};

TEST(ImuFilterTest, StandingRobotFindsAKnownGyroBias) {
  const Vec3 bias(0.01, -0.02, 0.005);  // rad/s: 0.4 rad of drift in 20 s uncorrected
  ImuFilter filter;  // learning the yaw-rate bias, as the estimator lets it while standing
  filter.Reset(Mat3::Identity(), Vec3(0, 0, 1), Vec3::Zero());
  const double worst = Standing().Run(&filter, bias, 20.0);
  // Roll and pitch rates are seen against the feet and gravity, yaw against the two feet.
  EXPECT_NEAR(filter.gyro_bias().x(), bias.x(), 5e-4);
  EXPECT_NEAR(filter.gyro_bias().y(), bias.y(), 5e-4);
  EXPECT_NEAR(filter.gyro_bias().z(), bias.z(), 5e-4);
  EXPECT_LT(worst, M_PI / 180);
  EXPECT_LT((filter.position() - Vec3(0, 0, 1)).norm(), 0.01);
  EXPECT_LT(filter.velocity().norm(), 0.01);
}

TEST(ImuFilterTest, WithoutItsBiasStateTheStandingRobotTilts) {
  // The same run with the bias state pinned (no initial uncertainty, no walk): the foot
  // corrections alone hold the orientation only by lagging behind the bias, which is what the
  // bias state removes. This is the case the test above would fail without bias estimation.
  FilterNoise pinned;
  pinned.initial_gyro_bias = pinned.initial_gyro_bias_z = 0;
  pinned.gyro_bias_walk = pinned.gyro_bias_walk_z = 0;
  ImuFilter with_bias, without_bias(pinned);
  with_bias.Reset(Mat3::Identity(), Vec3(0, 0, 1), Vec3::Zero());
  without_bias.Reset(Mat3::Identity(), Vec3(0, 0, 1), Vec3::Zero());
  const Vec3 bias(0.01, -0.02, 0.002);
  const double worst_with = Standing().Run(&with_bias, bias, 10.0);
  const double worst_without = Standing().Run(&without_bias, bias, 10.0);
  EXPECT_LT(worst_with, M_PI / 180);
  std::printf("worst tilt over 10 s: %.5f rad with the bias state, %.5f without\n", worst_with,
              worst_without);
  EXPECT_GT(worst_without, 2 * worst_with);
  EXPECT_EQ(without_bias.gyro_bias(), Vec3::Zero());
}

TEST(ImuFilterTest, TouchDownPlacesTheFootWhereKinematicsSee) {
  ImuFilter filter;
  const Mat3 yawed = Eigen::AngleAxisd(M_PI / 2, Vec3::UnitZ()).toRotationMatrix();
  filter.Reset(yawed, Vec3(1, 2, 1), Vec3::Zero());
  // The foot 1 m below and 0.1 m along the IMU's x: the IMU's x is world y after the 90° yaw.
  filter.CorrectFoot(0, Vec3(0.1, 0, -1));
  EXPECT_TRUE(filter.in_contact(0));
  EXPECT_TRUE(filter.foot(0).isApprox(Vec3(1, 2.1, 0), 1e-12));
  filter.ReleaseFoot(0);
  EXPECT_FALSE(filter.in_contact(0));
}

}  // namespace
}  // namespace hbmpc::state_estimator
