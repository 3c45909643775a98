// sensors/sensors.h against hand-worked values: a resting body's accelerometer reads gravity in
// the IMU frame, a spinning body's gyro its rate and its accelerometer the centripetal
// acceleration; on the H1 the encoders are the actuated joints' qpos and qvel, and the
// accelerometer is the difference of the sim's own site velocities over each step.

#include "sensors/sensors.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "model/model.h"
#include "model/reset.h"
#include "tests/plan/test_models.h"

namespace hbmpc::sensors {
namespace {

using hbmpc_msgs::robot_sensors_t;

// A box resting on the floor (the robot: pelvis and a hinged arm with a servo), its IMU site
// tilted 30 degrees about x; a free box and a mocap marker that are the scene's, not the robot's.
constexpr char kRestingXml[] = R"(
<mujoco>
  <option timestep="0.002"/>
  <worldbody>
    <geom name="floor" type="plane" size="5 5 0.1"/>
    <body name="pelvis" pos="0 0 0.1">
      <freejoint/>
      <geom type="box" size="0.2 0.2 0.1" mass="10"/>
      <site name="imu" pos="0.05 0 0.05" euler="30 0 0"/>
      <body name="arm" pos="0 0 0.1">
        <joint name="shoulder" type="hinge" axis="0 1 0"/>
        <geom type="capsule" fromto="0 0 0 0 0 0.2" size="0.02" mass="0.1"/>
      </body>
    </body>
    <body name="crate" pos="1 0 0.1">
      <freejoint/>
      <geom type="box" size="0.1 0.1 0.1"/>
    </body>
    <body name="marker" mocap="true" pos="2 0 0.5"/>
  </worldbody>
  <actuator>
    <position joint="shoulder" kp="50"/>
  </actuator>
</mujoco>
)";

// No gravity, no floor: a sphere (equal principal inertias: it spins without precessing) whose IMU
// site sits 0.5 m from the spin axis, turned 90 degrees about x.
constexpr char kSpinningXml[] = R"(
<mujoco>
  <option timestep="0.002" gravity="0 0 0"/>
  <worldbody>
    <body name="pelvis">
      <freejoint/>
      <geom type="sphere" size="0.1" mass="1"/>
      <site name="imu" pos="0.5 0 0" euler="90 0 0"/>
    </body>
  </worldbody>
</mujoco>
)";

TEST(SensorLayout, TheRobotIsThePelvisSubtreeAndEverythingElseIsTheScenes) {
  const auto m = plan::testing::LoadXmlString(kRestingXml);
  const SensorLayout layout = MakeLayout(m.get());
  ASSERT_EQ(layout.joint_qpos.size(), 1u);
  EXPECT_EQ(layout.joint_qpos[0], 7);  // after the pelvis free joint
  EXPECT_EQ(layout.joint_dof[0], 6);
  // The crate's free joint: qpos 8..14, dofs 7..12.
  EXPECT_EQ(layout.object_qpos, (std::vector<int>{8, 9, 10, 11, 12, 13, 14}));
  EXPECT_EQ(layout.object_dof, (std::vector<int>{7, 8, 9, 10, 11, 12}));
  EXPECT_EQ(layout.nmocap, 1);
}

TEST(SensorLayout, AModelWithoutAnImuSiteOrPelvisIsRefusedByName) {
  const auto no_imu = plan::testing::LoadXmlString(
      "<mujoco><worldbody><body name='pelvis'><freejoint/><geom size='0.1'/></body></worldbody>"
      "</mujoco>");
  EXPECT_THROW(
      {
        try {
          MakeLayout(no_imu.get());
        } catch (const std::runtime_error& e) {
          EXPECT_NE(std::string(e.what()).find("'imu'"), std::string::npos) << e.what();
          throw;
        }
      },
      std::runtime_error);
  const auto no_pelvis = plan::testing::LoadXmlString(
      "<mujoco><worldbody><body name='base'><freejoint/><geom size='0.1'/><site name='imu'/>"
      "</body></worldbody></mujoco>");
  EXPECT_THROW(MakeLayout(no_pelvis.get()), std::runtime_error);
}

