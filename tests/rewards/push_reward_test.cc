// Push reward on the real push scene. Distances are checked against MuJoCo's own site and body
// positions (d->site_xpos, d->xpos), not the sensors the reward reads.

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "rewards/reward.h"
#include "tests/rewards/scene_fixture.h"
#include "tests/support/allocation_counter.h"

namespace hbmpc::rewards {
namespace {

using testing::PosedScene;

double Distance(const double* a, const double* b) {
  return std::sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) +
                   (a[2] - b[2]) * (a[2] - b[2]));
}

class PushRewardTest : public ::testing::Test {
 protected:
  PushRewardTest()
      : scene_("push"),
        push_(scene_.m.get(), TaskKind::kPush),
        push_port_(scene_.m.get(), TaskKind::kPush, RewardVariant::kMjpcPort) {
    goals_.push_target = {0.85, 0.0, 1.0};
  }

  RewardResult Score(const Reward& reward) const {
    return reward.Compute(scene_.sensordata(), scene_.ctrl(), goals_);
  }
  const double* Box() const {
    return scene_.d->xpos + 3 * model::RequireId(scene_.m.get(), mjOBJ_BODY, "box");
  }
  void PlaceBox(double x, double y, double z) {
    double* box = scene_.JointQpos("box_free");
    box[0] = x;
    box[1] = y;
    box[2] = z;
    scene_.Forward();
  }

  PosedScene scene_;
  Reward push_, push_port_;
  Goals goals_;
};

// home: box (0.7, 0, 1), target (0.85, 0, 1) → goal_dist 0.15, no success;
// r = −0.1·hand_dist − 0.15 with hand_dist = ‖left_hand − box‖.
TEST_F(PushRewardTest, HomeScoresMinusTheTwoDistances) {
  const double hand_dist = Distance(scene_.Site("left_hand"), Box());
  const RewardResult r = Score(push_);
  EXPECT_NEAR(r[Factor::kGoalDist], 0.15, 1e-12);
  EXPECT_NEAR(r[Factor::kHandDist], hand_dist, 1e-12);
  EXPECT_EQ(r[Factor::kSuccess], 0.0);
  EXPECT_NEAR(r.reward, -0.1 * hand_dist - 0.15, 1e-12);
  EXPECT_TRUE(std::isnan(r[Factor::kStanding]));
  EXPECT_TRUE(std::isnan(r[Factor::kSmallControl]));
  EXPECT_FALSE(push_.Terminated(scene_.qpos(), r));
}

// Box 3 cm from the target (0.88, 0, 1): goal_dist 0.03 < 0.05 → success; r = 1000 − 0.03 −
// 0.1·hand_dist, and the episode ends. At (0.85, 0.06, 1): 6 cm → no bonus, r = −0.06 − 0.1·hand.
TEST_F(PushRewardTest, BoxAtTheGoalEarnsTheBonusAndEndsTheEpisode) {
  PlaceBox(0.88, 0.0, 1.0);
  const double hand_dist = Distance(scene_.Site("left_hand"), Box());
  const RewardResult r = Score(push_);
  EXPECT_NEAR(r[Factor::kGoalDist], 0.03, 1e-12);
  EXPECT_EQ(r[Factor::kSuccess], 1.0);
  EXPECT_TRUE(r.success());
  EXPECT_NEAR(r.reward, 1000.0 - 0.03 - 0.1 * hand_dist, 1e-9);
  EXPECT_TRUE(push_.Terminated(scene_.qpos(), r));

  PlaceBox(0.85, 0.06, 1.0);
  const RewardResult miss = Score(push_);
  EXPECT_EQ(miss[Factor::kSuccess], 0.0);
  EXPECT_NEAR(miss.reward, -0.06 - 0.1 * Distance(scene_.Site("left_hand"), Box()), 1e-12);
  EXPECT_FALSE(push_.Terminated(scene_.qpos(), miss));
}

// Only the left hand counts: swinging the right arm (right_shoulder_pitch +0.5 rad) moves the right
// hand but leaves the reward bit-identical; the same swing of the left arm changes hand_dist to
// the new ‖left_hand − box‖.
TEST_F(PushRewardTest, OnlyTheLeftHandCounts) {
  const double before = Score(push_).reward;
  const double right_before[3] = {scene_.Site("right_hand")[0], scene_.Site("right_hand")[1],
                                  scene_.Site("right_hand")[2]};
  *scene_.JointQpos("right_shoulder_pitch") += 0.5;
  scene_.Forward();
  ASSERT_GT(Distance(scene_.Site("right_hand"), right_before), 0.1);
  EXPECT_EQ(Score(push_).reward, before);

  *scene_.JointQpos("left_shoulder_pitch") += 0.5;
  scene_.Forward();
  const double hand_dist = Distance(scene_.Site("left_hand"), Box());
  const RewardResult r = Score(push_);
  EXPECT_NEAR(r[Factor::kHandDist], hand_dist, 1e-12);
  EXPECT_NEAR(r.reward, -0.1 * hand_dist - 0.15, 1e-12);
  EXPECT_NE(r.reward, before);
}

// A fall does not end Push: pelvis at 0.15 (the box untouched), not terminated.
TEST_F(PushRewardTest, FallingDoesNotEndPush) {
  scene_.JointQpos("free_base")[2] = 0.15;
  scene_.Forward();
  const RewardResult r = Score(push_);
  EXPECT_TRUE(Fell(scene_.qpos()));
  EXPECT_FALSE(push_.Terminated(scene_.qpos(), r));
}

