#include "mpc_server/sampling/sampling_planner.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <vector>

#include "mpc_server/sampling/candidate_noise.h"
#include "mpc_server/thread_pool.h"
#include "random/rng.h"
#include "tests/mpc_server/rollout/point_mass.h"
#include "tests/support/allocation_counter.h"
#include "tests/support/quiet_mujoco_warnings.h"

namespace hbmpc::mpc_server::sampling {
namespace {

using mpc_server::PlannerState;
using mpc_server::ThreadPool;

constexpr double kGoalX = 0.5, kGoalY = 0.3;

PlannerState StateOf(const mjData* d) {
  PlannerState s;
  s.time = d->time;
  s.qpos = {d->qpos[0], d->qpos[1]};
  s.qvel = {d->qvel[0], d->qvel[1]};
  s.ctrl = {d->ctrl[0], d->ctrl[1]};
  return s;
}

PlannerState StartState() {
  PlannerState s;
  s.time = 0.25;
  s.qpos = {0.0, 0.0};
  s.qvel = {0.0, 0.0};
  return s;
}

using hbmpc::testing::QuietWarnings;

class SamplingPlannerTest : public ::testing::Test {
 protected:
  plan::testing::ModelPtr model_ = testing::PointMassModel();
  testing::PointMassCost cost_{kGoalX, kGoalY};

  std::unique_ptr<SamplingPlanner> MakePlanner(SamplingSettings settings = {}) {
    auto planner = std::make_unique<SamplingPlanner>(model_.get(), settings);
    planner->SetCost(&cost_);
    return planner;
  }