TEST(SensorReader, ARestingBodyReadsGravityInTheTiltedImuFrameAndNoRotation) {
  const auto m = plan::testing::LoadXmlString(kRestingXml);
  model::DataPtr d = model::MakeData(m.get());
  mj_forward(m.get(), d.get());
  SensorReader reader(m.get());
  robot_sensors_t msg{};
  // The site is turned +30 deg about x: its y axis is (0, cos 30, sin 30) and its z axis
  // (0, -sin 30, cos 30) in world, so R^T (0, 0, 9.81) = (0, 9.81 sin 30, 9.81 cos 30).
  const double g = 9.81, s30 = 0.5, c30 = std::sqrt(3.0) / 2;
  reader.Read(d.get(), /*stepped=*/false, &msg);
  EXPECT_NEAR(msg.accelerometer[0], 0, 1e-12);
  EXPECT_NEAR(msg.accelerometer[1], g * s30, 1e-12);
  EXPECT_NEAR(msg.accelerometer[2], g * c30, 1e-12);
  EXPECT_NEAR(msg.gyro[0], 0, 1e-12);
  // Orientation: the site's quaternion, (cos 15, sin 15, 0, 0).
  const double half = 15.0 * std::numbers::pi / 180;
  EXPECT_NEAR(std::abs(msg.orientation[0]), std::cos(half), 1e-12);
  EXPECT_NEAR(std::abs(msg.orientation[1]), std::sin(half), 1e-12);
  EXPECT_EQ(msg.has_orientation, 1);

  // Dropped from 0 m (the box's bottom touches the floor), it settles: after 2 s it rests.
  for (int step = 0; step < 1000; ++step) {
    mj_step(m.get(), d.get());
    reader.Read(d.get(), /*stepped=*/true, &msg);
  }
  EXPECT_NEAR(msg.accelerometer[0], 0, 1e-3);
  EXPECT_NEAR(msg.accelerometer[1], g * s30, 1e-3);
  EXPECT_NEAR(msg.accelerometer[2], g * c30, 1e-3);
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(msg.gyro[k], 0, 1e-4) << k;
  // The scene's free crate and marker are read as motion capture gives them.
  ASSERT_EQ(msg.num_object_qpos, 7);
  ASSERT_EQ(msg.num_object_qvel, 6);
  for (int k = 0; k < 7; ++k) EXPECT_EQ(msg.object_qpos[static_cast<size_t>(k)], d->qpos[8 + k]);
  for (int k = 0; k < 6; ++k) EXPECT_EQ(msg.object_qvel[static_cast<size_t>(k)], d->qvel[7 + k]);
  ASSERT_EQ(msg.nmocap, 1);
  EXPECT_EQ(msg.mocap_pos[0], (std::vector<double>{2, 0, 0.5}));
  EXPECT_EQ(msg.utime, std::llround(d->time * 1e6));
}

TEST(SensorReader, ASpinningBodyReadsItsRateAndTheCentripetalAcceleration) {
  const auto m = plan::testing::LoadXmlString(kSpinningXml);
  model::DataPtr d = model::MakeData(m.get());
  d->qvel[5] = 2.0;  // 2 rad/s about the body's z axis
  mj_forward(m.get(), d.get());
  SensorReader reader(m.get());
  robot_sensors_t msg{};
  reader.Read(d.get(), false, &msg);
  // The site's axes in the body: x = (1, 0, 0), y = (0, 0, 1), z = (0, -1, 0); omega = (0, 0, 2)
  // reads (0, 2, 0).
  EXPECT_NEAR(msg.gyro[0], 0, 1e-12);
  EXPECT_NEAR(msg.gyro[1], 2, 1e-12);
  EXPECT_NEAR(msg.gyro[2], 0, 1e-12);
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(msg.accelerometer[k], 0, 1e-12) << "no step yet";
  for (int step = 0; step < 200; ++step) {
    mj_step(m.get(), d.get());
    reader.Read(d.get(), true, &msg);
    EXPECT_NEAR(msg.gyro[1], 2, 1e-9);
    // omega^2 r = 4 * 0.5 = 2 m/s^2 towards the axis (-x of the site). Over one step the velocity
    // turns by omega h = 0.004 rad: the difference quotient lies half a step behind the frame it
    // is read in, a tangential 2 * sin(0.002) = 0.004 m/s^2.
    EXPECT_NEAR(msg.accelerometer[0], -2.0, 1e-4) << step;
    EXPECT_NEAR(msg.accelerometer[1], 0, 1e-9) << step;
    EXPECT_NEAR(std::abs(msg.accelerometer[2]), 0.004, 1e-4) << step;
  }
}

