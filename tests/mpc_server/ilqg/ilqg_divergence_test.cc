// Issue 8, scenario 9 on the planner's side: iLQG discards diverging rollouts instead of adopting
// them. Two kinds are provoked on the sliding mass: a state beyond mjMAXVAL (MuJoCo warns inside
// mj_step), and a cost that is not finite above a control magnitude (a stand-in for a model that
// blows up under hard pushes: it lets the line search's large steps diverge while small ones
// stay finite, which the mass's own dynamics never do).

#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "mpc_server/ilqg/ilqg.h"
#include "mpc_server/rollout/rollout.h"
#include "mpc_server/rollout/trajectory.h"
#include "mpc_server/thread_pool.h"
#include "plan/plan.h"
#include "plan/plan_validation.h"
#include "tests/mpc_server/ilqg/sliding_mass.h"
#include "tests/support/quiet_mujoco_warnings.h"

namespace hbmpc::mpc_server::ilqg {
namespace {

constexpr double kGoalX = 0.3, kGoalY = -0.15;
constexpr double kInf = std::numeric_limits<double>::infinity();

IlqgSettings TestSettings() {
  IlqgSettings settings;
  settings.planning_timestep = 0.02;
  settings.horizon = 1.5;  // 76 knots
  return settings;
}

mpc_server::PlannerState RestAt(double x, double y) {
  mpc_server::PlannerState state;
  state.qpos = {x, y};
  state.qvel = {0.0, 0.0};
  state.ctrl = {0.0, 0.0};
  return state;
}

using hbmpc::testing::QuietWarnings;

// The sliding mass's cost, with its control residual NaN wherever a control exceeds `cliff` in
// magnitude (+inf: never). The cliff may be moved between iterations.
class CliffCost : public testing::SlidingMassCost {
 public:
  CliffCost() : SlidingMassCost(kGoalX, kGoalY) {}
  void set_cliff(double cliff) { cliff_ = cliff; }
  void Residual(const mjModel* m, const costs::ResidualInputs& in,
                double* residual) const override {
    SlidingMassCost::Residual(m, in, residual);
    if (std::abs(in.ctrl[0]) > cliff_ || std::abs(in.ctrl[1]) > cliff_) {
      residual[4] = std::numeric_limits<double>::quiet_NaN();
    }
  }

