// Stand and Walk rewards on the real scenes, posed by hand; every expected value is worked out in
// the comment beside it from the formulas of humanoidbench.md.

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <thread>
#include <vector>

#include "rewards/reward.h"
#include "tests/rewards/scene_fixture.h"
#include "tests/support/allocation_counter.h"

namespace hbmpc::rewards {
namespace {

using testing::PosedScene;

constexpr double kTol = 1e-12;

class StandWalkRewardTest : public ::testing::Test {
 protected:
  StandWalkRewardTest()
      : scene_("stand"),
        stand_(scene_.m.get(), TaskKind::kStand),
        walk_(scene_.m.get(), TaskKind::kWalk),
        stand_port_(scene_.m.get(), TaskKind::kStand, RewardVariant::kMjpcPort),
        walk_port_(scene_.m.get(), TaskKind::kWalk, RewardVariant::kMjpcPort) {}

  RewardResult Score(const Reward& reward, const Goals& goals = {}) const {
    return reward.Compute(scene_.sensordata(), scene_.ctrl(), goals);
  }

  PosedScene scene_;
  Reward stand_, walk_, stand_port_, walk_port_;
};

// home: head z 1.680 ≥ 1.65 → standing 1; torso z axis (0, 0, 1) → upright 1; ctrl = q and
// q̇ = 0 → every force 0 → small_control (4 + 1)/5 = 1; com velocity 0 → dont_move 1.
// Stand r = 1. Walk: vx = 0 is a full margin below v* = 1 → tolerance 0 → move (0 + 1)/6 = 1/6.
TEST_F(StandWalkRewardTest, HomeStandsUprightAndStill) {
  EXPECT_NEAR(scene_.d->sensordata[stand_.sensors().head_pos + 2], 1.680, 5e-4);
  const RewardResult stand = Score(stand_);
  EXPECT_DOUBLE_EQ(stand[Factor::kStanding], 1.0);
  EXPECT_DOUBLE_EQ(stand[Factor::kUpright], 1.0);
  EXPECT_DOUBLE_EQ(stand[Factor::kStandReward], 1.0);
  EXPECT_DOUBLE_EQ(stand[Factor::kSmallControl], 1.0);
  EXPECT_DOUBLE_EQ(stand[Factor::kDontMove], 1.0);
  EXPECT_DOUBLE_EQ(stand.reward, 1.0);
  EXPECT_TRUE(std::isnan(stand[Factor::kMove]));
  EXPECT_TRUE(std::isnan(stand[Factor::kGoalDist]));

  const RewardResult walk = Score(walk_);
  EXPECT_DOUBLE_EQ(walk[Factor::kMove], 1.0 / 6.0);
  EXPECT_DOUBLE_EQ(walk.reward, 1.0 / 6.0);
  EXPECT_TRUE(std::isnan(walk[Factor::kDontMove]));

  EXPECT_FALSE(stand_.Terminated(scene_.qpos(), stand));
  EXPECT_FALSE(walk_.Terminated(scene_.qpos(), walk));
}

// Lying on its back: pelvis at z 0.15, turned −90° about y (quat (cos 45°, 0, −sin 45°, 0)), so the
// body x axis points up and the body z axis along world −x. The head site, 0.7 up the torso (torso
// joint 0, torso_link at the pelvis origin), lands at (−0.7, 0, 0.15): head z 0.15.
//   standing = 0.1^(((1.65 − 0.15)/0.4125)²) = 0.1^(3.6364²) = 0.1^13.223 ≈ 5.98e-14
//     (gaussian with v 0.1: exp(−½(d·sqrt(−2 ln 0.1))²) = 0.1^(d²))
//   upright: torso z axis z = 0 → 1 − (0.9 − 0)/1.9 = 1/1.9 = 0.526316
//   terminated: pelvis 0.15 < 0.2.
TEST_F(StandWalkRewardTest, LyingOnItsBackScoresNothingAndTerminates) {
  double* base = scene_.JointQpos("free_base");
  base[0] = 0;
  base[1] = 0;
  base[2] = 0.15;
  base[3] = std::sqrt(0.5);
  base[4] = 0;
  base[5] = -std::sqrt(0.5);
  base[6] = 0;
  scene_.SetServoForces(0.0);
  const double* head = scene_.d->sensordata + stand_.sensors().head_pos;
  EXPECT_NEAR(head[0], -0.7, 1e-9);
  EXPECT_NEAR(head[2], 0.15, 1e-9);

  const RewardResult stand = Score(stand_);
  const double expected_standing = std::pow(0.1, std::pow((1.65 - head[2]) / 0.4125, 2));
  EXPECT_NEAR(expected_standing, 5.98e-14, 0.01e-14);
  EXPECT_NEAR(stand[Factor::kStanding], expected_standing, 1e-20);
  EXPECT_NEAR(stand[Factor::kUpright], 1.0 / 1.9, 1e-9);
  EXPECT_NEAR(stand[Factor::kStandReward], expected_standing / 1.9, 1e-20);
  EXPECT_NEAR(stand.reward, expected_standing / 1.9, 1e-20);  // forces 0, still: ×1 ×1
  EXPECT_TRUE(stand_.Terminated(scene_.qpos(), stand));
  EXPECT_TRUE(walk_.Terminated(scene_.qpos(), Score(walk_)));
}

// Termination is strict: qpos[2] < 0.2.
TEST_F(StandWalkRewardTest, TerminatesOnlyBelowTwentyCentimetres) {
  std::vector<double> qpos(scene_.qpos().begin(), scene_.qpos().end());
  const RewardResult any;
  qpos[2] = 0.2;
  EXPECT_FALSE(stand_.Terminated(qpos, any));
  qpos[2] = 0.19;
  EXPECT_TRUE(stand_.Terminated(qpos, any));
  EXPECT_TRUE(walk_.Terminated(qpos, any));
  EXPECT_TRUE(Fell(qpos));
}

// Every servo at 5 N·m: tolerance(5, (0, 0), margin 10, quadratic, 0) = 1 − 0.5² = 0.75, so
// small_control = (4 + 0.75)/5 = 0.95; −5 N·m is the same by symmetry; 10 N·m is a full margin
// out → 0 → (4 + 0)/5 = 0.8. Standing, upright and dont_move stay 1, so Stand r = small_control.
TEST_F(StandWalkRewardTest, SmallControlFollowsActuatorForce) {
  struct Case {
    double force;
    double small_control;
  };
  for (const Case c : {Case{0.0, 1.0}, Case{5.0, 0.95}, Case{-5.0, 0.95}, Case{10.0, 0.8}}) {
    scene_.SetServoForces(c.force);
    for (const int adr : stand_.sensors().actuator_force) {
      ASSERT_NEAR(scene_.d->sensordata[adr], c.force, 1e-9) << "sensor at " << adr;
    }
    const RewardResult stand = Score(stand_);
    EXPECT_NEAR(stand[Factor::kSmallControl], c.small_control, kTol) << c.force << " N·m";
    EXPECT_NEAR(stand.reward, c.small_control, kTol) << c.force << " N·m";
    EXPECT_DOUBLE_EQ(stand[Factor::kStandReward], 1.0);
  }
}

// The mean runs over all 19 actuators: only the two knees at 5 N·m gives
// (17·1 + 2·0.75)/19 = 18.5/19, small_control = (4 + 18.5/19)/5 = 0.994737 (to 6 places).
TEST_F(StandWalkRewardTest, SmallControlAveragesOverAllActuators) {
  std::vector<double> sensordata(scene_.sensordata().begin(), scene_.sensordata().end());
  const std::vector<int>& force = stand_.sensors().actuator_force;
  sensordata[force[3]] = 5.0;  // left_knee
  sensordata[force[8]] = 5.0;  // right_knee
  const RewardResult stand = stand_.Compute(sensordata, scene_.ctrl(), {});
  EXPECT_NEAR(stand[Factor::kSmallControl], (4.0 + 18.5 / 19.0) / 5.0, kTol);
  EXPECT_NEAR(stand[Factor::kSmallControl], 0.994737, 1e-6);
}

// humanoidbench.md's table gives small_control ≈ 0.973 for a still stand at `home`, with knees at
// ≈ 33 N·m and every other actuator under 4 N·m. An open-loop hold of home does not settle (it
// sags and falls), so the forces are constructed: knees at 33 N·m are a full margin out (term 0);
// the other 17 at 0 N·m give the upper bound (4 + 17/19)/5 = 0.978947, at 4 N·m each
// (1 − 0.4² = 0.84) the lower bound (4 + 17·0.84/19)/5 = 0.950316; the table's 0.973 lies
// between, i.e. their RMS force is (56.5/17)^½ ≈ 1.82 N·m.
TEST_F(StandWalkRewardTest, HomeTableValueIsWithinTheFormulasBounds) {
  std::vector<double> sensordata(scene_.sensordata().begin(), scene_.sensordata().end());
  const std::vector<int>& force = stand_.sensors().actuator_force;
  auto small_control_with_others_at = [&](double others) {
    for (const int adr : force) sensordata[adr] = others;
    sensordata[force[3]] = 33.0;  // left_knee
    sensordata[force[8]] = 33.0;  // right_knee
    return stand_.Compute(sensordata, {}, {})[Factor::kSmallControl];
  };
  const double upper = small_control_with_others_at(0.0);
  const double lower = small_control_with_others_at(4.0);
  EXPECT_NEAR(upper, (4.0 + 17.0 / 19.0) / 5.0, kTol);
  EXPECT_NEAR(lower, (4.0 + 17.0 * 0.84 / 19.0) / 5.0, kTol);
  EXPECT_NEAR(small_control_with_others_at(std::sqrt(56.5 / 17.0)), 0.973, 1e-6);
  EXPECT_LT(lower, 0.973);
  EXPECT_GT(upper, 0.973);
}

// CoM velocity from the free joint alone (joints still): every body moves at vx, so the pelvis
// subtree velocity is (vx, 0, 0).
//   vx 0.5: move = (5·(1 − (1 − 0.5)/1) + 1)/6 = (2.5 + 1)/6 = 7/12; Walk r = 7/12.
//           dont_move = ½(0.1^((0.5/2)²) + 1) = ½(0.1^0.0625 + 1) = ½(0.865964 + 1) = 0.932982.
//   vx 1.0, 2.0: at or above v* → move 1, Walk r 1.  vx −0.5: 1.5 margins below → move 1/6.
TEST_F(StandWalkRewardTest, WalkMoveAndStandDontMoveFollowCoMVelocity) {
  struct Case {
    double vx;
    double move;
  };
  for (const Case c :
       {Case{0.5, 7.0 / 12.0}, Case{1.0, 1.0}, Case{2.0, 1.0}, Case{-0.5, 1.0 / 6.0}}) {
    scene_.d->qvel[0] = c.vx;
    scene_.Forward();
    ASSERT_NEAR(scene_.d->sensordata[walk_.sensors().pelvis_subtreelinvel], c.vx, 1e-12);
    const RewardResult walk = Score(walk_);
    EXPECT_NEAR(walk[Factor::kMove], c.move, kTol) << c.vx;
    EXPECT_NEAR(walk.reward, c.move, kTol) << c.vx;  // small_control, stand_reward 1
  }
  scene_.d->qvel[0] = 0.5;
  scene_.Forward();
  EXPECT_NEAR(Score(stand_)[Factor::kDontMove], 0.5 * (std::pow(0.1, 0.0625) + 1.0), kTol);
  EXPECT_NEAR(Score(stand_)[Factor::kDontMove], 0.932982, 1e-6);
}

// Walk reads vx only; Stand penalises vy the same as vx. v* = 5 (Run) at vx 2.5 gives
// (5·(1 − 2.5/5) + 1)/6 = 7/12 again.
TEST_F(StandWalkRewardTest, WalkIgnoresSidewaysVelocityAndHonoursTheSpeedGoal) {
  scene_.d->qvel[1] = 0.5;
  scene_.Forward();
  EXPECT_DOUBLE_EQ(Score(walk_)[Factor::kMove], 1.0 / 6.0);
  EXPECT_NEAR(Score(stand_)[Factor::kDontMove], 0.932982, 1e-6);

  scene_.d->qvel[1] = 0;
  scene_.d->qvel[0] = 2.5;
  scene_.Forward();
  Goals run;
  run.walk_speed = kRunSpeed;
  EXPECT_NEAR(Score(walk_, run)[Factor::kMove], 7.0 / 12.0, kTol);
  EXPECT_DOUBLE_EQ(Score(walk_)[Factor::kMove], 1.0);
  Goals standing_still;
  standing_still.walk_speed = 0;
  EXPECT_THROW(Score(walk_, standing_still), std::invalid_argument);
}

// The extended protocol's goal direction: the move factor reads the COM speed along it. At 90° a
// robot walking 0.5 m/s along y gets HumanoidBench's 0.5 m/s value (7/12), and along x nothing; at
// 60° the speed along the goal of (vx, vy) = (1, 0) is cos 60° = 0.5 → 7/12 again.
TEST_F(StandWalkRewardTest, WalkReadsTheSpeedAlongTheGoalDirection) {
  Goals north;
  north.walk_direction = std::numbers::pi / 2;
  scene_.d->qvel[1] = 0.5;
  scene_.Forward();
  EXPECT_NEAR(Score(walk_, north)[Factor::kMove], 7.0 / 12.0, kTol);
  scene_.d->qvel[1] = 0;
  scene_.d->qvel[0] = 0.5;
  scene_.Forward();
  EXPECT_NEAR(Score(walk_, north)[Factor::kMove], 1.0 / 6.0, kTol);
  scene_.d->qvel[0] = 1.0;
  scene_.Forward();
  Goals sixty;
  sixty.walk_direction = std::numbers::pi / 3;
  EXPECT_NEAR(Score(walk_, sixty)[Factor::kMove], 7.0 / 12.0, kTol);
  // Direction 0 is HumanoidBench's formula bit for bit.
  Goals zero;
  zero.walk_direction = 0.0;
  EXPECT_EQ(Score(walk_, zero).reward, Score(walk_).reward);
  Goals bad;
  bad.walk_direction = NAN;
  EXPECT_THROW(Score(walk_, bad), std::invalid_argument);
}

// mjpc_port: small_control from ctrl with v 0.1, i.e. per actuator 1 − 0.9·(ctrl/10)². At home
// Σ ctrl² = 2·(0.4² + 0.8² + 0.4²) = 1.92, so the mean is 1 − 0.009·1.92/19 = 0.99909053 and
// small_control = (4 + 0.99909053)/5 = 0.99981811. Every other factor is the benchmark's.
TEST_F(StandWalkRewardTest, MjpcPortTakesSmallControlFromCtrl) {
  scene_.d->qvel[0] = 0.5;
  scene_.Forward();
  const double home_port = (4.0 + (1.0 - 0.009 * 1.92 / 19.0)) / 5.0;
  EXPECT_NEAR(home_port, 0.99981811, 1e-8);
  for (const auto& [hb, port] :
       {std::pair{&stand_, &stand_port_}, std::pair{&walk_, &walk_port_}}) {
    const RewardResult a = Score(*hb);
    const RewardResult b = Score(*port);
    EXPECT_DOUBLE_EQ(a[Factor::kSmallControl], 1.0);
    EXPECT_NEAR(b[Factor::kSmallControl], home_port, kTol);
    for (const Factor same : {Factor::kStanding, Factor::kUpright, Factor::kStandReward}) {
      EXPECT_EQ(a[same], b[same]) << FactorName(same);
    }
    const Factor task_factor = hb->kind() == TaskKind::kStand ? Factor::kDontMove : Factor::kMove;
    EXPECT_EQ(a[task_factor], b[task_factor]);
    EXPECT_NEAR(b.reward, a.reward * home_port, kTol);
  }
}

// The variants read disjoint inputs: forces of 100 N·m in sensordata move the benchmark's
// small_control to (4 + 0)/5 = 0.8 and leave the port's; ctrl of 10 rad everywhere moves the port's
// to (4 + (1 − 0.9))/5 = 0.82 and leaves the benchmark's at 1.
TEST_F(StandWalkRewardTest, VariantsReadForceAndCtrlRespectively) {
  std::vector<double> sensordata(scene_.sensordata().begin(), scene_.sensordata().end());
  std::vector<double> ctrl(scene_.ctrl().begin(), scene_.ctrl().end());
  const double port_home = stand_port_.Compute(sensordata, ctrl, {})[Factor::kSmallControl];
  for (const int adr : stand_.sensors().actuator_force) sensordata[adr] = 100.0;
  EXPECT_NEAR(stand_.Compute(sensordata, ctrl, {})[Factor::kSmallControl], 0.8, kTol);
  EXPECT_EQ(stand_port_.Compute(sensordata, ctrl, {})[Factor::kSmallControl], port_home);

  sensordata.assign(scene_.sensordata().begin(), scene_.sensordata().end());
  ctrl.assign(ctrl.size(), 10.0);
  EXPECT_DOUBLE_EQ(stand_.Compute(sensordata, ctrl, {})[Factor::kSmallControl], 1.0);
  EXPECT_NEAR(stand_port_.Compute(sensordata, ctrl, {})[Factor::kSmallControl], 0.82, kTol);
}

TEST_F(StandWalkRewardTest, RejectsInputsOfTheWrongSize) {
  const std::vector<double> short_sensordata(75, 0.0);
  EXPECT_THROW(stand_.Compute(short_sensordata, scene_.ctrl(), {}), std::invalid_argument);
  EXPECT_THROW(stand_port_.Compute(scene_.sensordata(), {}, {}), std::invalid_argument);
  // The benchmark variant does not read ctrl, so it need not be given.
  EXPECT_DOUBLE_EQ(stand_.Compute(scene_.sensordata(), {}, {}).reward, 1.0);
}

TEST_F(StandWalkRewardTest, MaxRewardIsOne) {
  EXPECT_EQ(stand_.max_reward(), 1.0);
  EXPECT_EQ(walk_.max_reward(), 1.0);
}

TEST_F(StandWalkRewardTest, ComputeDoesNotAllocate) {
  scene_.SetServoForces(5.0);
  Goals goals;
  double sum = 0;
  hbmpc::testing::CountAllocations allocations;
  for (const Reward* reward : {&stand_, &walk_, &stand_port_, &walk_port_}) {
    sum += reward->Compute(scene_.sensordata(), scene_.ctrl(), goals).reward;
  }
  EXPECT_EQ(allocations.count(), 0);
  EXPECT_GT(sum, 0.0);
}

// One const Reward shared by threads gives each thread the serial answer for its own state.
TEST_F(StandWalkRewardTest, SharedRewardIsThreadSafe) {
  constexpr int kThreads = 4;
  std::vector<std::vector<double>> states(kThreads);
  std::vector<double> serial(kThreads);
  for (int t = 0; t < kThreads; ++t) {
    scene_.d->qvel[0] = 0.25 * t;
    scene_.SetServoForces(2.0 * t);
    states[t].assign(scene_.sensordata().begin(), scene_.sensordata().end());
    serial[t] = walk_.Compute(states[t], {}, {}).reward;
  }
  std::vector<int> mismatches(kThreads, 0);
  std::vector<std::thread> threads;
  for (int t = 0; t < kThreads; ++t) {
    threads.emplace_back([&, t] {
      for (int i = 0; i < 2000; ++i) {
        if (walk_.Compute(states[t], {}, {}).reward != serial[t]) ++mismatches[t];
      }
    });
  }
  for (std::thread& thread : threads) thread.join();
  for (int t = 0; t < kThreads; ++t) EXPECT_EQ(mismatches[t], 0) << "thread " << t;
  EXPECT_NE(serial[0], serial[3]);
}

}  // namespace
}  // namespace hbmpc::rewards
