// The estimator against MuJoCo itself: the shipped scenes stepped under simple controllers, exact
// sensor readings built from mjData (mujoco_sensors.h), the estimate compared with the true state.

#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <Eigen/Geometry>
#include <cmath>
#include <cstdio>
#include <functional>
#include <stdexcept>

#include "model/model.h"
#include "state_estimator/estimator.h"
#include "state_estimator/leg_load.h"
#include "tests/state_estimator/mujoco_sensors.h"

namespace hbmpc::state_estimator {
namespace {

using Vec3 = Eigen::Vector3d;
constexpr double kDeg = M_PI / 180;

model::ModelPtr Scene(const std::string& name) {
  return model::LoadModel(model::AssetsDir() + "/scenes/" + name + ".xml");
}

struct Errors {
  double height_rms = 0, position_rms = 0, orientation_rms = 0, orientation_max = 0;
  double velocity_rms = 0, angular_velocity_rms = 0, joint_mismatch = 0;
  double contact_agreement = 0;
  double lowest_base = 1e9;  // the true pelvis height's minimum: a fallen robot is no test
  int steps = 0;
  void Print(const char* what) const {
    std::printf(
        "%s over %d steps: height RMS %.2e m, position RMS %.2e m, orientation RMS %.3f deg (max "
        "%.3f), velocity RMS %.2e m/s, angular velocity RMS %.2e rad/s, contacts agree %.4f, "
        "lowest pelvis %.3f m\n",
        what, steps, height_rms, position_rms, orientation_rms / kDeg, orientation_max / kDeg,
        velocity_rms, angular_velocity_rms, contact_agreement, lowest_base);
  }
};

struct SimRun {
  const mjModel* m;
  model::DataPtr d;
  Estimator estimator;
  // Sets d->ctrl (and xfrc_applied) before each step, given the simulated time.
  std::function<void(double, mjData*)> control;
  Vec3 gyro_bias = Vec3::Zero();

  explicit SimRun(const mjModel* model, EstimatorConfig config = {})
      : m(model), d(model::MakeData(model)), estimator(model, config) {
    const int key = mj_name2id(m, mjOBJ_KEY, "home");
    mj_resetDataKeyframe(m, d.get(), key);
  }

