// The costs take their goals themselves: Walk from the episode's announcements, in force at once
// for a reset and from the first state later than goal_time otherwise; Push from the target
// marker of each state planned from; the other tasks ignore both.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <vector>

#include "costs/h1_task_cost.h"
#include "costs/push_cost.h"
#include "costs/task_cost.h"
#include "costs/walk_cost.h"
#include "tests/costs/h1_scene.h"

namespace hbmpc::costs {
namespace {

using testing::H1Scene;

PlanningState At(double time) { return {.time = time}; }

TEST(WalkGoals, AResetsGoalIsInForceAtOnceInDegrees) {
  H1Scene scene("walk");
  WalkCost walk(scene.m.get(), CostVariant::kShaped);
  walk.AnnounceGoals(
      {.reset = true, .walk_speed = 0.6, .walk_direction = std::numbers::pi / 6, .goal_time = 0});
  EXPECT_EQ(walk.GoalValue("goal.speed"), 0.6);
  EXPECT_NEAR(walk.GoalValue("goal.direction"), 30.0, 1e-12);
}

TEST(WalkGoals, AChangeIsInForceFromTheFirstStateLaterThanItsTime) {
  H1Scene scene("walk");
  WalkCost walk(scene.m.get(), CostVariant::kShaped);
  walk.AnnounceGoals(
      {.reset = false, .walk_speed = 0.6, .walk_direction = -std::numbers::pi / 2, .goal_time = 8});
  EXPECT_EQ(walk.GoalValue("goal.speed"), 1.0);  // announced, not yet due
  walk.BeginPlanning(At(7.998));
  walk.BeginPlanning(At(8.0));  // the state the task manager changed the goal at: planned before
  EXPECT_EQ(walk.GoalValue("goal.speed"), 1.0);
  EXPECT_EQ(walk.GoalValue("goal.direction"), 0.0);
  walk.BeginPlanning(At(8.002));
  EXPECT_EQ(walk.GoalValue("goal.speed"), 0.6);
  EXPECT_NEAR(walk.GoalValue("goal.direction"), -90.0, 1e-12);
  // Applied once: a parameter set afterwards is not overwritten by later states.
  walk.SetParameter("goal.speed", 0.9);
  walk.BeginPlanning(At(9.0));
  EXPECT_EQ(walk.GoalValue("goal.speed"), 0.9);
}

TEST(WalkGoals, AResetForgetsAChangeThatNeverFellDue) {
  H1Scene scene("walk");
  WalkCost walk(scene.m.get(), CostVariant::kShaped);
  walk.AnnounceGoals({.reset = false, .walk_speed = 0.6, .walk_direction = 0, .goal_time = 8});
  walk.AnnounceGoals({.reset = true, .walk_speed = 0, .walk_direction = 0, .goal_time = 0});
  walk.BeginPlanning(At(10.0));
  EXPECT_EQ(walk.GoalValue("goal.speed"), 1.0);
}

TEST(WalkGoals, AnAnnouncementWithoutASpeedChangesNothing) {
  H1Scene scene("walk");
  WalkCost walk(scene.m.get(), CostVariant::kHb);
  walk.AnnounceGoals({.reset = true, .walk_speed = 0, .walk_direction = 1.0, .goal_time = 0});
  walk.AnnounceGoals({.reset = false, .walk_speed = -1, .walk_direction = 1.0, .goal_time = 0});
  walk.BeginPlanning(At(1.0));
  EXPECT_EQ(walk.GoalValue("goal.speed"), 1.0);
  EXPECT_EQ(walk.GoalValue("goal.direction"), 0.0);
}

TEST(WalkGoals, TheLatestAnnouncementReplacesOneNotYetDue) {
  H1Scene scene("walk");
  WalkCost walk(scene.m.get(), CostVariant::kShaped);
  walk.AnnounceGoals({.reset = false, .walk_speed = 0.6, .walk_direction = 0, .goal_time = 8});
  walk.AnnounceGoals({.reset = false, .walk_speed = 0.8, .walk_direction = 0, .goal_time = 9});
  walk.BeginPlanning(At(8.5));
  EXPECT_EQ(walk.GoalValue("goal.speed"), 1.0);
  walk.BeginPlanning(At(9.5));
  EXPECT_EQ(walk.GoalValue("goal.speed"), 0.8);
}

TEST(PushGoals, TheTargetFollowsTheMarkerOfEachStatePlannedFrom) {
  H1Scene scene("push");
  PushCost push(scene.m.get(), CostVariant::kShaped);
  ASSERT_EQ(scene.m->nmocap, 1);
  const double marker[3] = {0.7, 0.3, 1.05};
  push.BeginPlanning({.time = 0.5, .nmocap = 1, .mocap_pos = marker});
  EXPECT_EQ(push.target()[0], 0.7);
  EXPECT_EQ(push.target()[1], 0.3);
  EXPECT_EQ(push.target()[2], 1.05);
  // The residual is the one of that target set by hand, and not the one of the keyframe's.
  PushCost by_hand(scene.m.get(), CostVariant::kShaped);
  const std::vector<double> home = testing::ResidualAt(by_hand, scene.m.get(), scene.Inputs());
  by_hand.SetTarget(marker);
  const std::vector<double> r = testing::ResidualAt(push, scene.m.get(), scene.Inputs());
  EXPECT_EQ(r, testing::ResidualAt(by_hand, scene.m.get(), scene.Inputs()));
  const int goal = testing::TermOffset(push, "goal_distance");
  EXPECT_NE(r[goal + 1], home[goal + 1]);
  // A state without markers leaves the target; a non-finite one is refused and leaves it too.
  push.BeginPlanning({.time = 0.6, .nmocap = 0, .mocap_pos = nullptr});
  EXPECT_EQ(push.target()[1], 0.3);
  const double bad[3] = {0.7, NAN, 1.0};
  EXPECT_THROW(push.BeginPlanning({.time = 0.7, .nmocap = 1, .mocap_pos = bad}),
               std::invalid_argument);
  EXPECT_EQ(push.target()[1], 0.3);
}

TEST(OtherTasks, IgnoreGoalsThatAreNotTheirs) {
  H1Scene scene("push");
  for (const char* task : {"stand", "push"}) {
    SCOPED_TRACE(task);
    std::unique_ptr<Cost> cost = MakeTaskCost(scene.m.get(), task, "shaped");
    std::vector<std::string> names_before, names_after;
    std::vector<double> before, after;
    cost->GoalValues(&names_before, &before);
    cost->AnnounceGoals({.reset = true, .walk_speed = 0.6, .walk_direction = 1.0, .goal_time = 0});
    cost->GoalValues(&names_after, &after);
    EXPECT_EQ(names_after, names_before);
    EXPECT_EQ(after, before);
  }
  H1Scene walk_scene("walk");
  WalkCost walk(walk_scene.m.get(), CostVariant::kShaped);
  const double marker[3] = {0.7, 0.3, 1.05};
  walk.BeginPlanning({.time = 1.0, .nmocap = 1, .mocap_pos = marker});  // no target to move
  EXPECT_EQ(walk.GoalValue("goal.speed"), 1.0);
}

}  // namespace
}  // namespace hbmpc::costs