  // Closed loop: plan from the sim's state, run `iterations` per planning step, then step the sim
  // (timestep 0.01) on the plan for `sim_steps`. Returns the plans published, in order.
  std::vector<plan::Plan> RunClosedLoop(SamplingPlanner* planner, ThreadPool* pool,
                                        int planning_steps, int iterations, int sim_steps,
                                        mjData* d) {
    plan::PlanEvaluator evaluator(model_.get());
    std::vector<plan::Plan> plans;
    for (int k = 0; k < planning_steps; ++k) {
      planner->SetState(StateOf(d));
      for (int j = 0; j < iterations; ++j) planner->Iterate(pool);
      plans.emplace_back();
      planner->GetPlan(&plans.back());
      for (int s = 0; s < sim_steps; ++s) {
        EXPECT_TRUE(evaluator.Evaluate(plans.back(), d->time, d->qpos, d->qvel, d->act, d->ctrl));
        mj_step(model_.get(), d);
      }
    }
    return plans;
  }
};

TEST(PlanningStepsTest, MatchesThePortsHorizons) {
  EXPECT_EQ(PlanningSteps(1.0, 0.015), 67);
  EXPECT_EQ(PlanningSteps(0.35, 0.015), 24);
  EXPECT_EQ(PlanningSteps(0.015, 0.015), 2);
}

TEST_F(SamplingPlannerTest, RejectsBadSettings) {
  SamplingSettings s;
  s.num_candidates = 0;
  EXPECT_THROW(SamplingPlanner(model_.get(), s), std::invalid_argument);
  s = {};
  s.num_knots = 0;
  EXPECT_THROW(SamplingPlanner(model_.get(), s), std::invalid_argument);
  s = {};
  s.noise_std = -1;
  EXPECT_THROW(SamplingPlanner(model_.get(), s), std::invalid_argument);
  s = {};
  s.horizon = 0.001;
  EXPECT_THROW(SamplingPlanner(model_.get(), s), std::invalid_argument);
}

TEST_F(SamplingPlannerTest, PlansOverTheHorizonWithThePlanningTimestep) {
  auto planner = MakePlanner();
  EXPECT_EQ(planner->name(), "sampling");
  EXPECT_EQ(planner->planning_model()->opt.timestep, 0.015);
  EXPECT_EQ(model_->opt.timestep, 0.01);  // the caller's model is untouched
  EXPECT_EQ(planner->steps(), 67);

  plan::Plan plan;
  planner->GetPlan(&plan);
  EXPECT_EQ(plan.NumKnots(), 0);
  EXPECT_THROW(planner->Iterate(nullptr), std::logic_error);  // no state yet

  planner->SetState(StartState());
  planner->Iterate(nullptr);
  planner->GetPlan(&plan);
  ASSERT_EQ(plan.NumKnots(), 3);
  EXPECT_EQ(plan.interpolation, plan::Interpolation::kCubic);
  EXPECT_EQ(plan.nu, 2);
  EXPECT_EQ(plan.num_feedback_knots, 0);
  // Spread over the rollout span 66 × 0.015 = 0.99 s from the state's time.
  EXPECT_DOUBLE_EQ(plan.times[0], 0.25);
  EXPECT_DOUBLE_EQ(plan.times[1], 0.25 + 0.495);
  EXPECT_DOUBLE_EQ(plan.times[2], 0.25 + 0.99);
  EXPECT_EQ(planner->candidate_trajectory(0).steps(), 67);
  EXPECT_DOUBLE_EQ(planner->candidate_trajectory(0).time(66), 0.25 + 0.99);
}

TEST_F(SamplingPlannerTest, NominalIsCandidateZeroAndTheReturnNeverIncreases) {
  auto planner = MakePlanner();
  planner->SetState(StartState());
  plan::Plan previous;
  double previous_return = std::numeric_limits<double>::infinity();
  int improvements = 0;
  for (int k = 0; k < 20; ++k) {
    planner->Iterate(nullptr);
    const mpc_server::IterationStats& stats = planner->stats();
    EXPECT_EQ(stats.iteration, k + 1);
    if (k == 0) {
      // No plan yet and no ctrl in the state: the nominal is zero.
      for (double a : planner->candidate(0).actions) EXPECT_EQ(a, 0.0);
    } else {
      // Same state, same knot times: the nominal is the last winner exactly, so it rolls out to
      // the same return.
      EXPECT_EQ(planner->candidate(0).times, previous.times);
      EXPECT_EQ(planner->candidate(0).actions, previous.actions);
      EXPECT_EQ(planner->candidate_trajectory(0).total_return(), previous_return);
    }
    double lowest = std::numeric_limits<double>::infinity();
    for (int i = 0; i < 10; ++i) {
      lowest = std::min(lowest, planner->candidate_trajectory(i).total_return());
    }
    EXPECT_EQ(stats.total_return, lowest);
    EXPECT_EQ(planner->candidate_trajectory(planner->winner()).total_return(), lowest);
    EXPECT_LE(stats.total_return, previous_return);
    EXPECT_EQ(stats.improved, planner->winner() != 0);
    EXPECT_EQ(stats.diverged_rollouts, 0);
    improvements += stats.improved;

    planner->GetPlan(&previous);
    EXPECT_EQ(previous.actions, planner->candidate(planner->winner()).actions);
    previous_return = stats.total_return;
  }
  EXPECT_GT(improvements, 3);  // sampling does find better plans from rest
}

TEST_F(SamplingPlannerTest, CandidatesAreTheNominalPlusTheirOwnSeededNoise) {
  SamplingSettings settings;
  settings.seed = 1234;
  auto planner = MakePlanner(settings);
  PlannerState state = StartState();
  state.ctrl = {0.2, -0.1};
  planner->SetState(state);
  planner->Iterate(nullptr);
  planner->Iterate(nullptr);  // iteration index 1
  const std::vector<double>& nominal = planner->candidate(0).actions;
  for (int i = 1; i < 10; ++i) {
    random::Rng rng(random::DeriveSeed(1234, (uint64_t{1} << 32) | static_cast<uint64_t>(i)));
    for (int k = 0; k < 3; ++k) {
      for (int u = 0; u < 2; ++u) {
        // σ = 0.05 × ½ (1 − (−1)) = 0.05; ctrlrange [-1, 1].
        const double expected = std::clamp(nominal[k * 2 + u] + 0.05 * rng.Normal(), -1.0, 1.0);
        EXPECT_EQ(planner->candidate(i).actions[k * 2 + u], expected) << i << " " << k << " " << u;
      }
    }
  }
}

TEST_F(SamplingPlannerTest, FirstNominalHoldsTheStatesControls) {
  auto planner = MakePlanner();
  PlannerState state = StartState();
  state.ctrl = {0.4, 3.0};  // y beyond its range: clamped
  planner->SetState(state);
  planner->Iterate(nullptr);
  EXPECT_EQ(planner->candidate(0).actions, (std::vector<double>{0.4, 1, 0.4, 1, 0.4, 1}));
}

TEST_F(SamplingPlannerTest, ResamplesTheHeldPlanAtTheNewKnotTimes) {
  SamplingSettings settings;
  settings.interpolation = plan::Interpolation::kLinear;
  auto planner = MakePlanner(settings);
  planner->SetState(StartState());
  for (int k = 0; k < 5; ++k) planner->Iterate(nullptr);
  plan::Plan held;
  planner->GetPlan(&held);
  PlannerState later = StartState();
  later.time += 0.3;
  planner->SetState(later);
  EXPECT_EQ(planner->stats().iteration, 0);
  planner->Iterate(nullptr);
  const plan::Plan& nominal = planner->candidate(0);
  EXPECT_DOUBLE_EQ(nominal.times[0], 0.55);
  for (int u = 0; u < 2; ++u) {
    // Knot 0 at 0.55 lies 0.3 / 0.495 into the held plan's first interval.
    const double w = 0.3 / 0.495;
    EXPECT_NEAR(nominal.actions[u], held.actions[u] + w * (held.actions[2 + u] - held.actions[u]),
                1e-12);
    // Knot 1 (1.045) lies as far into the held plan's second interval [0.745, 1.24]; knot 2 (1.54)
    // is past the held plan's end, which holds its last action.
    EXPECT_NEAR(nominal.actions[2 + u],
                held.actions[2 + u] + w * (held.actions[4 + u] - held.actions[2 + u]), 1e-12);
    EXPECT_EQ(nominal.actions[4 + u], held.actions[4 + u]);
  }
}

TEST_F(SamplingPlannerTest, SameSeedSamePlanWhateverTheThreadCount) {
  std::vector<std::vector<plan::Plan>> runs;
  std::vector<double> returns;
  ThreadPool one(1), two(2), three(3);
  ThreadPool* pools[] = {nullptr, &one, &two, &three, &two};  // the last: a rerun
  for (ThreadPool* pool : pools) {
    SamplingSettings settings;
    settings.seed = 99;
    auto planner = MakePlanner(settings);
    mjData* d = mj_makeData(model_.get());
    runs.push_back(RunClosedLoop(planner.get(), pool, 12, 3, 5, d));
    returns.push_back(planner->stats().total_return);
    mj_deleteData(d);
  }
  for (std::size_t r = 1; r < runs.size(); ++r) {
    EXPECT_EQ(returns[r], returns[0]) << "run " << r;
    ASSERT_EQ(runs[r].size(), runs[0].size());
    for (std::size_t k = 0; k < runs[0].size(); ++k) {
      EXPECT_EQ(runs[r][k].times, runs[0][k].times) << "run " << r << " step " << k;
      EXPECT_EQ(runs[r][k].actions, runs[0][k].actions) << "run " << r << " step " << k;
    }
  }
}

// Degradation (mpc_server/degradation.h): the first candidates, with the noise they have at full
// effort; the nominal and one perturbed at least.
TEST_F(SamplingPlannerTest, EffortRollsOutOnlyTheFirstCandidatesWithTheirOwnNoise) {
  SamplingSettings settings;
  settings.num_candidates = 8;
  auto full = MakePlanner(settings);
  auto degraded = MakePlanner(settings);
  EXPECT_EQ(degraded->active_candidates(), 8);
  degraded->SetEffort(0.5);
  EXPECT_EQ(degraded->active_candidates(), 4);
  for (SamplingPlanner* p : {full.get(), degraded.get()}) {
    p->SetState(StartState());
    p->Iterate(nullptr);
  }
  for (int i = 0; i < 4; ++i) {
    EXPECT_EQ(degraded->candidate(i).actions, full->candidate(i).actions) << i;
    EXPECT_EQ(degraded->candidate_trajectory(i).total_return(),
              full->candidate_trajectory(i).total_return())
        << i;
  }
  EXPECT_LT(degraded->winner(), 4);
  degraded->SetEffort(0.75);
  EXPECT_EQ(degraded->active_candidates(), 6);
  degraded->SetEffort(0.01);
  EXPECT_EQ(degraded->active_candidates(), 2);
  degraded->SetEffort(1.0);
  EXPECT_EQ(degraded->active_candidates(), 8);
  settings.num_candidates = 1;
  auto single = MakePlanner(settings);
  single->SetEffort(0.5);
  EXPECT_EQ(single->active_candidates(), 1);
}

TEST_F(SamplingPlannerTest, DifferentSeedsGiveDifferentCandidates) {
  const auto first_candidates = [&](uint64_t seed) {
    SamplingSettings settings;
    settings.seed = seed;
    auto planner = MakePlanner(settings);
    planner->SetState(StartState());
    planner->Iterate(nullptr);
    std::vector<std::vector<double>> actions;
    for (int i = 0; i < 10; ++i) actions.push_back(planner->candidate(i).actions);
    return actions;
  };
  const auto a = first_candidates(1), b = first_candidates(2), a_again = first_candidates(1);
  EXPECT_EQ(a, a_again);
  EXPECT_EQ(a[0], b[0]);  // the nominal carries no noise
  for (int i = 1; i < 10; ++i) EXPECT_NE(a[i], b[i]) << i;
  // Within one iteration the candidates differ from each other too.
  for (int i = 2; i < 10; ++i) EXPECT_NE(a[i], a[1]) << i;
}

TEST_F(SamplingPlannerTest, ControlsStayWithinTheirLimits) {
  SamplingSettings settings;
  settings.noise_std = 3.0;  // σ = 3: most draws are clamped
  auto planner = MakePlanner(settings);
  planner->SetState(StartState());
  int at_bound = 0;
  for (int k = 0; k < 5; ++k) {
    planner->Iterate(nullptr);
    for (int i = 0; i < 10; ++i) {
      for (double a : planner->candidate(i).actions) {
        EXPECT_GE(a, -1.0);
        EXPECT_LE(a, 1.0);
        at_bound += std::abs(a) == 1.0;
      }
      // Cubic interpolation may overshoot between knots; the rollout's controls are clamped.
      const rollout::Trajectory& trajectory = planner->candidate_trajectory(i);
      for (int t = 0; t < trajectory.steps(); ++t) {
        for (int u = 0; u < 2; ++u) {
          EXPECT_GE(trajectory.ctrl(t)[u], -1.0);
          EXPECT_LE(trajectory.ctrl(t)[u], 1.0);
        }
      }
    }
  }
  EXPECT_GT(at_bound, 20);  // the clamp was exercised
}

TEST_F(SamplingPlannerTest, DrivesThePointMassToItsGoal) {
  ThreadPool pool(2);
  auto planner = MakePlanner();
  mjData* d = mj_makeData(model_.get());
  // 80 planning steps of 0.05 s: 4 s.
  RunClosedLoop(planner.get(), &pool, 80, 2, 5, d);
  const double distance = std::hypot(d->qpos[0] - kGoalX, d->qpos[1] - kGoalY);
  const double speed = std::hypot(d->qvel[0], d->qvel[1]);
  EXPECT_LT(distance, 0.03);
  EXPECT_LT(speed, 0.1);
  mj_deleteData(d);
}

TEST_F(SamplingPlannerTest, TiesGoToTheLowestIndex) {
  SamplingSettings settings;
  settings.noise_std = 0;  // every candidate is the nominal: all returns tie
  auto planner = MakePlanner(settings);
  PlannerState state = StartState();
  state.ctrl = {0.3, 0.3};
  planner->SetState(state);
  planner->Iterate(nullptr);
  for (int i = 1; i < 10; ++i) {
    EXPECT_EQ(planner->candidate_trajectory(i).total_return(),
              planner->candidate_trajectory(0).total_return());
  }
  EXPECT_EQ(planner->winner(), 0);
  EXPECT_FALSE(planner->stats().improved);
}

TEST_F(SamplingPlannerTest, DivergedCandidatesAreDiscardedAndCounted) {
  QuietWarnings quiet;
  auto planner = MakePlanner();
  PlannerState state = StartState();
  state.qvel = {2e10, 0};  // above mjMAXVAL: every rollout diverges
  planner->SetState(state);
  planner->Iterate(nullptr);
  EXPECT_EQ(planner->stats().diverged_rollouts, 10);
  EXPECT_EQ(planner->stats().total_return, std::numeric_limits<double>::infinity());
  EXPECT_EQ(planner->winner(), 0);
  EXPECT_FALSE(planner->stats().improved);
  plan::Plan plan;
  planner->GetPlan(&plan);
  EXPECT_EQ(plan.actions, planner->candidate(0).actions);
}

TEST_F(SamplingPlannerTest, IterationsDoNotAllocate) {
  ThreadPool pool(2);
  auto planner = MakePlanner();
  PlannerState state = StartState();
  planner->SetState(state);
  planner->Iterate(&pool);  // creates the per-thread data
  plan::Plan plan;
  planner->GetPlan(&plan);
  long allocations = 0;
  {
    testing::CountAllocations count;
    for (int k = 0; k < 5; ++k) {
      state.time += 0.02;
      planner->SetState(state);
      planner->Iterate(&pool);
      planner->Iterate(&pool);
      planner->GetPlan(&plan);
    }
    allocations = count.count();
  }
  EXPECT_EQ(allocations, 0);
}

TEST_F(SamplingPlannerTest, ResetForgetsThePlanAndRestartsTheNoise) {
  auto planner = MakePlanner();
  mjData* d = mj_makeData(model_.get());
  const auto first = RunClosedLoop(planner.get(), nullptr, 4, 2, 5, d);
  planner->Reset();
  plan::Plan plan;
  planner->GetPlan(&plan);
  EXPECT_EQ(plan.NumKnots(), 0);
  EXPECT_EQ(planner->stats().iteration, 0);
  mj_resetData(model_.get(), d);
  const auto second = RunClosedLoop(planner.get(), nullptr, 4, 2, 5, d);
  for (std::size_t k = 0; k < first.size(); ++k) EXPECT_EQ(first[k].actions, second[k].actions);
  mj_deleteData(d);
}

}  // namespace
}  // namespace hbmpc::mpc_server::sampling