 private:
  double cliff_ = kInf;
};

double MaxAbs(const std::vector<double>& values) {
  double max = 0;
  for (double v : values) max = std::max(max, std::abs(v));
  return max;
}

bool AllFinite(const std::vector<double>& values) {
  return std::all_of(values.begin(), values.end(), [](double v) { return std::isfinite(v); });
}

// The largest control magnitude along the held trajectory.
double MaxHeldControl(const Ilqg& planner) {
  const rollout::Trajectory& trajectory = planner.held_trajectory();
  double max = 0;
  for (int t = 0; t < trajectory.steps(); ++t) {
    max = std::max({max, std::abs(trajectory.ctrl(t)[0]), std::abs(trajectory.ctrl(t)[1])});
  }
  return max;
}

// Rolls `plan` out again, outside the planner, from `state` on the planner's own model copy.
rollout::Trajectory RollOutAgain(const Ilqg& planner, const costs::Cost& cost,
                                 const mpc_server::PlannerState& state, const plan::Plan& plan) {
  rollout::Trajectory trajectory;
  trajectory.Resize(planner.planning_model(), cost.residual_dim(), planner.steps());
  rollout::RolloutWorker worker(planner.planning_model());
  worker.Rollout(state, plan, cost, &trajectory);
  return trajectory;
}

TEST(IlqgDivergenceTest, AStateBeyondMjMaxvalDivergesEveryRolloutAndTheControlsAreHeld) {
  QuietWarnings quiet;
  const auto model = testing::SlidingMassModel(1.0);
  testing::SlidingMassCost cost(kGoalX, kGoalY);
  Ilqg planner(model.get(), TestSettings());
  planner.SetCost(&cost);
  mpc_server::ThreadPool pool(2);
  mpc_server::PlannerState state = RestAt(0, 0);
  state.qvel = {2e10, 0};  // above mjMAXVAL: MuJoCo warns (and resets) in the first mj_step
  state.ctrl = {0.4, -0.7};
  planner.SetState(state);
  planner.Iterate(&pool);

  // The nominal diverged, and so did holding the controls from this state: no derivatives, no line
  // search, nothing adopted from either.
  const mpc_server::IterationStats& stats = planner.stats();
  EXPECT_EQ(stats.diverged_rollouts, 2);
  EXPECT_FALSE(stats.improved);
  EXPECT_EQ(stats.step_size, 0);
  EXPECT_EQ(stats.total_return, kInf);
  EXPECT_TRUE(planner.held_trajectory().diverged());
  // What the sim would get is the fallback it would apply itself: the state's controls, held,
  // without feedback.
  plan::Plan plan;
  planner.GetPlan(&plan);
  ASSERT_EQ(plan.NumKnots(), planner.steps());
  EXPECT_TRUE(plan::ValidatePlan(plan, planner.planning_model()).ok());
  for (int t = 0; t < plan.NumKnots(); ++t) {
    EXPECT_EQ(plan.actions[2 * t], 0.4) << "knot " << t;
    EXPECT_EQ(plan.actions[2 * t + 1], -0.7) << "knot " << t;
  }
  EXPECT_EQ(MaxAbs(plan.gains), 0.0);

  // A sane state afterwards plans normally again.
  planner.SetState(RestAt(0, 0));
  planner.Iterate(&pool);
  EXPECT_EQ(planner.stats().diverged_rollouts, 0);
  EXPECT_TRUE(std::isfinite(planner.stats().total_return));
  EXPECT_FALSE(planner.held_trajectory().diverged());
}

TEST(IlqgDivergenceTest, DivergingLineSearchStepsAreCountedAndNeverAdopted) {
  const auto model = testing::SlidingMassModel(1.0);
  CliffCost cost;
  IlqgSettings settings = TestSettings();
  // Every gain published, so that rolling the plan handed out again reproduces the held return.
  settings.feedback_horizon = settings.horizon;
  Ilqg planner(model.get(), settings);
  planner.SetCost(&cost);
  const mpc_server::PlannerState state = RestAt(0, 0);
  planner.SetState(state);
  mpc_server::ThreadPool pool(2);
  // Unclipped, the first steps push at the limit (|u| = 1); at 0.3 the large ones diverge.
  constexpr double kCliff = 0.3;
  cost.set_cliff(kCliff);
  int diverged = 0, improved = 0, improved_past_a_diverged_step = 0;
  double last_return = kInf;
  plan::Plan plan;
  for (int i = 0; i < 8; ++i) {
    planner.Iterate(&pool);
    const mpc_server::IterationStats& stats = planner.stats();
    diverged += stats.diverged_rollouts;
    improved += stats.improved;
    improved_past_a_diverged_step += stats.improved && stats.diverged_rollouts > 0;
    // Never worse than what was held, never a diverged trajectory, never past the cliff.
    EXPECT_TRUE(std::isfinite(stats.total_return)) << "iteration " << i;
    EXPECT_LE(stats.total_return, last_return) << "iteration " << i;
    EXPECT_FALSE(planner.held_trajectory().diverged()) << "iteration " << i;
    EXPECT_LE(MaxHeldControl(planner), kCliff) << "iteration " << i;
    last_return = stats.total_return;

    // The plan handed out is the one whose return was reported: rolled out again, it stays finite.
    planner.GetPlan(&plan);
    EXPECT_TRUE(plan::ValidatePlan(plan, planner.planning_model()).ok()) << "iteration " << i;
    const rollout::Trajectory again = RollOutAgain(planner, cost, state, plan);
    EXPECT_FALSE(again.diverged()) << "iteration " << i;
    EXPECT_EQ(again.total_return(), stats.total_return) << "iteration " << i;
  }
  EXPECT_GT(diverged, 0) << "the cliff never cut off a step: the test provokes nothing";
  EXPECT_GT(improved_past_a_diverged_step, 0) << "no step below the cliff was taken";
}

TEST(IlqgDivergenceTest, WhenEveryStepDivergesThePlanHeldIsKeptUnchanged) {
  const auto model = testing::SlidingMassModel(1.0);
  CliffCost cost;
  IlqgSettings settings = TestSettings();
  settings.num_step_sizes = 3;
  settings.min_step_size = 0.1;  // 1, 0.32, 0.1: each moves the first control by ≥ 0.1 |du|
  Ilqg planner(model.get(), settings);
  planner.SetCost(&cost);
  planner.SetState(RestAt(0, 0));
  mpc_server::ThreadPool pool(1);
  // The nominal holds zero controls and stays finite (the residual's finite differences in ctrl,
  // ±1e-6, stay below the cliff); every step of the line search pushes past it, also once μ has
  // grown and the steps have shrunk.
  cost.set_cliff(1e-5);
  planner.Iterate(&pool);
  EXPECT_EQ(planner.stats().diverged_rollouts, 3);
  EXPECT_FALSE(planner.stats().improved);
  EXPECT_EQ(planner.stats().step_size, 0);
  ASSERT_TRUE(std::isfinite(planner.stats().total_return));
  // Nothing improved, so μ grew.
  EXPECT_EQ(planner.stats().regularization,
            settings.regularization_initial * settings.regularization_factor);
  plan::Plan first;
  planner.GetPlan(&first);
  EXPECT_EQ(MaxAbs(first.actions), 0.0);
  EXPECT_EQ(MaxAbs(first.gains), 0.0);
  const double first_return = planner.stats().total_return;

  planner.Iterate(&pool);
  EXPECT_EQ(planner.stats().diverged_rollouts, 3);
  EXPECT_FALSE(planner.stats().improved);
  EXPECT_EQ(planner.stats().total_return, first_return);
  plan::Plan second;
  planner.GetPlan(&second);
  EXPECT_EQ(second.times, first.times);
  EXPECT_EQ(second.actions, first.actions);
  EXPECT_EQ(second.gains, first.gains);
  EXPECT_EQ(second.qpos_ref, first.qpos_ref);
  EXPECT_EQ(second.qvel_ref, first.qvel_ref);
}

TEST(IlqgDivergenceTest, AWarmStartThatDivergesIsReplacedByHoldingTheStateControls) {
  const auto model = testing::SlidingMassModel(1.0);
  CliffCost cost;
  Ilqg planner(model.get(), TestSettings());
  planner.SetCost(&cost);
  mpc_server::ThreadPool pool(2);
  planner.SetState(RestAt(0, 0));
  for (int i = 0; i < 10; ++i) planner.Iterate(&pool);
  ASSERT_GT(MaxHeldControl(planner), 0.5) << "the converged plan pushes hard";

  // From the next state the warm start (that plan, re-timed) diverges: the planner starts over
  // from the state's controls instead of keeping or refining it.
  constexpr double kCliff = 0.05;
  cost.set_cliff(kCliff);
  mpc_server::PlannerState next = RestAt(0.01, -0.005);
  next.ctrl = {0.02, -0.01};
  next.time = 0.02;
  planner.SetState(next);
  planner.Iterate(&pool);
  EXPECT_GE(planner.stats().diverged_rollouts, 1);
  EXPECT_TRUE(std::isfinite(planner.stats().total_return));
  EXPECT_FALSE(planner.held_trajectory().diverged());
  EXPECT_LE(MaxHeldControl(planner), kCliff);
  plan::Plan plan;
  planner.GetPlan(&plan);
  EXPECT_TRUE(AllFinite(plan.actions));
  EXPECT_TRUE(AllFinite(plan.gains));
  EXPECT_FALSE(RollOutAgain(planner, cost, next, plan).diverged());
}

}  // namespace
}  // namespace hbmpc::mpc_server::ilqg
