// Residual entries at constructed states against hand-worked numbers. Where a test edits sensor
// values by hand (SyntheticInputs), the residual is checked as the function of sensordata it is.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <span>
#include <vector>

#include "costs/h1_task_cost.h"
#include "costs/push_cost.h"
#include "costs/task_cost.h"
#include "rewards/reward.h"
#include "tests/costs/h1_scene.h"

namespace hbmpc::costs {
namespace {

using testing::H1Scene;
using testing::ResidualAt;
using testing::TermOffset;

// The `home` keyframe's hinge angles (HumanoidBench qpos0): each leg 0 0 −0.4 0.8 −0.4, torso and
// arms 0.
const double kHomeJoints[19] = {0, 0, -0.4, 0.8, -0.4, 0, 0, -0.4, 0.8, -0.4,
                                0, 0, 0,    0,   0,    0, 0, 0,    0};

double StandingOf(double h) { return h / std::sqrt(h * h + 0.45 * 0.45) - 0.4; }

const double* Sensor(const H1Scene& scene, const char* name) {
  return scene.d->sensordata + scene.m->sensor_adr[mj_name2id(scene.m.get(), mjOBJ_SENSOR, name)];
}

class EveryTask : public ::testing::TestWithParam<const char*> {};

TEST_P(EveryTask, PostureIsZeroAtHomeAndTracksEachJoint) {
  H1Scene scene(GetParam());
  const auto cost = MakeTaskCost(scene.m.get(), GetParam(), "shaped");
  const int posture = TermOffset(*cost, "posture");
  std::vector<double> r = ResidualAt(*cost, scene.m.get(), scene.Inputs());
  for (int i = 0; i < 19; ++i) EXPECT_EQ(r[posture + i], 0.0) << i;

  scene.d->qpos[7 + 3] = 0.8 + 0.25;  // left knee
  scene.d->qpos[7 + 12] = 0.1;        // left shoulder roll
  scene.Forward();
  r = ResidualAt(*cost, scene.m.get(), scene.Inputs());
  for (int i = 0; i < 19; ++i) {
    const double expected = i == 3 ? 0.25 : i == 12 ? 0.1 : 0.0;
    EXPECT_NEAR(r[posture + i], expected, 1e-15) << i;
  }
}

TEST_P(EveryTask, ControlIsCtrlMinusTheKeyframeAngles) {
  H1Scene scene(GetParam());
  const auto cost = MakeTaskCost(scene.m.get(), GetParam(), "shaped");
  for (int i = 0; i < 19; ++i) scene.d->ctrl[i] = 0.05 * (i - 9);
  const std::vector<double> r = ResidualAt(*cost, scene.m.get(), scene.Inputs());
  const int control = TermOffset(*cost, "control");
  for (int i = 0; i < 19; ++i) {
    EXPECT_NEAR(r[control + i], 0.05 * (i - 9) - kHomeJoints[i], 1e-15) << i;
  }
}

TEST_P(EveryTask, UprightIsZeroAtHomeAndHandWorkedWhenTilted) {
  H1Scene scene(GetParam());
  const auto cost = MakeTaskCost(scene.m.get(), GetParam(), "shaped");
  const int upright = TermOffset(*cost, "upright");
  std::vector<double> r = ResidualAt(*cost, scene.m.get(), scene.Inputs());
  for (int i = 0; i < 8; ++i) EXPECT_NEAR(r[upright + i], 0.0, 1e-12) << i;

  ResidualInputs in = scene.SyntheticInputs();
  scene.SensorInCopy("torso_zaxis")[2] = 0.8;
  scene.SensorInCopy("pelvis_zaxis")[2] = 0.6;
  double* right = scene.SensorInCopy("right_foot_zaxis");
  right[0] = 0.6, right[1] = 0.0, right[2] = 0.8;
  double* left = scene.SensorInCopy("left_foot_zaxis");
  left[0] = 0.0, left[1] = -0.6, left[2] = 0.8;
  const double h = 1.1;
  scene.SensorInCopy("torso_subtreecom")[2] = h;
  r = ResidualAt(*cost, scene.m.get(), in);
  const double s = StandingOf(h);
  // Walk clamps h at 0 only, so all three tasks share standing here.
  const double expected[8] = {-0.2,           0.3 * -0.4, 0.1 * s * 0.6,  0,
                              0.1 * s * -0.2, 0,          0.1 * s * -0.6, 0.1 * s * -0.2};
  for (int i = 0; i < 8; ++i) EXPECT_NEAR(r[upright + i], expected[i], 1e-14) << i;
}

// Feet at y = ±0.2 (segment half-length 0.2 − 0.05 = 0.15), torso COM at height 1.2.
class Balance : public ::testing::TestWithParam<const char*> {
 protected:
  void SetUp() override {
    cost_ = MakeTaskCost(scene_.m.get(), GetParam(), "shaped");
    in_ = scene_.SyntheticInputs();
    double* left = scene_.SensorInCopy("left_foot_pos");
    left[0] = 0.0, left[1] = 0.2, left[2] = 0.02;
    double* right = scene_.SensorInCopy("right_foot_pos");
    right[0] = 0.0, right[1] = -0.2, right[2] = 0.03;
    scene_.SensorInCopy("torso_subtreecom")[2] = 1.2;
  }
  // Balance residual with the torso COM at (x, y) moving at (vx, vy).
  std::vector<double> At(double x, double y, double vx, double vy) {
    double* com = scene_.SensorInCopy("torso_subtreecom");
    com[0] = x, com[1] = y;
    double* vel = scene_.SensorInCopy("torso_subtreelinvel");
    vel[0] = vx, vel[1] = vy;
    const std::vector<double> r = ResidualAt(*cost_, scene_.m.get(), in_);
    const int b = TermOffset(*cost_, "balance");
    return {r[b], r[b + 1]};
  }