  // Runs `seconds`; error statistics from `skip` seconds on (the bias settles first).
  Errors Go(double seconds, double skip = 0) {
    const RobotLayout& l = estimator.layout();
    SensorReading first = testing::Now(m, d.get(), l);
    first.gyro += gyro_bias;
    first.has_orientation = true;  // the reset pose is not at rest: gravity alone would tilt it
    estimator.Initialize(first, BaseGuess{d->qpos[0], d->qpos[1], 0.0});
    const int floor = mj_name2id(m, mjOBJ_GEOM, "floor");
    Errors e;
    double h2 = 0, p2 = 0, o2 = 0, v2 = 0, w2 = 0;
    int agree = 0;
    const int steps = static_cast<int>(std::lround(seconds / m->opt.timestep));
    for (int i = 0; i < steps; ++i) {
      if (control) control(d->time, d.get());
      SensorReading r = testing::Step(m, d.get(), l);
      r.gyro += gyro_bias;
      estimator.Update(r, m->opt.timestep);
      if (d->time < skip) continue;
      const Estimate& est = estimator.estimate();
      const Vec3 p(d->qpos[0], d->qpos[1], d->qpos[2]);
      const Vec3 pe(est.qpos[0], est.qpos[1], est.qpos[2]);
      const Eigen::Quaterniond q(d->qpos[3], d->qpos[4], d->qpos[5], d->qpos[6]);
      const Eigen::Quaterniond qe(est.qpos[3], est.qpos[4], est.qpos[5], est.qpos[6]);
      const double angle = q.angularDistance(qe);
      const double dh = pe.z() - p.z();
      h2 += dh * dh;
      p2 += (pe - p).squaredNorm();
      o2 += angle * angle;
      e.orientation_max = std::max(e.orientation_max, angle);
      v2 += (Vec3(est.qvel[0], est.qvel[1], est.qvel[2]) - Vec3(d->qvel[0], d->qvel[1], d->qvel[2]))
                .squaredNorm();
      w2 += (Vec3(est.qvel[3], est.qvel[4], est.qvel[5]) - Vec3(d->qvel[3], d->qvel[4], d->qvel[5]))
                .squaredNorm();
      for (int k = 7; k < m->nq; ++k) {
        e.joint_mismatch = std::max(e.joint_mismatch, std::abs(est.qpos[k] - d->qpos[k]));
      }
      // d's contacts are those of the state the step started from; the estimate's are of the
      // state after it. One step apart, as a detector would be compared with a contact sensor.
      for (int f = 0; f < 2; ++f) {
        agree += est.contact[f] == testing::SoleOnFloor(m, d.get(), l.sole_geoms[f], floor);
      }
      e.lowest_base = std::min(e.lowest_base, d->qpos[2]);
      ++e.steps;
    }
    e.height_rms = std::sqrt(h2 / e.steps);
    e.position_rms = std::sqrt(p2 / e.steps);
    e.orientation_rms = std::sqrt(o2 / e.steps);
    e.velocity_rms = std::sqrt(v2 / e.steps);
    e.angular_velocity_rms = std::sqrt(w2 / e.steps);
    e.contact_agreement = agree / (2.0 * e.steps);
    return e;
  }
};

// The home keyframe's controls hold the pose, with the ankles keeping the centre of mass over the
// feet (held alone, the home pose falls backwards in 1.5 s); `squat`, `twist` and `swing` add
// motion (rad). The controller reads the true state: it is the test's, not the estimator's.
void HomePlus(const mjModel* m, mjData* d, double t, double squat, double twist, double swing) {
  const int key = mj_name2id(m, mjOBJ_KEY, "home");
  mju_copy(d->ctrl, m->key_ctrl + key * m->nu, m->nu);
  const int lf = mj_name2id(m, mjOBJ_SITE, "left_foot"),
            rf = mj_name2id(m, mjOBJ_SITE, "right_foot");
  // subtree_com and site_xpos are of the last step's state: one step late is fine for balance.
  const double ahead =
      d->subtree_com[0] - (0.5 * (d->site_xpos[3 * lf] + d->site_xpos[3 * rf]) + 0.05);
  const double balance = 20 * ahead + 4 * d->qvel[0];
  const double s = std::sin(2 * M_PI * 0.5 * t);
  const auto add = [&](const char* actuator, double value) {
    d->ctrl[mj_name2id(m, mjOBJ_ACTUATOR, actuator)] += value;
  };
  // Hip -a, knee +2a, ankle -a: the shins tilt, the thighs follow, the feet stay flat.
  for (const char* side : {"left", "right"}) {
    const std::string p(side);
    add((p + "_hip_pitch").c_str(), -squat * (1 - std::cos(2 * M_PI * 0.5 * t)));
    add((p + "_knee").c_str(), 2 * squat * (1 - std::cos(2 * M_PI * 0.5 * t)));
    add((p + "_ankle").c_str(), -squat * (1 - std::cos(2 * M_PI * 0.5 * t)));
  }
  add("left_ankle", balance);
  add("right_ankle", balance);
  add("torso", twist * std::sin(2 * M_PI * 0.8 * t));
  add("left_shoulder_pitch", swing * s);
  add("right_shoulder_pitch", -swing * s);
}

TEST(EstimatorMuJoCoTest, StandingInTheHomePoseIsEstimatedClosely) {
  const model::ModelPtr m = Scene("stand");
  SimRun run(m.get());
  run.control = [&](double t, mjData* d) { HomePlus(m.get(), d, t, 0, 0, 0); };
  const Errors e = run.Go(3.0);
  e.Print("stand, home pose");
  // Not zero: the home keyframe is not at rest (it drops 2.5 cm and rocks on its heels in the
  // first 0.2 s), and MuJoCo turns the pelvis with the step's new velocity where the gyro reads
  // the old one. Measured: height 0.8 mm, orientation 0.11 deg RMS (0.55 max, in the first
  // 0.2 s), velocity 7 mm/s, angular velocity 9e-3 rad/s.
  EXPECT_LT(e.height_rms, 2e-3);
  EXPECT_LT(e.position_rms, 0.01);
  EXPECT_LT(e.orientation_max, 1 * kDeg);
  EXPECT_LT(e.orientation_rms, 0.2 * kDeg);
  EXPECT_LT(e.velocity_rms, 0.02);
  EXPECT_LT(e.angular_velocity_rms, 0.02);
  EXPECT_EQ(e.joint_mismatch, 0.0);
  EXPECT_EQ(e.contact_agreement, 1.0);
}

TEST(EstimatorMuJoCoTest, SquattingTwistingAndPushedRobotMeetsTheWalkTargets) {
  const model::ModelPtr m = Scene("walk");
  SimRun run(m.get());
  const int pelvis = mj_name2id(m.get(), mjOBJ_BODY, "pelvis");
  run.control = [&](double t, mjData* d) {
    HomePlus(m.get(), d, t, 0.05, 0.3, 0.4);
    // A push on the pelvis, 1.5-1.6 s: 3 N s forward.
    d->xfrc_applied[6 * pelvis + 0] = (t >= 1.5 && t < 1.6) ? 30.0 : 0.0;
  };
  const Errors e = run.Go(6.0);
  e.Print("walk scene, squat + torso twist + arm swing + push");
  // Walk's targets (issue 20): base linear velocity RMS 0.05 m/s, orientation RMS 1 deg, height
  // RMS 1 cm.
  EXPECT_LT(e.velocity_rms, 0.05);
  EXPECT_LT(e.orientation_rms, 1 * kDeg);
  EXPECT_LT(e.height_rms, 0.01);
  // The torso joint turns at up to 0.5 * 2 pi 0.8 = 2.5 rad/s between the IMU and the pelvis: a
  // pelvis rate taken from the gyro without the torso joint's share would be off by that.
  EXPECT_LT(e.angular_velocity_rms, 0.02);
  EXPECT_GT(e.contact_agreement, 0.95);
}

// Both feet stand still: the yaw-rate bias is learnt too (walking, it is held: Estimator).
TEST(EstimatorMuJoCoTest, StandingRobotWithAKnownGyroBias) {
  const model::ModelPtr m = Scene("stand");
  SimRun run(m.get());
  run.control = [&](double t, mjData* d) { HomePlus(m.get(), d, t, 0, 0, 0); };
  run.gyro_bias = Vec3(0.01, -0.02, 0.005);
  const Errors e = run.Go(20.0, /*skip=*/1.0);
  e.Print("stand, gyro bias (0.01, -0.02, 0.005) rad/s");
  const Vec3 found = run.estimator.filter().gyro_bias();
  std::printf("bias found: %.5f %.5f %.5f\n", found.x(), found.y(), found.z());
  EXPECT_LT((found - run.gyro_bias).norm(), 1e-3);
  EXPECT_LT(e.orientation_max, 1 * kDeg);
}

TEST(EstimatorMuJoCoTest, AtRestGravityAloneGivesRollAndPitch) {
  const model::ModelPtr m = Scene("stand");
  SimRun run(m.get());
  run.control = [&](double t, mjData* d) { HomePlus(m.get(), d, t, 0, 0, 0); };
  run.Go(3.0);  // settled, balanced
  mjData* d = run.d.get();
  // Read at rest without the IMU's own orientation: tilt from the accelerometer, yaw and x, y
  // from the guess (the first corrections move x by well under a millimetre).
  Estimator fresh(m.get());
  SensorReading r = testing::Now(m.get(), d, fresh.layout());
  ASSERT_LT(r.accel.norm() - 9.81, 0.05);  // at rest
  const Eigen::Quaterniond truth(d->qpos[3], d->qpos[4], d->qpos[5], d->qpos[6]);
  const Eigen::Matrix3d rt = truth.toRotationMatrix();
  const double yaw = std::atan2(rt(1, 0), rt(0, 0));
  fresh.Initialize(r, BaseGuess{d->qpos[0], d->qpos[1], yaw});
  const Eigen::Quaterniond estimate(fresh.BaseRotation());
  EXPECT_LT(truth.angularDistance(estimate), 0.2 * kDeg);
  EXPECT_NEAR(fresh.BasePosition().z(), d->qpos[2], 3e-3);  // the soles on the floor
  EXPECT_NEAR(fresh.BasePosition().x(), d->qpos[0], 1e-3);
  // A wrong yaw guess shows as that yaw, nothing else.
  Estimator turned(m.get());
  turned.Initialize(r, BaseGuess{d->qpos[0], d->qpos[1], yaw + 0.3});
  EXPECT_NEAR(Eigen::Quaterniond(turned.BaseRotation()).angularDistance(truth), 0.3, 0.01);
}

TEST(EstimatorMuJoCoTest, ServoTorquesTellEachFootsLoadStanding) {
  const model::ModelPtr m = Scene("stand");
  SimRun run(m.get());
  run.control = [&](double t, mjData* d) { HomePlus(m.get(), d, t, 0, 0, 0); };
  run.Go(2.0);
  mjData* d = run.d.get();
  const RobotLayout& l = run.estimator.layout();
  const SensorReading r = testing::Now(m.get(), d, l);  // mj_forward: d's contacts are current
  LegLoad load(m.get(), l);
  const double* x = d->xmat + 9 * l.base_body;
  Eigen::Matrix3d base;
  base << x[0], x[1], x[2], x[3], x[4], x[5], x[6], x[7], x[8];
  const std::array<Vec3, 2> forces = load.Forces(r.joint_pos, r.joint_vel, r.ctrl, base);
  // MuJoCo's contact forces on each sole, world z.
  std::array<double, 2> truth{0, 0};
  for (int c = 0; c < d->ncon; ++c) {
    double local[6], world[3];
    mj_contactForce(m.get(), d, c, local);
    mju_mulMatTVec(world, d->contact[c].frame, local, 3, 3);
    for (int f = 0; f < 2; ++f) {
      if (d->contact[c].geom1 == l.sole_geoms[f] || d->contact[c].geom2 == l.sole_geoms[f]) {
        truth[f] += std::abs(world[2]);
      }
    }
  }
  std::printf(
      "standing loads: estimated %.1f %.1f N, MuJoCo's contacts %.1f %.1f N, weight %.1f N\n",
      forces[0].z(), forces[1].z(), truth[0], truth[1], load.weight());
  // Quasi-static (the legs' own dynamics left out): measured 15 % under, standing.
  for (int f = 0; f < 2; ++f) EXPECT_NEAR(forces[f].z(), truth[f], 0.25 * truth[f]);
  EXPECT_GT(truth[0] + truth[1], 0.9 * load.weight());
}

TEST(EstimatorMuJoCoTest, AModelWithoutTheImuSiteIsRefusedByName) {
  const model::ModelPtr m = Scene("stand");
  RobotNames names;
  names.imu_site = "chest_imu";
  try {
    Estimator e(m.get(), {}, names);
    FAIL() << "no error";
  } catch (const std::runtime_error& err) {
    EXPECT_NE(std::string(err.what()).find("site 'chest_imu'"), std::string::npos) << err.what();
  }
}

}  // namespace
}  // namespace hbmpc::state_estimator
