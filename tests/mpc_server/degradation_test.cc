#include "mpc_server/degradation.h"

#include <gtest/gtest.h>

#include <stdexcept>

namespace hbmpc::mpc_server {
namespace {

// A clock the test moves by hand: each plan takes exactly the milliseconds it is given.
struct FakeClock {
  double now_s = 100.0;
  // Returns whether the effort changed.
  bool Plan(DegradationPolicy* policy, double ms, double scalable_ms = -1) {
    policy->PlanStarted(now_s);
    now_s += ms * 1e-3;
    const bool changed = policy->PlanPublished(now_s, scalable_ms);
    now_s += 0.001;  // the wait for the next state is no part of a plan's time
    return changed;
  }
};

DegradationSettings Budget10() {
  DegradationSettings s;
  s.budget_ms = 10;
  s.patience = 3;
  s.recover_patience = 4;
  s.headroom = 0.9;
  s.levels = {1.0, 0.75, 0.5};
  return s;
}

TEST(DegradationPolicy, FullEffortWhilePlansFitTheBudget) {
  DegradationPolicy policy(Budget10());
  FakeClock clock;
  for (int i = 0; i < 100; ++i) EXPECT_FALSE(clock.Plan(&policy, 9.9));
  EXPECT_EQ(policy.effort(), 1.0);
  EXPECT_EQ(policy.plans_per_level()[0], 100);
  EXPECT_NEAR(policy.last_plan_ms(), 9.9, 1e-6);
}

TEST(DegradationPolicy, StepsDownAfterPatiencePlansInARowOverBudget) {
  DegradationPolicy policy(Budget10());
  FakeClock clock;
  EXPECT_FALSE(clock.Plan(&policy, 15));
  EXPECT_FALSE(clock.Plan(&policy, 15));
  EXPECT_FALSE(clock.Plan(&policy, 9));  // one plan in budget: the run starts again
  EXPECT_FALSE(clock.Plan(&policy, 15));
  EXPECT_FALSE(clock.Plan(&policy, 15));
  EXPECT_TRUE(clock.Plan(&policy, 15));  // the third in a row
  EXPECT_EQ(policy.effort(), 0.75);
  EXPECT_FALSE(clock.Plan(&policy, 15));
  EXPECT_FALSE(clock.Plan(&policy, 15));
  EXPECT_TRUE(clock.Plan(&policy, 15));
  EXPECT_EQ(policy.effort(), 0.5);
  for (int i = 0; i < 10; ++i) EXPECT_FALSE(clock.Plan(&policy, 15));  // the last level holds
  EXPECT_EQ(policy.level(), 2);
  EXPECT_EQ(policy.steps_down(), 2);
  EXPECT_EQ(policy.plans_per_level(), (std::vector<int64_t>{6, 3, 10}));
}

TEST(DegradationPolicy, StepsUpOnlyWithRoomForTheLevelAbove) {
  DegradationPolicy policy(Budget10());
  FakeClock clock;
  for (int i = 0; i < 6; ++i) clock.Plan(&policy, 20);
  ASSERT_EQ(policy.effort(), 0.5);
  // 6.5 ms at effort 0.5 scales to 9.75 ms at 0.75: over 0.9 × 10, no room, however long.
  for (int i = 0; i < 50; ++i) EXPECT_FALSE(clock.Plan(&policy, 6.5));
  EXPECT_EQ(policy.effort(), 0.5);
  // 5.9 ms scales to 8.85 ms: room; four in a row (recover_patience) step up.
  EXPECT_FALSE(clock.Plan(&policy, 5.9));
  EXPECT_FALSE(clock.Plan(&policy, 5.9));
  EXPECT_FALSE(clock.Plan(&policy, 6.5));  // breaks the run
  EXPECT_FALSE(clock.Plan(&policy, 5.9));
  EXPECT_FALSE(clock.Plan(&policy, 5.9));
  EXPECT_FALSE(clock.Plan(&policy, 5.9));
  EXPECT_TRUE(clock.Plan(&policy, 5.9));
  EXPECT_EQ(policy.effort(), 0.75);
  // From 0.75 to 1: 7 ms scales to 9.33 ms (no room), 6.5 ms to 8.67 ms (room).
  for (int i = 0; i < 10; ++i) EXPECT_FALSE(clock.Plan(&policy, 7));
  for (int i = 0; i < 3; ++i) EXPECT_FALSE(clock.Plan(&policy, 6.5));
  EXPECT_TRUE(clock.Plan(&policy, 6.5));
  EXPECT_EQ(policy.effort(), 1.0);
  EXPECT_EQ(policy.steps_up(), 2);
  // At full effort there is nothing above: plans with room change nothing.
  for (int i = 0; i < 10; ++i) EXPECT_FALSE(clock.Plan(&policy, 1));
}

// iLQG's derivatives do not shrink with the effort: only the part that does is scaled up.
TEST(DegradationPolicy, OnlyThePartThatScalesWithTheEffortIsScaledUp) {
  DegradationPolicy policy(Budget10());
  FakeClock clock;
  for (int i = 0; i < 3; ++i) clock.Plan(&policy, 20);
  ASSERT_EQ(policy.effort(), 0.75);
  // 8 ms, all of it scaling: 10.67 ms at effort 1, no room.
  for (int i = 0; i < 10; ++i) EXPECT_FALSE(clock.Plan(&policy, 8));
  // 8 ms of which 1.5 scale: 8 + 1.5 / 3 = 8.5 ms at effort 1, room.
  for (int i = 0; i < 3; ++i) EXPECT_FALSE(clock.Plan(&policy, 8, 1.5));
  EXPECT_TRUE(clock.Plan(&policy, 8, 1.5));
  EXPECT_EQ(policy.effort(), 1.0);
  // A scalable part longer than the plan is the whole plan.
  for (int i = 0; i < 3; ++i) clock.Plan(&policy, 20);
  for (int i = 0; i < 10; ++i) EXPECT_FALSE(clock.Plan(&policy, 8, 50));
  EXPECT_EQ(policy.effort(), 0.75);
}

TEST(DegradationPolicy, APlanOverBudgetBreaksARunWithRoom) {
  DegradationPolicy policy(Budget10());
  FakeClock clock;
  for (int i = 0; i < 3; ++i) clock.Plan(&policy, 20);
  ASSERT_EQ(policy.effort(), 0.75);
  for (int round = 0; round < 10; ++round) {
    for (int i = 0; i < 3; ++i) EXPECT_FALSE(clock.Plan(&policy, 5));
    EXPECT_FALSE(clock.Plan(&policy, 11));  // one late plan: neither up nor (alone) down
  }
  EXPECT_EQ(policy.effort(), 0.75);
}

TEST(DegradationPolicy, APublishWithoutAStartIsNotAPlan) {
  DegradationPolicy policy(Budget10());
  EXPECT_FALSE(policy.PlanPublished(1.0));
  EXPECT_EQ(policy.plans_per_level()[0], 0);
}

TEST(DegradationPolicy, RefusesBadSettingsNamingThem) {
  auto error = [](DegradationSettings s) -> std::string {
    try {
      DegradationPolicy policy(s);
    } catch (const std::invalid_argument& e) {
      return e.what();
    }
    return "";
  };
  DegradationSettings s = Budget10();
  EXPECT_EQ(error(s), "");
  s.budget_ms = 0;
  EXPECT_EQ(error(s), "degradation: budget_ms must be > 0");
  s = Budget10();
  s.levels = {0.5, 0.25};
  EXPECT_EQ(error(s), "degradation: levels must start at effort 1");
  s.levels = {1.0, 0.5, 0.5};
  EXPECT_EQ(error(s), "degradation: levels must decrease and stay > 0");
  s = Budget10();
  s.headroom = 1.5;
  EXPECT_EQ(error(s), "degradation: headroom must be in (0, 1]");
  s = Budget10();
  s.patience = 0;
  EXPECT_EQ(error(s), "degradation: patience must be >= 1");
}

}  // namespace
}  // namespace hbmpc::mpc_server
