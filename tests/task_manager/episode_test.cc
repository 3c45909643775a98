// The task manager's scoring core: protocols, counting, terminations, re-spawned targets.

#include "task_manager/episode.h"

#include <gtest/gtest.h>

#include <utility>
#include <vector>

#include "model/model.h"
#include "model/reset.h"
#include "task_manager/protocol.h"

namespace hbmpc::task_manager {
namespace {

using rewards::TaskKind;

TEST(Protocol, DefaultsFollowHumanoidBenchAndThePaper) {
  const Protocol stand = MakeProtocol(ProtocolKind::kHumanoidBench, TaskKind::kStand, 0.002);
  EXPECT_EQ(stand.physics_steps_per_reward, 10);
  EXPECT_EQ(stand.num_rewards, 1000);
  EXPECT_TRUE(stand.end_on_fall);
  const Protocol push = MakeProtocol(ProtocolKind::kHumanoidBench, TaskKind::kPush, 0.002);
  EXPECT_EQ(push.num_rewards, 500);
  EXPECT_TRUE(push.end_on_success);
  EXPECT_FALSE(push.respawn_targets);
  const Protocol paper = MakeProtocol(ProtocolKind::kPaper, TaskKind::kStand, 0.002);
  EXPECT_EQ(paper.physics_steps_per_reward, 1);
  EXPECT_EQ(paper.num_rewards, 1000);  // 2 s
  const Protocol extended = MakeProtocol(ProtocolKind::kExtended, TaskKind::kPush, 0.002, 60);
  EXPECT_EQ(extended.num_rewards, 3000);
  EXPECT_TRUE(extended.respawn_targets);
  EXPECT_FALSE(extended.end_on_success);
  const Protocol walk8 = MakeProtocol(ProtocolKind::kExtended, TaskKind::kWalk, 0.002, 8, 1);
  EXPECT_EQ(walk8.num_rewards, 4000);
}

TEST(Protocol, RejectsWhatCannotBeRun) {
  EXPECT_THROW(ParseProtocol("gym"), std::invalid_argument);
  EXPECT_THROW(MakeProtocol(ProtocolKind::kExtended, TaskKind::kPush, 0.002),
               std::invalid_argument);
  EXPECT_THROW(MakeProtocol(ProtocolKind::kHumanoidBench, TaskKind::kStand, 0.002, 1.005),
               std::invalid_argument);  // not a whole number of 0.02 s steps
  EXPECT_THROW(MakeProtocol(ProtocolKind::kHumanoidBench, TaskKind::kStand, 0.002, 0, -1),
               std::invalid_argument);
}

TEST(PushTargets, DrawsAreSeededAndInsideTheRanges) {
  for (int64_t k = 0; k < 2000; ++k) {
    const auto t = DrawPushTarget(42, k);
    EXPECT_GE(t[0], 0.7);
    EXPECT_LT(t[0], 1.0);
    EXPECT_GE(t[1], -0.5);
    EXPECT_LT(t[1], 0.5);
    EXPECT_EQ(t[2], 1.0);
    EXPECT_EQ(t, DrawPushTarget(42, k));
  }
  EXPECT_NE(DrawPushTarget(42, 0), DrawPushTarget(43, 0));
  EXPECT_NE(DrawPushTarget(42, 0), DrawPushTarget(42, 1));
}

// A scene reset to `home` without noise: every servo holds its angle, so forces and velocities are
// zero and the Stand reward is exactly 1 (standing 1, upright 1, small_control 1, dont_move 1).
struct Scene {
  explicit Scene(const std::string& name)
      : model(model::LoadModel(model::ResolveScene(name))), data(model::MakeData(model.get())) {
    model::ResetToKeyframe(model.get(), data.get(), "home", 0, 0.0);
    const mjModel* m = model.get();
    for (int i = 0; i < m->nu; ++i)
      data->ctrl[i] = data->qpos[m->jnt_qposadr[m->actuator_trnid[2 * i]]];
    mj_forward(m, data.get());
  }
  std::span<const double> qpos() const { return {data->qpos, static_cast<size_t>(model->nq)}; }
  std::span<const double> qvel() const { return {data->qvel, static_cast<size_t>(model->nv)}; }
  std::span<const double> sensors() const {
    return {data->sensordata, static_cast<size_t>(model->nsensordata)};
  }
  std::span<const double> ctrl() const { return {data->ctrl, static_cast<size_t>(model->nu)}; }
  model::ModelPtr model;
  model::DataPtr data;
};

EpisodeConfig Config(TaskKind task, ProtocolKind protocol, double seconds = 0) {
  EpisodeConfig c;
  c.task = task;
  c.protocol = MakeProtocol(protocol, task, 0.002, seconds);
  c.seed = 7;
  return c;
}

TEST(Episode, ScoresEveryProtocolStepAndEndsAtTheTimeLimit) {
  Scene s("stand");
  Episode e(s.model.get(), Config(TaskKind::kStand, ProtocolKind::kHumanoidBench));
  int scored = 0;
  for (int64_t step = 0; step <= 10000 + 50; ++step) {
    const auto u = e.OnState(step, 0.002 * step, s.qpos(), s.qvel(), s.sensors(), s.ctrl());
    scored += u.scored;
    if (step % 10 != 0 || step == 0 || step > 10000) {
      EXPECT_FALSE(u.scored) << step;
    }
    if (step == 10000) {
      EXPECT_TRUE(u.ended);
    }
  }
  EXPECT_EQ(scored, 1000);
  EXPECT_EQ(e.env_step(), 1000);
  EXPECT_DOUBLE_EQ(e.last().reward, 1.0);
  EXPECT_NEAR(e.score(), 1000.0, 1e-9);
  EXPECT_NEAR(e.score_per_1000(), 1000.0, 1e-9);
  EXPECT_EQ(e.ended_by(), EndedBy::kTimeLimit);
  EXPECT_FALSE(e.fell());
  EXPECT_EQ(e.reward_steps_missed(), 0);
  EXPECT_EQ(e.smoothness(), 0.0);
}

TEST(Episode, CountsProtocolStepsWhoseStateNeverArrived) {
  Scene s("stand");
  Episode e(s.model.get(), Config(TaskKind::kStand, ProtocolKind::kHumanoidBench));
  for (int64_t step : {10, 20, 50, 60})
    e.OnState(step, 0.002 * step, s.qpos(), s.qvel(), s.sensors(), s.ctrl());
  EXPECT_EQ(e.env_step(), 6);
  EXPECT_EQ(e.rewards().size(), 4u);
  EXPECT_EQ(e.reward_steps_missed(), 2);
  // A repeat of a scored state is not scored twice.
  EXPECT_FALSE(e.OnState(60, 0.12, s.qpos(), s.qvel(), s.sensors(), s.ctrl()).scored);
}

TEST(Episode, AFallIsRecordedAndEndsStandButNotPush) {
  Scene s("stand");
  Episode e(s.model.get(), Config(TaskKind::kStand, ProtocolKind::kHumanoidBench));
  std::vector<double> qpos(s.qpos().begin(), s.qpos().end());
  e.OnState(10, 0.02, qpos, s.qvel(), s.sensors(), s.ctrl());
  qpos[2] = 0.19;
  const auto u = e.OnState(20, 0.04, qpos, s.qvel(), s.sensors(), s.ctrl());
  EXPECT_TRUE(u.ended);
  EXPECT_EQ(e.ended_by(), EndedBy::kFell);
  EXPECT_TRUE(e.fell());
  EXPECT_DOUBLE_EQ(e.fall_time(), 0.04);
  EXPECT_DOUBLE_EQ(e.min_pelvis_height(), 0.19);
  EXPECT_EQ(e.env_step(), 2);  // the terminal step is scored, as gym does

  Scene p("push");
  Episode push(p.model.get(), Config(TaskKind::kPush, ProtocolKind::kHumanoidBench));
  std::vector<double> pq(p.qpos().begin(), p.qpos().end());
  pq[2] = 0.1;
  EXPECT_FALSE(push.OnState(10, 0.02, pq, p.qvel(), p.sensors(), p.ctrl()).ended);
  EXPECT_TRUE(push.fell());
}

// Puts the push box at `where` (world) and recomputes the sensors.
void PlaceBox(Scene* s, const std::array<double, 3>& where) {
  const mjModel* m = s->model.get();
  const int joint = model::RequireId(m, mjOBJ_JOINT, "box_free");
  std::copy(where.begin(), where.end(), s->data->qpos + m->jnt_qposadr[joint]);
  mj_forward(m, s->data.get());
}

TEST(Episode, PushEndsAtSuccessUnderHumanoidBench) {
  Scene s("push");
  Episode e(s.model.get(), Config(TaskKind::kPush, ProtocolKind::kHumanoidBench));
  auto at = e.target();
  at[0] += 0.03;  // within 0.05 of the goal
  PlaceBox(&s, at);
  const auto u = e.OnState(10, 0.02, s.qpos(), s.qvel(), s.sensors(), s.ctrl());
  EXPECT_TRUE(u.ended);
  EXPECT_EQ(e.ended_by(), EndedBy::kSuccess);
  EXPECT_GT(e.score(), 999.0);  // −0.1·hand − 0.03 + 1000
  EXPECT_EQ(e.targets_reached(), 1);
}

// The state of a control step whose last physics step moved the box 1 mm towards the target,
// across 5 cm: the sensors (computed at the start of that step) see it 5.05 cm away, the state's
// qpos 4.95 cm. HumanoidBench reads qpos, so its episode ends there with the bonus; the port
// reads the sensor, so its episode goes on without it (worked in tests/rewards/push_reward_test).
TEST(Episode, PushSuccessReadsTheBoxAsEachVariantDoes) {
  Scene s("push");
  EpisodeConfig hb_config = Config(TaskKind::kPush, ProtocolKind::kHumanoidBench);
  EpisodeConfig port_config = hb_config;
  port_config.reward_variant = rewards::RewardVariant::kMjpcPort;
  Episode hb(s.model.get(), hb_config);
  Episode port(s.model.get(), port_config);
  auto before = hb.target();
  before[0] -= 0.0505;
  PlaceBox(&s, before);
  std::vector<double> qpos_after(s.qpos().begin(), s.qpos().end());
  const int box = s.model->jnt_qposadr[model::RequireId(s.model.get(), mjOBJ_JOINT, "box_free")];
  qpos_after[box] += 0.001;

  const auto u = hb.OnState(10, 0.02, qpos_after, s.qvel(), s.sensors(), s.ctrl());
  EXPECT_TRUE(u.ended);
  EXPECT_EQ(hb.ended_by(), EndedBy::kSuccess);
  EXPECT_EQ(hb.targets_reached(), 1);
  EXPECT_NEAR(hb.last()[rewards::Factor::kGoalDist], 0.0495, 1e-12);
  EXPECT_GT(hb.score(), 999.0);

  const auto v = port.OnState(10, 0.02, qpos_after, s.qvel(), s.sensors(), s.ctrl());
  EXPECT_FALSE(v.ended);
  EXPECT_EQ(port.targets_reached(), 0);
  EXPECT_NEAR(port.last()[rewards::Factor::kGoalDist], 0.0505, 1e-12);
  EXPECT_LT(port.score(), 0.0);
}

TEST(Episode, ExtendedPushRespawnsTargetsAndCountsEachOnce) {
  Scene s("push");
  Episode e(s.model.get(), Config(TaskKind::kPush, ProtocolKind::kExtended, 60));
  Episode twin(s.model.get(), Config(TaskKind::kPush, ProtocolKind::kExtended, 60));
  const auto first = e.target();
  EXPECT_EQ(first, DrawPushTarget(7, 0));
  PlaceBox(&s, first);
  auto u = e.OnState(10, 0.02, s.qpos(), s.qvel(), s.sensors(), s.ctrl());
  ASSERT_TRUE(u.respawned_target.has_value());
  EXPECT_FALSE(u.ended);
  EXPECT_EQ(*u.respawned_target, DrawPushTarget(7, 1));
  EXPECT_EQ(e.target(), *u.respawned_target);
  EXPECT_EQ(e.targets_reached(), 1);
  // The box still sits at the old target: that is no success for the new one.
  u = e.OnState(20, 0.04, s.qpos(), s.qvel(), s.sensors(), s.ctrl());
  EXPECT_FALSE(u.respawned_target.has_value());
  EXPECT_EQ(e.targets_reached(), 1);
  EXPECT_LT(e.last().reward, 0);
  PlaceBox(&s, e.target());
  u = e.OnState(30, 0.06, s.qpos(), s.qvel(), s.sensors(), s.ctrl());
  EXPECT_EQ(e.targets_reached(), 2);
  EXPECT_EQ(*u.respawned_target, DrawPushTarget(7, 2));
  // Same seed, same targets.
  EXPECT_EQ(twin.target(), first);
}

// A scheduled goal change: each protocol step is scored against the goal in force at its state's
// time, and the change is announced once, at the first state at or past its time. Standing still
// at home, Walk's move factor is 1/6 whatever the goal, so the reward cannot tell; the announced
// goals and walk_goal() can, and a robot moving along the new direction scores the full move.
TEST(Episode, WalkScheduleAnnouncesEachGoalOnceAndScoresAgainstIt) {
  Scene s("walk");
  EpisodeConfig c = Config(TaskKind::kWalk, ProtocolKind::kExtended, 1.0);
  c.walk_schedule = ParseWalkSchedule("0:1:0,0.3:0.5:90,0.61:0.8:0");
  Episode e(s.model.get(), c);
  EXPECT_EQ(e.walk_goal().speed, 1.0);
  std::vector<std::pair<int64_t, WalkGoal>> announced;
  for (int64_t step = 10; step <= 500; step += 10) {
    const double time = 0.002 * step;
    const auto u = e.OnState(step, time, s.qpos(), s.qvel(), s.sensors(), s.ctrl());
    if (u.new_walk_goal) announced.emplace_back(step, *u.new_walk_goal);
    EXPECT_EQ(e.walk_goal().speed, time < 0.3 - 1e-12 ? 1.0 : (time < 0.61 ? 0.5 : 0.8)) << step;
  }
  ASSERT_EQ(announced.size(), 2u);
  EXPECT_EQ(announced[0].first, 150);  // t = 0.30 s
  EXPECT_EQ(announced[0].second.direction_deg, 90.0);
  EXPECT_EQ(announced[1].first, 310);  // t = 0.62 s, the first state past 0.61 s
  EXPECT_EQ(announced[1].second.speed, 0.8);

  // Moving 0.5 m/s along world y: the full move factor only while the goal is 0.5 m/s at 90°.
  Scene moving("walk");
  moving.data->qvel[1] = 0.5;
  mj_forward(moving.model.get(), moving.data.get());
  Episode m(moving.model.get(), c);
  using rewards::Factor;
  m.OnState(10, 0.02, moving.qpos(), moving.qvel(), moving.sensors(), moving.ctrl());
  EXPECT_NEAR(m.last()[Factor::kMove], 1.0 / 6.0, 1e-9);
  m.OnState(150, 0.30, moving.qpos(), moving.qvel(), moving.sensors(), moving.ctrl());
  EXPECT_NEAR(m.last()[Factor::kMove], 1.0, 1e-9);

  // Only Walk has walk goals.
  EpisodeConfig stand = Config(TaskKind::kStand, ProtocolKind::kExtended, 1.0);
  stand.walk_schedule = c.walk_schedule;
  EXPECT_THROW(Episode(s.model.get(), stand), std::invalid_argument);
}

TEST(Episode, WithoutAScheduleTheWalkGoalNeverChanges) {
  Scene s("walk");
  EpisodeConfig c = Config(TaskKind::kWalk, ProtocolKind::kHumanoidBench);
  c.walk_speed = 1.5;
  Episode e(s.model.get(), c);
  for (int64_t step = 10; step <= 10000; step += 10) {
    EXPECT_FALSE(
        e.OnState(step, 0.002 * step, s.qpos(), s.qvel(), s.sensors(), s.ctrl()).new_walk_goal);
  }
  EXPECT_EQ(e.walk_goal().speed, 1.5);
  EXPECT_EQ(e.walk_goal().direction_deg, 0.0);
}

TEST(Episode, SmoothnessIsTheMeanSquaredHingeVelocity) {
  Scene s("push");  // the box's free joint must not count
  Episode e(s.model.get(), Config(TaskKind::kPush, ProtocolKind::kHumanoidBench));
  std::vector<double> qvel(s.qvel().begin(), s.qvel().end());
  for (int i = 6; i < 25; ++i) qvel[i] = 2.0;     // every robot hinge at 2 rad/s
  for (int i = 25; i < 31; ++i) qvel[i] = 100.0;  // the box, ignored
  qvel[0] = 50;                                   // the robot's base, ignored
  e.OnState(10, 0.02, s.qpos(), qvel, s.sensors(), s.ctrl());
  for (int i = 6; i < 25; ++i) qvel[i] = 0.0;
  e.OnState(20, 0.04, s.qpos(), qvel, s.sensors(), s.ctrl());
  EXPECT_DOUBLE_EQ(e.smoothness(), (4.0 + 0.0) / 2);
}

}  // namespace
}  // namespace hbmpc::task_manager