  H1Scene scene_{"push"};  // has every sensor; the task decides the terms
  std::unique_ptr<Cost> cost_;
  ResidualInputs in_;
};

TEST_P(Balance, ZeroWhenTheCapturePointLiesBetweenTheFeet) {
  for (double y : {0.0, 0.1, -0.149}) {
    const std::vector<double> b = At(0.0, y, 0.0, 0.0);
    EXPECT_NEAR(b[0], 0.0, 1e-15) << y;
    EXPECT_NEAR(b[1], 0.0, 1e-15) << y;
  }
  // The COM ahead of the feet but moving back so that cp = com + 0.3 v is between them.
  const std::vector<double> b = At(0.06, 0.05, -0.2, 0.0);
  EXPECT_NEAR(b[0], 0.0, 1e-15);
  EXPECT_NEAR(b[1], 0.0, 1e-15);
}

TEST_P(Balance, HandWorkedOffsets) {
  const double s = StandingOf(1.2);
  // In front of the centre: the whole offset.
  std::vector<double> b = At(0.1, 0.0, 0.0, 0.0);
  EXPECT_NEAR(b[0], 0.1 * s, 1e-15);
  EXPECT_NEAR(b[1], 0.0, 1e-15);
  // Beyond the right foot's end: projected onto y = −0.15.
  b = At(0.0, -0.5, 0.0, 0.0);
  EXPECT_NEAR(b[0], 0.0, 1e-15);
  EXPECT_NEAR(b[1], -0.35 * s, 1e-15);
  // Velocity moves the capture point: 0.3 · 0.5 = 0.15 ahead, 0.3 · 1 = 0.3 left of 0.
  b = At(0.0, 0.0, 0.5, 1.0);
  EXPECT_NEAR(b[0], 0.15 * s, 1e-15);
  EXPECT_NEAR(b[1], (0.3 - 0.15) * s, 1e-15);
}

TEST_P(EveryTask, MoveFeetIsComVelocityMinusMeanFootVelocity) {
  H1Scene scene(GetParam());
  const auto cost = MakeTaskCost(scene.m.get(), GetParam(), "shaped");
  const ResidualInputs in = scene.SyntheticInputs();
  double* v = scene.SensorInCopy("pelvis_subtreelinvel");
  v[0] = 0.4, v[1] = 0.2;
  v = scene.SensorInCopy("torso_subtreelinvel");
  v[0] = 0.2, v[1] = 0.0;
  v = scene.SensorInCopy("right_foot_linvel");
  v[0] = 0.1, v[1] = 0.0;
  v = scene.SensorInCopy("left_foot_linvel");
  v[0] = 0.3, v[1] = 0.2;
  scene.SensorInCopy("torso_subtreecom")[2] = 1.0;
  const std::vector<double> r = ResidualAt(*cost, scene.m.get(), in);
  const int move = TermOffset(*cost, "move_feet");
  // com_vel (0.3, 0.1) − ½(0.4, 0.2) = (0.1, 0).
  EXPECT_NEAR(r[move], 0.1 * StandingOf(1.0), 1e-15);
  EXPECT_NEAR(r[move + 1], 0.0, 1e-15);
}

TEST_P(EveryTask, HbIsMaxRewardMinusTheHumanoidBenchReward) {
  H1Scene scene(GetParam());
  const auto kind = rewards::ParseTaskKind(GetParam());
  const auto cost = MakeTaskCost(scene.m.get(), GetParam(), "hb");
  scene.d->qvel[0] = 0.7;  // move so that Stand's and Walk's velocity factors are not trivial
  scene.Forward();
  const rewards::Reward reward(scene.m.get(), kind);
  rewards::Goals goals;
  goals.push_target = {0.85, 0.0, 1.0};  // the push keyframe's marker
  const double r_hb =
      reward
          .Compute(std::span<const double>(scene.d->sensordata, scene.m->nsensordata),
                   std::span<const double>(scene.d->ctrl, scene.m->nu), goals)
          .reward;
  const double r_max = kind == rewards::TaskKind::kPush ? 1000.0 : 1.0;
  const std::vector<double> r = ResidualAt(*cost, scene.m.get(), scene.Inputs());
  EXPECT_DOUBLE_EQ(r[0], r_max - r_hb);
  EXPECT_GT(r[0], 0.0);
}

INSTANTIATE_TEST_SUITE_P(Tasks, EveryTask, ::testing::Values("stand", "walk", "push"));
INSTANTIATE_TEST_SUITE_P(Tasks, Balance, ::testing::Values("stand", "walk", "push"));

// Friction: per foot, max(0, |F_h| − ratio·|F_v| − 15 N) / (51.65 kg · g), with F the foot force
// sensor in the foot site's frame and "vertical" world z. A flat foot (site frame = world) pushing
// 300 N down and 200 N sideways uses 0.67 of its normal force: at ratio 0.4 that is 200 − 120 − 15
// = 65 N too much (|F_h| smoothed: sqrt(200² + 1) − 1); a foot tilted 90° about x (its y axis is
// world z) reads the same force on other axes; a lightly used foot costs nothing.
TEST(WalkFrictionResidual, IsTheFootForceOutsideTheCone) {
  H1Scene scene("walk");
  const auto cost = MakeTaskCost(scene.m.get(), "walk", "shaped");
  const int friction = TermOffset(*cost, "friction");
  ResidualInputs in = scene.SyntheticInputs();
  const double weight = 51.65 * 9.81;
  auto set = [&](const char* name, double x, double y, double z) {
    double* s = scene.SensorInCopy(name);
    s[0] = x, s[1] = y, s[2] = z;
  };
  set("left_foot_xaxis", 1, 0, 0);
  set("left_foot_zaxis", 0, 0, 1);
  set("left_foot_force", 0, 200, -300);
  // Right foot: x axis along world x, z axis along world −y, so its y axis (z × x) is world z.
  set("right_foot_xaxis", 1, 0, 0);
  set("right_foot_zaxis", 0, -1, 0);
  set("right_foot_force", 200, 300, 0);
  std::vector<double> r = ResidualAt(*cost, scene.m.get(), in);
  const double excess = std::sqrt(200.0 * 200.0 + 1.0) - 1.0 - 0.4 * 300.0 - 15.0;
  EXPECT_NEAR(r[friction], excess / weight, 1e-12);
  EXPECT_NEAR(r[friction + 1], excess / weight, 1e-12);

  set("left_foot_force", 0, 100, -300);  // 100 − 120 − 15 < 0: inside the cone
  cost->SetParameter("goal.friction_ratio", 0.2);
  r = ResidualAt(*cost, scene.m.get(), in);
  EXPECT_NEAR(r[friction], (std::sqrt(100.0 * 100.0 + 1.0) - 1.0 - 60.0 - 15.0) / weight, 1e-12);
  cost->SetParameter("goal.friction_ratio", 0.4);
  r = ResidualAt(*cost, scene.m.get(), in);
  EXPECT_EQ(r[friction], 0.0);
  EXPECT_THROW(cost->SetParameter("goal.friction_ratio", 0.0), std::invalid_argument);
}

TEST(StandResidual, HeadHeightAboveTheFeetAtHome) {
  H1Scene scene("stand");
  const auto cost = MakeTaskCost(scene.m.get(), "stand", "shaped");
  const std::vector<double> r = ResidualAt(*cost, scene.m.get(), scene.Inputs());
  // From mjData's site positions, not the sensors: head z − mean foot z − 1.65.
  const mjModel* m = scene.m.get();
  const double* xpos = scene.d->site_xpos;
  const double head = xpos[3 * mj_name2id(m, mjOBJ_SITE, "head") + 2];
  const double feet = 0.5 * (xpos[3 * mj_name2id(m, mjOBJ_SITE, "left_foot") + 2] +
                             xpos[3 * mj_name2id(m, mjOBJ_SITE, "right_foot") + 2]);
  EXPECT_NEAR(r[TermOffset(*cost, "height")], head - feet - 1.65, 1e-12);
  // assets/README.md: head 1.680, foot sites 1.9 cm above the floor.
  EXPECT_NEAR(r[TermOffset(*cost, "height")], 1.680 - 0.019 - 1.65, 2e-3);
}

TEST(StandResidual, VelocitiesAreTheTorsoSubtreeAndTheRobotHinges) {
  H1Scene scene("stand");
  const auto cost = MakeTaskCost(scene.m.get(), "stand", "shaped");
  for (int i = 0; i < 19; ++i) scene.d->qvel[6 + i] = 0.01 * (i + 1);
  scene.d->qvel[0] = 0.3;  // base moving forward: the whole robot's COM moves with it
  scene.Forward();
  const std::vector<double> r = ResidualAt(*cost, scene.m.get(), scene.Inputs());
  const int joint = TermOffset(*cost, "joint_velocity");
  for (int i = 0; i < 19; ++i) EXPECT_EQ(r[joint + i], 0.01 * (i + 1)) << i;
  const int com = TermOffset(*cost, "com_velocity");
  const double* torso = Sensor(scene, "torso_subtreelinvel");
  EXPECT_EQ(r[com], torso[0]);
  EXPECT_EQ(r[com + 1], torso[1]);
  EXPECT_GT(r[com], 0.2);
}

class WalkResidual : public ::testing::Test {
 protected:
  H1Scene scene_{"walk"};
  std::unique_ptr<Cost> cost_ = MakeTaskCost(scene_.m.get(), "walk", "shaped");
  double standing_ = StandingOf(Sensor(scene_, "torso_subtreecom")[2]);
};

TEST_F(WalkResidual, AtRestTheWalkTermIsMinusStandingTimesSpeed) {
  std::vector<double> r = ResidualAt(*cost_, scene_.m.get(), scene_.Inputs());
  const int walk = TermOffset(*cost_, "walk");
  EXPECT_NEAR(r[walk], -standing_ * 1.0, 1e-12);
  cost_->SetParameter("goal.speed", 2.5);
  r = ResidualAt(*cost_, scene_.m.get(), scene_.Inputs());
  EXPECT_NEAR(r[walk], -standing_ * 2.5, 1e-12);
  // With com_vel = (1, 0) along the heading (1, 0): standing · (1 − 2.5).
  const ResidualInputs in = scene_.SyntheticInputs();
  double* v = scene_.SensorInCopy("pelvis_subtreelinvel");
  v[0] = 1.2, v[1] = 0.4;
  v = scene_.SensorInCopy("torso_subtreelinvel");
  v[0] = 0.8, v[1] = -0.4;
  r = ResidualAt(*cost_, scene_.m.get(), in);
  EXPECT_NEAR(r[walk], standing_ * (1.0 - 2.5), 1e-12);
}

// goal.speed_offset moves only the walk term's aim; the hb term keeps the commanded speed v*.
TEST_F(WalkResidual, SpeedOffsetRaisesTheWalkAimButNotTheRewardsSpeed) {
  const int walk = TermOffset(*cost_, "walk");
  const int hb = TermOffset(*cost_, "hb");
  const std::vector<double> before = ResidualAt(*cost_, scene_.m.get(), scene_.Inputs());
  cost_->SetParameter("goal.speed_offset", 0.15);
  const std::vector<double> after = ResidualAt(*cost_, scene_.m.get(), scene_.Inputs());
  EXPECT_NEAR(after[walk], -standing_ * 1.15, 1e-12);
  EXPECT_EQ(after[hb], before[hb]);
  EXPECT_THROW(cost_->SetParameter("goal.speed_offset", 1.5), std::invalid_argument);
}

TEST_F(WalkResidual, FaceForwardIsZeroWhenFacingTheGoalDirection) {
  const int face = TermOffset(*cost_, "face_forward");
  std::vector<double> r = ResidualAt(*cost_, scene_.m.get(), scene_.Inputs());
  EXPECT_NEAR(r[face], 0.0, 1e-12);
  EXPECT_NEAR(r[face + 1], 0.0, 1e-12);
  // Goal 90° (world y) while facing x: (1 − 0, 0 − 1) · standing.
  cost_->SetParameter("goal.direction", 90.0);
  r = ResidualAt(*cost_, scene_.m.get(), scene_.Inputs());
  EXPECT_NEAR(r[face], standing_, 1e-12);
  EXPECT_NEAR(r[face + 1], -standing_, 1e-12);
  // Turn the whole robot by 30° about z and ask for 30°.
  const double half = 15.0 * std::numbers::pi / 180.0;
  scene_.d->qpos[3] = std::cos(half);
  scene_.d->qpos[6] = std::sin(half);
  scene_.Forward();
  cost_->SetParameter("goal.direction", 30.0);
  r = ResidualAt(*cost_, scene_.m.get(), scene_.Inputs());
  EXPECT_NEAR(r[face], 0.0, 1e-12);
  EXPECT_NEAR(r[face + 1], 0.0, 1e-12);
  // Facing 30° but asked for 0°.
  cost_->SetParameter("goal.direction", 0.0);
  r = ResidualAt(*cost_, scene_.m.get(), scene_.Inputs());
  EXPECT_NEAR(r[face], (std::cos(2 * half) - 1.0) * standing_, 1e-12);
  EXPECT_NEAR(r[face + 1], std::sin(2 * half) * standing_, 1e-12);
}

TEST_F(WalkResidual, HeightsAtHome) {
  const std::vector<double> r = ResidualAt(*cost_, scene_.m.get(), scene_.Inputs());
  EXPECT_NEAR(r[TermOffset(*cost_, "height")], Sensor(scene_, "torso_subtreecom")[2] - 1.25, 1e-15);
  // Mean foot site z (≈ 0.019) − pelvis z (0.98) − 0.2.
  const double feet =
      0.5 * (Sensor(scene_, "left_foot_pos")[2] + Sensor(scene_, "right_foot_pos")[2]);
  EXPECT_NEAR(r[TermOffset(*cost_, "pelvis_feet")], feet - 0.98 - 0.2, 1e-12);
  EXPECT_NEAR(r[TermOffset(*cost_, "pelvis_feet")], 0.019 - 0.98 - 0.2, 2e-3);
}

TEST_F(WalkResidual, StandingIsClampedForATorsoBelowTheFloor) {
  const ResidualInputs in = scene_.SyntheticInputs();
  scene_.SensorInCopy("torso_subtreecom")[2] = -0.3;
  const std::vector<double> r = ResidualAt(*cost_, scene_.m.get(), in);
  // standing(0) = −0.4 multiplies the walk term: −0.4 · (0 − 1).
  EXPECT_NEAR(r[TermOffset(*cost_, "walk")], 0.4, 1e-15);
}

TEST(PushResidual, GoalAndHandDistancesFollowTheTarget) {
  H1Scene scene("push");
  const auto cost = MakeTaskCost(scene.m.get(), "push", "shaped");
  const int goal = TermOffset(*cost, "goal_distance");
  const double standing = StandingOf(Sensor(scene, "torso_subtreecom")[2]);
  // Box at (0.7, 0, 1), target from the keyframe at (0.85, 0, 1).
  std::vector<double> r = ResidualAt(*cost, scene.m.get(), scene.Inputs());
  EXPECT_NEAR(r[goal], -0.15 * standing, 1e-12);
  EXPECT_NEAR(r[goal + 1], 0.0, 1e-12);
  EXPECT_NEAR(r[goal + 2], 0.0, 1e-12);
  const double target[3] = {0.9, 0.3, 1.1};
  cost->SetTarget(target);
  r = ResidualAt(*cost, scene.m.get(), scene.Inputs());
  EXPECT_NEAR(r[goal], -0.2 * standing, 1e-12);
  EXPECT_NEAR(r[goal + 1], -0.3 * standing, 1e-12);
  EXPECT_NEAR(r[goal + 2], -0.1 * standing, 1e-12);
  const double* box = Sensor(scene, "box_pos");
  const double* left = Sensor(scene, "left_hand_pos");
  const double* right = Sensor(scene, "right_hand_pos");
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(r[TermOffset(*cost, "left_hand_box") + i], left[i] - box[i]);
    EXPECT_EQ(r[TermOffset(*cost, "right_hand_box") + i], right[i] - box[i]);
  }
  // The hb term sees the new target too: r_push = −0.1·‖left − box‖ − ‖box − target‖.
  const auto hb = MakeTaskCost(scene.m.get(), "push", "hb");
  hb->SetTarget(target);
  const double hand = std::sqrt(std::pow(left[0] - box[0], 2) + std::pow(left[1] - box[1], 2) +
                                std::pow(left[2] - box[2], 2));
  const double goal_dist = std::sqrt(0.2 * 0.2 + 0.3 * 0.3 + 0.1 * 0.1);
  EXPECT_NEAR(ResidualAt(*hb, scene.m.get(), scene.Inputs())[0], 1000.0 + 0.1 * hand + goal_dist,
              1e-9);
}

TEST(PushResidual, HandOffsetAimsBehindTheBoxAsSeenFromTheTarget) {
  H1Scene scene("push");
  const auto cost = MakeTaskCost(scene.m.get(), "push", "shaped");
  const double* box = Sensor(scene, "box_pos");
  const double* left = Sensor(scene, "left_hand_pos");
  const double* right = Sensor(scene, "right_hand_pos");
  const int l = TermOffset(*cost, "left_hand_box"), rh = TermOffset(*cost, "right_hand_box");
  // A target 0.3 m nearer to the robot than the box (and 0.4 m to its left): the hands aim
  // 0.1 m beyond the box along (box − target), i.e. at its far face, to pull it.
  const double target[3] = {box[0] - 0.3, box[1] + 0.4, 1.0};
  cost->SetTarget(target);
  cost->SetParameter("goal.hand_offset", 0.1);
  const double scale = 0.1 / std::sqrt(0.3 * 0.3 + 0.4 * 0.4 + 0.02 * 0.02);
  const double aim[3] = {box[0] + scale * 0.3, box[1] - scale * 0.4, box[2]};
  std::vector<double> r = ResidualAt(*cost, scene.m.get(), scene.Inputs());
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(r[l + i], left[i] - aim[i], 1e-12) << i;
    EXPECT_NEAR(r[rh + i], right[i] - aim[i], 1e-12) << i;
  }
  // 0.1 m from the box centre, almost exactly (the 2 cm smoothing is 0.1 % of 0.5 m).
  EXPECT_NEAR(std::hypot(aim[0] - box[0], aim[1] - box[1]), 0.1, 1e-4);
  // At the target the offset fades out instead of flipping direction.
  const double at_box[3] = {box[0], box[1], box[2]};
  cost->SetTarget(at_box);
  r = ResidualAt(*cost, scene.m.get(), scene.Inputs());
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(r[l + i], left[i] - box[i], 1e-12) << i;
  // 0 is the table's term.
  cost->SetTarget(target);
  cost->SetParameter("goal.hand_offset", 0.0);
  r = ResidualAt(*cost, scene.m.get(), scene.Inputs());
  for (int i = 0; i < 3; ++i) EXPECT_EQ(r[l + i], left[i] - box[i]) << i;
}