TEST(SensorReader, H1EncodersAreTheActuatedJointsAndTheAccelerometerDifferencesSimVelocities) {
  const model::ModelPtr m = model::LoadModel(model::ResolveScene("push"));
  model::DataPtr d = model::MakeData(m.get());
  model::ResetToKeyframe(m.get(), d.get(), "home", 3, 0.05);
  mj_forward(m.get(), d.get());
  SensorReader reader(m.get());
  ASSERT_EQ(reader.layout().joint_qpos.size(), static_cast<size_t>(m->nu));
  robot_sensors_t msg{};
  reader.Read(d.get(), false, &msg);
  const int site = mj_name2id(m.get(), mjOBJ_SITE, "imu");
  // An independent path to the same quantities: mj_forward on a copy of each new state.
  model::DataPtr check = model::MakeData(m.get());
  mjtNum previous[6];
  mj_copyData(check.get(), m.get(), d.get());
  mj_forward(m.get(), check.get());
  mj_objectVelocity(m.get(), check.get(), mjOBJ_SITE, site, previous, 0);
  for (int step = 1; step <= 100; ++step) {
    for (int i = 0; i < m->nu; ++i) d->ctrl[i] = 0.2 * std::sin(0.05 * step + i);
    mj_step(m.get(), d.get());
    reader.Read(d.get(), true, &msg);
    ASSERT_EQ(msg.num_joints, m->nu);
    for (int i = 0; i < m->nu; ++i) {
      const int joint = m->actuator_trnid[2 * i];
      EXPECT_EQ(msg.joint_pos[static_cast<size_t>(i)], d->qpos[m->jnt_qposadr[joint]]);
      EXPECT_EQ(msg.joint_vel[static_cast<size_t>(i)], d->qvel[m->jnt_dofadr[joint]]);
      EXPECT_EQ(msg.ctrl[static_cast<size_t>(i)], d->ctrl[i]);
    }
    mj_copyData(check.get(), m.get(), d.get());
    mj_forward(m.get(), check.get());
    mjtNum world[6], local[6];
    mj_objectVelocity(m.get(), check.get(), mjOBJ_SITE, site, world, 0);
    mj_objectVelocity(m.get(), check.get(), mjOBJ_SITE, site, local, 1);
    const mjtNum* rot = check->site_xmat + 9 * site;
    for (int k = 0; k < 3; ++k) {
      double expected = 0;
      for (int r = 0; r < 3; ++r) {
        const double a = (world[3 + r] - previous[3 + r]) / m->opt.timestep - m->opt.gravity[r];
        expected += rot[3 * r + k] * a;
      }
      EXPECT_NEAR(msg.accelerometer[k], expected, 1e-9) << "step " << step << " axis " << k;
      EXPECT_NEAR(msg.gyro[k], local[k], 1e-12);
    }
    std::copy(world, world + 6, previous);
    // The Push box is the scene's: the last free joint (qpos 26..32, dofs 25..30).
    ASSERT_EQ(msg.num_object_qpos, 7);
    EXPECT_EQ(msg.object_qpos[0], d->qpos[m->nq - 7]);
    EXPECT_EQ(msg.object_qvel[5], d->qvel[m->nv - 1]);
  }
}

}  // namespace
}  // namespace hbmpc::sensors