// Push has no small_control, and on a state whose sensors were computed at its own qpos the box
// sensor and the box's qpos agree, so the variants must agree exactly, even with large servo
// forces, whether the score reads qpos or not.
TEST_F(PushRewardTest, VariantsAgreeOnOneState) {
  scene_.SetServoForces(7.0);
  PlaceBox(0.86, 0.01, 1.0);
  const RewardResult a = push_.Compute(scene_.sensordata(), scene_.ctrl(), scene_.qpos(), goals_);
  const RewardResult b =
      push_port_.Compute(scene_.sensordata(), scene_.ctrl(), scene_.qpos(), goals_);
  EXPECT_EQ(a.reward, b.reward);
  EXPECT_EQ(a[Factor::kGoalDist], b[Factor::kGoalDist]);
  EXPECT_EQ(a[Factor::kHandDist], b[Factor::kHandDist]);
  EXPECT_EQ(a.reward, Score(push_).reward);
}

// The last physics step of a control step, worked by hand. Target (0.89, 0, 1). At the start of
// the step the box is at x 0.8395 (the sensors, hand included, are computed there); it slides at
// 0.5 m/s, so after the step's 0.002 s it is at x 0.8405 (qpos). HumanoidBench reads the box
// from qpos: goal_dist 0.0495 < 0.05, success, r = 1000 − 0.0495 − 0.1·‖hand − box_after‖, and
// the episode ends. The port reads the box sensor: goal_dist 0.0505, no success,
// r = −0.0505 − 0.1·‖hand − box_before‖, and it goes on.
TEST_F(PushRewardTest, HumanoidBenchReadsTheBoxAfterTheStepThePortItsSensorBefore) {
  goals_.push_target = {0.89, 0.0, 1.0};
  PlaceBox(0.8395, 0.0, 1.0);
  const std::vector<double> sensordata(scene_.sensordata().begin(), scene_.sensordata().end());
  const double* hand = scene_.Site("left_hand");
  const double box_before[3] = {0.8395, 0.0, 1.0};
  const double box_after[3] = {0.8405, 0.0, 1.0};
  const double hand_after = Distance(hand, box_after);
  const double hand_before = Distance(hand, box_before);
  ASSERT_GT(std::abs(hand_after - hand_before), 1e-4);  // the hand term differs too
  std::vector<double> qpos_after(scene_.qpos().begin(), scene_.qpos().end());
  qpos_after[static_cast<size_t>(push_.sensors().box_qpos)] = 0.8405;

  const RewardResult hb = push_.Compute(sensordata, scene_.ctrl(), qpos_after, goals_);
  EXPECT_NEAR(hb[Factor::kGoalDist], 0.0495, 1e-12);
  EXPECT_NEAR(hb[Factor::kHandDist], hand_after, 1e-12);
  EXPECT_EQ(hb[Factor::kSuccess], 1.0);
  EXPECT_NEAR(hb.reward, 1000.0 - 0.0495 - 0.1 * hand_after, 1e-9);
  EXPECT_TRUE(push_.Terminated(qpos_after, hb));

  const RewardResult port = push_port_.Compute(sensordata, scene_.ctrl(), qpos_after, goals_);
  EXPECT_NEAR(port[Factor::kGoalDist], 0.0505, 1e-12);
  EXPECT_NEAR(port[Factor::kHandDist], hand_before, 1e-12);
  EXPECT_EQ(port[Factor::kSuccess], 0.0);
  EXPECT_NEAR(port.reward, -0.0505 - 0.1 * hand_before, 1e-12);
  EXPECT_FALSE(push_port_.Terminated(qpos_after, port));

  // Without qpos (the planner's form) both read the sensor.
  EXPECT_EQ(push_.Compute(sensordata, scene_.ctrl(), goals_).reward, port.reward);
}

// Reading qpos, the score checks its size and names it.
TEST_F(PushRewardTest, RefusesAQposOfTheWrongSize) {
  const std::vector<double> short_qpos(scene_.qpos().begin(), scene_.qpos().end() - 1);
  try {
    push_.Compute(scene_.sensordata(), scene_.ctrl(), short_qpos, goals_);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& error) {
    EXPECT_NE(std::string(error.what()).find("qpos has 32 values, the model has 33"),
              std::string::npos)
        << error.what();
  }
}

TEST_F(PushRewardTest, GoalFollowsTheTargetGiven) {
  goals_.push_target = {0.7, 0.0, 1.0};  // on the box
  const RewardResult r = Score(push_);
  EXPECT_NEAR(r[Factor::kGoalDist], 0.0, 1e-12);
  EXPECT_TRUE(r.success());
}

TEST_F(PushRewardTest, RefusesAnUnsetTarget) {
  EXPECT_THROW(push_.Compute(scene_.sensordata(), scene_.ctrl(), Goals{}), std::invalid_argument);
}

TEST_F(PushRewardTest, MaxRewardIsTheBonus) { EXPECT_EQ(push_.max_reward(), 1000.0); }

TEST_F(PushRewardTest, ComputeDoesNotAllocate) {
  double sum = 0;
  hbmpc::testing::CountAllocations allocations;
  sum += Score(push_).reward + Score(push_port_).reward +
         push_.Compute(scene_.sensordata(), scene_.ctrl(), scene_.qpos(), goals_).reward;
  EXPECT_EQ(allocations.count(), 0);
  EXPECT_LT(sum, 0.0);
}

}  // namespace
}  // namespace hbmpc::rewards