TEST(PushResidual, BasePositionAndRobotOnlyJointVelocity) {
  H1Scene scene("push");
  const auto cost = MakeTaskCost(scene.m.get(), "push", "shaped");
  const int base = TermOffset(*cost, "base_position");
  std::vector<double> r = ResidualAt(*cost, scene.m.get(), scene.Inputs());
  for (int i = 0; i < 7; ++i) EXPECT_EQ(r[base + i], 0.0) << i;
  scene.d->qpos[0] = 0.1;
  scene.d->qpos[2] = 0.98 - 0.05;
  for (int i = 25; i < 31; ++i) scene.d->qvel[i] = 1.0;  // the box's free joint
  scene.d->qvel[6 + 18] = -0.5;                          // right elbow
  scene.Forward();
  r = ResidualAt(*cost, scene.m.get(), scene.Inputs());
  EXPECT_NEAR(r[base], 0.1, 1e-15);
  EXPECT_NEAR(r[base + 2], -0.05, 1e-15);
  const int joint = TermOffset(*cost, "joint_velocity");
  for (int i = 0; i < 18; ++i) EXPECT_EQ(r[joint + i], 0.0) << i;
  EXPECT_EQ(r[joint + 18], -0.5);
}

}  // namespace
}  // namespace hbmpc::costs
