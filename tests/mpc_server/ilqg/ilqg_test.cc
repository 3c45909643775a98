#include "mpc_server/ilqg/ilqg.h"

#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <set>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "model/model.h"
#include "model/planning_contacts.h"
#include "mpc_server/thread_pool.h"
#include "plan/evaluator.h"
#include "plan/plan_validation.h"
#include "tests/mpc_server/ilqg/sliding_mass.h"
#include "tests/support/allocation_counter.h"

namespace hbmpc::mpc_server::ilqg {
namespace {

constexpr double kGoalX = 0.3, kGoalY = -0.15;

IlqgSettings TestSettings() {
  IlqgSettings settings;
  settings.planning_timestep = 0.02;
  settings.horizon = 1.5;  // 76 knots
  return settings;
}

mpc_server::PlannerState RestAt(double x, double y, double time = 0.0) {
  mpc_server::PlannerState state;
  state.time = time;
  state.qpos = {x, y};
  state.qvel = {0.0, 0.0};
  return state;
}

double FinalDistance(const Ilqg& planner) {
  const rollout::Trajectory& trajectory = planner.held_trajectory();
  const double* q = trajectory.qpos(trajectory.steps() - 1);
  return std::hypot(q[0] - kGoalX, q[1] - kGoalY);
}

// Iterates from one state and checks, every iteration, that the held return never increases.
std::vector<double> IterateMonotone(Ilqg* planner, mpc_server::ThreadPool* pool, int iterations) {
  std::vector<double> returns;
  for (int i = 0; i < iterations; ++i) {
    planner->Iterate(pool);
    const mpc_server::IterationStats& stats = planner->stats();
    EXPECT_EQ(stats.iteration, i + 1);
    EXPECT_EQ(stats.diverged_rollouts, 0);
    if (!returns.empty()) {
      EXPECT_LE(stats.total_return, returns.back()) << "iteration " << i;
      EXPECT_EQ(stats.improved, stats.total_return < returns.back()) << "iteration " << i;
    }
    returns.push_back(stats.total_return);
  }
  return returns;
}

TEST(IlqgSettingsTest, StepsFollowTheHorizon) {
  IlqgSettings settings;
  EXPECT_EQ(settings.Steps(), 24);  // floor(0.35 / 0.015 + 1)
  settings.horizon = 1.0;
  EXPECT_EQ(settings.Steps(), 67);
  settings.horizon = 0.01;
  EXPECT_THROW(ValidateSettings(settings), std::invalid_argument);
  settings = {};
  settings.derivative_skip = -1;
  EXPECT_THROW(ValidateSettings(settings), std::invalid_argument);
  settings = {};
  settings.regularization_initial = 1e7;
  EXPECT_THROW(ValidateSettings(settings), std::invalid_argument);
}

// 1 + ⌈feedback_horizon / planning_timestep⌉ knots, at most all of them: the default 0.02 s is
// three of the H1's 0.015 s knots (0.03 s of feedback), a whole multiple gets no extra knot.
TEST(IlqgSettingsTest, PublishedFeedbackKnotsFollowTheFeedbackHorizon) {
  IlqgSettings settings;
  EXPECT_EQ(settings.PublishedFeedbackKnots(), 3);
  const std::pair<double, int> cases[] = {{0.0, 0},  {1e-6, 2},     {0.015, 2}, {0.0150001, 3},
                                          {0.03, 3}, {0.045, 4},    {0.33, 23}, {0.345, 24},
                                          {0.5, 24}, {INFINITY, 24}};
  for (const auto& [horizon, knots] : cases) {
    settings.feedback_horizon = horizon;
    EXPECT_EQ(settings.PublishedFeedbackKnots(), knots) << "feedback_horizon " << horizon;
    EXPECT_NO_THROW(ValidateSettings(settings));
  }
  for (double bad : {-0.01, std::nan("")}) {
    settings.feedback_horizon = bad;
    try {
      ValidateSettings(settings);
      ADD_FAILURE() << "feedback_horizon " << bad << " accepted";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("feedback_horizon must be >= 0"), std::string::npos)
          << e.what();
    }
  }
}

TEST(IlqgSettingsTest, PublishedGainKnotsFollowTheGainHorizonWithinTheFeedbackKnots) {
  IlqgSettings settings;  // planning_timestep 0.015, 24 knots, feedback_horizon 0.02: 3 knots
  EXPECT_EQ(settings.PublishedGainKnots(), 3);  // infinite gain_horizon: every feedback knot
  settings.feedback_horizon = 0.045;            // 4 feedback knots
  const std::pair<double, int> cases[] = {{0.0, 1},  {0.01, 2},  {0.015, 2}, {0.0150001, 3},
                                          {0.03, 3}, {0.045, 4}, {0.3, 4}};
  for (const auto& [horizon, knots] : cases) {
    settings.gain_horizon = horizon;
    EXPECT_EQ(settings.PublishedGainKnots(), knots) << "gain_horizon " << horizon;
    EXPECT_NO_THROW(ValidateSettings(settings));
  }
  settings.feedback_horizon = 0;  // feed-forward only: no gains whatever gain_horizon says
  EXPECT_EQ(settings.PublishedGainKnots(), 0);
  for (double bad : {-0.01, std::nan("")}) {
    settings.gain_horizon = bad;
    try {
      ValidateSettings(settings);
      ADD_FAILURE() << "gain_horizon " << bad << " accepted";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("gain_horizon must be >= 0"), std::string::npos)
          << e.what();
    }
  }
}

TEST(IlqgSettingsTest, StepSizeRangeIsValidated) {
  IlqgSettings settings;
  settings.max_step_size = 1.5;
  EXPECT_THROW(ValidateSettings(settings), std::invalid_argument);
  settings = {};
  settings.max_step_size = 0.1;
  settings.min_step_size = 0.2;
  EXPECT_THROW(ValidateSettings(settings), std::invalid_argument);
  settings.min_step_size = 0.1;
  EXPECT_NO_THROW(ValidateSettings(settings));
}

TEST(IlqgTest, LineSearchTriesOnlyTheConfiguredStepSizes) {
  const auto model = testing::SlidingMassModel(1.0);
  testing::SlidingMassCost cost(kGoalX, kGoalY);
  IlqgSettings settings = TestSettings();
  settings.num_step_sizes = 3;
  settings.max_step_size = 0.5;
  settings.min_step_size = 0.05;  // 0.5, 0.158, 0.05
  Ilqg planner(model.get(), settings);
  planner.SetCost(&cost);
  planner.SetState(RestAt(0, 0, 0.25));
  mpc_server::ThreadPool pool(2);
  int improved = 0;
  for (int i = 0; i < 10; ++i) {
    planner.Iterate(&pool);
    const double alpha = planner.stats().step_size;
    if (planner.stats().improved) ++improved;
    const bool allowed = alpha == 0 || std::abs(alpha - 0.5) < 1e-12 ||
                         std::abs(alpha - 0.5 * std::sqrt(0.1)) < 1e-12 ||
                         std::abs(alpha - 0.05) < 1e-12;
    EXPECT_TRUE(allowed) << "iteration " << i << " accepted step " << alpha;
  }
  EXPECT_GT(improved, 5);
}

// Degradation (mpc_server/degradation.h): fewer step sizes, spread over the whole range, and at
// effort 1 the planner as configured, bit for bit.
TEST(IlqgTest, EffortKeepsStepSizesSpreadOverTheRangeAndFullEffortIsThePlannerAsConfigured) {
  const auto model = testing::SlidingMassModel(1.0);
  testing::SlidingMassCost cost(kGoalX, kGoalY);
  IlqgSettings settings = TestSettings();
  settings.num_step_sizes = 10;
  Ilqg planner(model.get(), settings);
  const std::vector<double> all = planner.active_step_sizes();
  ASSERT_EQ(all.size(), 10u);
  planner.SetEffort(0.5);
  EXPECT_EQ(planner.active_step_sizes(),
            (std::vector<double>{all[0], all[2], all[5], all[7], all[9]}));
  planner.SetEffort(0.75);  // 8 of 10: j × 9 / 7 rounded
  EXPECT_EQ(planner.active_step_sizes(),
            (std::vector<double>{all[0], all[1], all[3], all[4], all[5], all[6], all[8], all[9]}));
  planner.SetEffort(0.01);
  EXPECT_EQ(planner.active_step_sizes(), std::vector<double>{all[0]});
  planner.SetEffort(1.0);
  EXPECT_EQ(planner.active_step_sizes(), all);

  Ilqg untouched(model.get(), settings);
  mpc_server::ThreadPool pool(2);
  for (Ilqg* p : {&planner, &untouched}) {
    p->SetCost(&cost);
    p->SetState(RestAt(0, 0, 0.25));
    for (int i = 0; i < 5; ++i) p->Iterate(&pool);
  }
  plan::Plan a, b;
  planner.GetPlan(&a);
  untouched.GetPlan(&b);
  EXPECT_EQ(a.actions, b.actions);
  EXPECT_EQ(planner.stats().total_return, untouched.stats().total_return);
}

TEST(IlqgTest, ADegradedLineSearchAcceptsOnlyItsStepSizes) {
  const auto model = testing::SlidingMassModel(1.0);
  testing::SlidingMassCost cost(kGoalX, kGoalY);
  IlqgSettings settings = TestSettings();
  settings.num_step_sizes = 3;
  settings.max_step_size = 0.5;
  settings.min_step_size = 0.05;  // 0.5, 0.158, 0.05
  Ilqg planner(model.get(), settings);
  planner.SetEffort(0.5);  // 2 of 3: 0.5 and 0.05
  EXPECT_EQ(planner.active_step_sizes().size(), 2u);
  planner.SetCost(&cost);
  planner.SetState(RestAt(0, 0, 0.25));
  mpc_server::ThreadPool pool(2);
  int improved = 0;
  for (int i = 0; i < 10; ++i) {
    planner.Iterate(&pool);
    const double alpha = planner.stats().step_size;
    if (planner.stats().improved) ++improved;
    EXPECT_TRUE(alpha == 0 || std::abs(alpha - 0.5) < 1e-12 || std::abs(alpha - 0.05) < 1e-12)
        << "iteration " << i << " accepted step " << alpha;
  }
  EXPECT_GT(improved, 5);
}

TEST(IlqgTest, PlanningModelUsesThePlanningTimestep) {
  const auto model = testing::SlidingMassModel(1.0);
  Ilqg planner(model.get(), TestSettings());
  EXPECT_EQ(planner.planning_model()->opt.timestep, 0.02);
  EXPECT_EQ(model->opt.timestep, 0.005);
  EXPECT_EQ(planner.steps(), 76);
}

TEST(IlqgTest, IterateNeedsCostAndState) {
  const auto model = testing::SlidingMassModel(1.0);
  Ilqg planner(model.get(), TestSettings());
  mpc_server::ThreadPool pool(1);
  EXPECT_THROW(planner.Iterate(&pool), std::logic_error);
  testing::SlidingMassCost cost(kGoalX, kGoalY);
  planner.SetCost(&cost);
  EXPECT_THROW(planner.Iterate(&pool), std::logic_error);
  mpc_server::PlannerState bad = RestAt(0, 0);
  bad.qpos.push_back(0.0);
  EXPECT_THROW(planner.SetState(bad), std::invalid_argument);
}

TEST(IlqgTest, ConvergesToTheGoalWithMonotoneReturns) {
  const auto model = testing::SlidingMassModel(1.0);
  testing::SlidingMassCost cost(kGoalX, kGoalY);
  Ilqg planner(model.get(), TestSettings());
  planner.SetCost(&cost);
  planner.SetState(RestAt(0, 0, 0.25));
  mpc_server::ThreadPool pool(2);

  plan::Plan plan;
  planner.GetPlan(&plan);
  EXPECT_EQ(plan.NumKnots(), 0);

  const std::vector<double> returns = IterateMonotone(&planner, &pool, 25);
  // Holding zero controls costs about the smooth-abs distance at every knot; the optimum reaches
  // the goal well inside the horizon.
  EXPECT_GT(returns.front(), 0.2);
  EXPECT_LT(returns.back(), 0.5 * returns.front());
  EXPECT_LT(FinalDistance(planner), 0.02);
  const rollout::Trajectory& trajectory = planner.held_trajectory();
  const double* v = trajectory.qvel(trajectory.steps() - 1);
  EXPECT_LT(std::hypot(v[0], v[1]), 0.05);

  planner.GetPlan(&plan);
  EXPECT_TRUE(plan::ValidatePlan(plan, model.get()).ok());
  EXPECT_EQ(plan.interpolation, plan::Interpolation::kLinear);
  EXPECT_EQ(plan.NumKnots(), 76);
  // Gains go out only for the knots the default feedback_horizon (0.02 s) reaches: t_0 and t_1.
  EXPECT_EQ(plan.num_feedback_knots, 2);
  EXPECT_EQ(plan.StartTime(), 0.25);
  EXPECT_NEAR(plan.times[1] - plan.times[0], 0.02, 1e-15);
  // The reference is the predicted trajectory's states, at the knot times.
  EXPECT_EQ(plan.qpos_ref[0], 0.0);
  EXPECT_EQ(plan.times.back(), trajectory.time(75));
}

TEST(IlqgTest, RecedingHorizonReachesTheGoal) {
  // The sim steps the full-rate model with the plan (the same evaluator the sim server runs); the
  // planner re-plans every 0.02 s from the sim's state, warm-started.
  const auto model = testing::SlidingMassModel(1.0);
  testing::SlidingMassCost cost(kGoalX, kGoalY);
  Ilqg planner(model.get(), TestSettings());
  planner.SetCost(&cost);
  mpc_server::ThreadPool pool(1);
  mjData* d = mj_makeData(model.get());
  plan::PlanEvaluator evaluator(model.get());
  plan::Plan plan;
  for (int step = 0; step < 600; ++step) {  // 3 s
    if (step % 4 == 0) {
      mpc_server::PlannerState state = RestAt(d->qpos[0], d->qpos[1], d->time);
      state.qvel = {d->qvel[0], d->qvel[1]};
      state.ctrl = {d->ctrl[0], d->ctrl[1]};
      planner.SetState(state);
      const std::vector<double> returns = IterateMonotone(&planner, &pool, 2);
      planner.GetPlan(&plan);
    }
    ASSERT_TRUE(evaluator.Evaluate(plan, d->time, d->qpos, d->qvel, d->act, d->ctrl));
    mj_step(model.get(), d);
  }
  EXPECT_LT(std::hypot(d->qpos[0] - kGoalX, d->qpos[1] - kGoalY), 0.02);
  EXPECT_LT(std::hypot(d->qvel[0], d->qvel[1]), 0.05);
  mj_deleteData(d);
}

TEST(IlqgTest, ControlLimitsHoldAndClampedRowsHaveZeroGains) {
  const double limit = 0.2;
  const auto model = testing::SlidingMassModel(limit);
  testing::SlidingMassCost cost(kGoalX, kGoalY);
  IlqgSettings settings = TestSettings();
  settings.feedback_horizon = settings.horizon;  // the gains of every knot, to inspect them
  Ilqg planner(model.get(), settings);
  planner.SetCost(&cost);
  planner.SetState(RestAt(0, 0));
  mpc_server::ThreadPool pool(1);
  const int steps = planner.steps();
  int improved = 0, clamped_rows = 0, free_rows_with_gains = 0;
  plan::Plan plan;
  for (int i = 0; i < 15; ++i) {
    planner.Iterate(&pool);
    planner.GetPlan(&plan);
    for (double u : plan.actions) {
      EXPECT_LE(std::abs(u), limit);
    }
    const rollout::Trajectory& trajectory = planner.held_trajectory();
    for (int t = 0; t < steps; ++t) {
      for (int r = 0; r < 2; ++r) EXPECT_LE(std::abs(trajectory.ctrl(t)[r]), limit);
    }
    // The held plan carries the gains of this iteration's backward pass only if it improved.
    if (!planner.stats().improved) continue;
    ++improved;
    const int ndx = plan.Ndx();
    for (int t = 0; t < steps - 1; ++t) {
      for (int r = 0; r < 2; ++r) {
        double row_norm = 0;
        for (int j = 0; j < ndx; ++j) row_norm += std::abs(plan.Gains(t)[r * ndx + j]);
        if (planner.clamped(t, r)) {
          ++clamped_rows;
          EXPECT_EQ(row_norm, 0.0) << "knot " << t << " row " << r;
        } else if (row_norm > 0) {
          ++free_rows_with_gains;
        }
      }
    }
  }
  EXPECT_GT(improved, 3);
  // The goal is far for this force: the early knots push at the limit, the late ones brake or
  // hold with feedback.
  EXPECT_GT(clamped_rows, 0);
  EXPECT_GT(free_rows_with_gains, 0);
}

TEST(IlqgTest, ContactKnotsAddBothKnotsAroundEachContactChange) {
  const auto model = testing::SlidingMassModel(1.0, /*with_wall=*/true);  // thrown at it
  testing::SlidingMassCost cost(kGoalX, kGoalY);
  IlqgSettings settings = TestSettings();
  settings.derivative_skip = 4;
  mpc_server::PlannerState state = RestAt(0.05, 0.0);
  state.qvel = {2.0, 0.0};
  // The first iteration's nominal: the state's (empty: zero) controls held, on the planning model.
  const model::ModelPtr planning =
      model::PlanningCopy(model.get(), settings.planning_timestep, settings.end_link_contacts);
  const mjModel* m = planning.get();
  const model::DataPtr data = model::MakeData(m);
  mjData* d = data.get();
  std::copy(state.qpos.begin(), state.qpos.end(), d->qpos);
  std::copy(state.qvel.begin(), state.qvel.end(), d->qvel);
  const int steps = settings.Steps();
  std::vector<bool> touching(steps);
  for (int t = 0; t < steps; ++t) {
    mj_fwdPosition(m, d);
    touching[t] = d->ncon > 0;
    mj_step(m, d);
  }
  std::set<int> expected;
  for (int t = 0; t < steps - 1; t += 5) expected.insert(t);
  expected.insert(steps - 1);
  const std::set<int> regular = expected;
  for (int t = 1; t < steps; ++t) {
    if (touching[t] != touching[t - 1]) expected.insert({t - 1, t});
  }
  ASSERT_GT(expected.size(), regular.size()) << "the mass never reached the wall";

  for (bool contact_knots : {false, true}) {
    settings.contact_knots = contact_knots;
    Ilqg planner(model.get(), settings);
    planner.SetCost(&cost);
    mpc_server::ThreadPool pool(2);
    planner.SetState(state);
    planner.Iterate(&pool);
    const std::vector<int>& knots = planner.evaluated_knots();
    EXPECT_EQ(std::set<int>(knots.begin(), knots.end()), contact_knots ? expected : regular);
    EXPECT_TRUE(std::is_sorted(knots.begin(), knots.end()));
  }
}

TEST(IlqgTest, PlanIsBitwiseIdenticalWithOneAndTwoThreads) {
  const auto model = testing::SlidingMassModel(0.5);
  testing::SlidingMassCost cost(kGoalX, kGoalY);
  IlqgSettings settings = TestSettings();
  settings.derivative_skip = 1;
  plan::Plan plans[2];
  std::vector<double> returns[2];
  for (int k = 0; k < 2; ++k) {
    Ilqg planner(model.get(), settings);
    planner.SetCost(&cost);
    mpc_server::ThreadPool pool(k + 1);
    mpc_server::PlannerState state = RestAt(0.05, 0.02, 1.0);
    planner.SetState(state);
    for (int i = 0; i < 6; ++i) {
      planner.Iterate(&pool);
      returns[k].push_back(planner.stats().total_return);
    }
    // A new state exercises the warm start.
    state = RestAt(0.07, 0.01, 1.013);
    state.qvel = {0.2, -0.1};
    planner.SetState(state);
    for (int i = 0; i < 3; ++i) {
      planner.Iterate(&pool);
      returns[k].push_back(planner.stats().total_return);
    }
    planner.GetPlan(&plans[k]);
  }
  ASSERT_EQ(returns[0].size(), returns[1].size());
  EXPECT_EQ(std::memcmp(returns[0].data(), returns[1].data(), returns[0].size() * sizeof(double)),
            0);
  const auto same = [](const std::vector<double>& a, const std::vector<double>& b) {
    return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
  };
  ASSERT_GT(plans[0].NumKnots(), 0);
  EXPECT_TRUE(same(plans[0].times, plans[1].times));
  EXPECT_TRUE(same(plans[0].actions, plans[1].actions));
  EXPECT_TRUE(same(plans[0].qpos_ref, plans[1].qpos_ref));
  EXPECT_TRUE(same(plans[0].qvel_ref, plans[1].qvel_ref));
  EXPECT_TRUE(same(plans[0].gains, plans[1].gains));
}

bool SameDoubles(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}

// feedback_horizon cuts only what GetPlan hands out: the planner's own iterations (warm start,
// rollouts, line search) are the same bit for bit as with every gain published, the published
// plan is the full one's first knots, and evaluated it gives the full plan's controls up to its
// last feedback knot and the feed-forward action after it.
// A gain_horizon shorter than feedback_horizon sends the references of every feedback knot and
// the gains of the first ones: the same plan as with every gain, less the later gain knots.
TEST(IlqgTest, GainHorizonCutsOnlyTheLaterGains) {
  const auto model = testing::SlidingMassModel(0.5);
  testing::SlidingMassCost cost(kGoalX, kGoalY);
  IlqgSettings settings = TestSettings();
  settings.feedback_horizon = 0.05;  // 4 feedback knots
  Ilqg every_gain(model.get(), settings);
  settings.gain_horizon = 0.02;  // 1 + ⌈0.02 / 0.02⌉ = 2 gain knots
  Ilqg two_gains(model.get(), settings);
  mpc_server::ThreadPool pool(1);
  for (Ilqg* planner : {&every_gain, &two_gains}) {
    planner->SetCost(&cost);
    planner->SetState(RestAt(0.05, 0.02, 1.0));
    for (int i = 0; i < 3; ++i) planner->Iterate(&pool);
  }
  plan::Plan all, cut;
  every_gain.GetPlan(&all);
  two_gains.GetPlan(&cut);
  ASSERT_EQ(all.num_feedback_knots, 4);
  ASSERT_EQ(all.NumGainKnots(), 4);
  ASSERT_EQ(cut.num_feedback_knots, 4);
  ASSERT_EQ(cut.NumGainKnots(), 2);
  EXPECT_TRUE(plan::ValidatePlan(cut, model.get()).ok());
  EXPECT_TRUE(SameDoubles(cut.actions, all.actions));
  EXPECT_TRUE(SameDoubles(cut.qpos_ref, all.qpos_ref));
  EXPECT_TRUE(SameDoubles(cut.qvel_ref, all.qvel_ref));
  EXPECT_TRUE(SameDoubles(cut.gains,
                          std::vector<double>(all.gains.begin(), all.gains.begin() + 2 * 2 * 4)));
}

TEST(IlqgTest, FeedbackHorizonTrimsOnlyThePublishedPlan) {
  const auto model = testing::SlidingMassModel(0.5);
  testing::SlidingMassCost cost(kGoalX, kGoalY);
  IlqgSettings settings = TestSettings();
  settings.feedback_horizon = 0.05;  // 1 + ⌈0.05 / 0.02⌉ = 4 knots: t_0 .. t_0 + 0.06
  Ilqg trimmed(model.get(), settings);
  settings.feedback_horizon = settings.horizon;
  Ilqg full(model.get(), settings);
  mpc_server::ThreadPool pool(1);
  std::vector<double> returns[2];
  Ilqg* planners[] = {&trimmed, &full};
  for (int k = 0; k < 2; ++k) {
    planners[k]->SetCost(&cost);
    planners[k]->SetState(RestAt(0.05, 0.02, 1.0));
    for (int i = 0; i < 3; ++i) {
      planners[k]->Iterate(&pool);
      returns[k].push_back(planners[k]->stats().total_return);
    }
    mpc_server::PlannerState moved = RestAt(0.07, 0.01, 1.02);  // the warm start re-times
    moved.qvel = {0.2, -0.1};
    planners[k]->SetState(moved);
    planners[k]->Iterate(&pool);
    returns[k].push_back(planners[k]->stats().total_return);
  }
  EXPECT_TRUE(SameDoubles(returns[0], returns[1]));
  for (int t = 0; t < trimmed.steps(); ++t) {
    EXPECT_EQ(std::memcmp(trimmed.held_trajectory().qpos(t), full.held_trajectory().qpos(t),
                          2 * sizeof(double)),
              0)
        << "knot " << t;
  }

  plan::Plan cut, all;
  trimmed.GetPlan(&cut);
  full.GetPlan(&all);
  ASSERT_EQ(cut.num_feedback_knots, 4);
  ASSERT_EQ(all.num_feedback_knots, 76);
  EXPECT_TRUE(plan::ValidatePlan(cut, model.get()).ok());
  EXPECT_TRUE(SameDoubles(cut.times, all.times));
  EXPECT_TRUE(SameDoubles(cut.actions, all.actions));
  const auto first = [](const std::vector<double>& v, std::size_t n) {
    return std::vector<double>(v.begin(), v.begin() + n);
  };
  EXPECT_TRUE(SameDoubles(cut.qpos_ref, first(all.qpos_ref, 4 * 2)));
  EXPECT_TRUE(SameDoubles(cut.qvel_ref, first(all.qvel_ref, 4 * 2)));
  EXPECT_TRUE(SameDoubles(cut.gains, first(all.gains, 4 * 2 * 4)));

  // Off the reference, so that feedback shows: the sim's evaluation at physics steps of 5 ms.
  const double qpos[] = {0.2, 0.1}, qvel[] = {-0.3, 0.4};
  plan::PlanEvaluator evaluator(model.get());
  plan::Plan feedforward = all;
  feedforward.num_feedback_knots = 0;
  feedforward.qpos_ref.clear();
  feedforward.qvel_ref.clear();
  feedforward.act_ref.clear();
  feedforward.gains.clear();
  int with_feedback = 0, past = 0;
  for (double t = cut.StartTime(); t <= cut.StartTime() + 0.2; t += 0.005) {
    double u_cut[2], u_all[2], u_ff[2];
    ASSERT_TRUE(evaluator.Evaluate(cut, t, qpos, qvel, nullptr, u_cut));
    ASSERT_TRUE(evaluator.Evaluate(all, t, qpos, qvel, nullptr, u_all));
    ASSERT_TRUE(evaluator.Evaluate(feedforward, t, qpos, qvel, nullptr, u_ff));
    const double* expected = cut.FeedbackAt(t) ? u_all : u_ff;
    EXPECT_EQ(std::memcmp(u_cut, expected, sizeof u_cut), 0) << "t - t_0 = " << t - cut.StartTime();
    if (cut.FeedbackAt(t)) {
      ++with_feedback;
      EXPECT_LE(t, cut.times[3]);
    } else {
      ++past;
      EXPECT_GT(t, cut.times[3]);
      EXPECT_NE(std::memcmp(u_all, u_ff, sizeof u_all), 0) << "feedback has to show for the test";
    }
  }
  EXPECT_GE(with_feedback, 12);  // t_0 .. t_0 + 0.06 in 5 ms steps (the sum rounds)
  EXPECT_GT(past, 20);
}

TEST(IlqgTest, PrepareThenFinishWithoutAFreshStateIsIterate) {
  const auto model = testing::SlidingMassModel(0.5);
  testing::SlidingMassCost cost(kGoalX, kGoalY);
  plan::Plan plans[2];
  for (int k = 0; k < 2; ++k) {
    Ilqg planner(model.get(), TestSettings());
    planner.SetCost(&cost);
    mpc_server::ThreadPool pool(2);
    planner.SetState(RestAt(0.05, 0.02, 1.0));
    for (int i = 0; i < 4; ++i) {
      if (k == 0) {
        planner.Iterate(&pool);
      } else {
        planner.PrepareIteration(&pool);
        planner.FinishIteration(&pool);
      }
    }
    planner.GetPlan(&plans[k]);
  }
  EXPECT_TRUE(SameDoubles(plans[0].actions, plans[1].actions));
  EXPECT_TRUE(SameDoubles(plans[0].gains, plans[1].gains));
}

// The real-time iteration's second half from a state that moved on: the plan held afterwards is
// the one rolled out from that state, and a receding horizon whose every second half gets a newer
// state still reaches the goal.
TEST(IlqgTest, FreshStateBetweenHalvesIsAnsweredAndTheRecedingHorizonConverges) {
  const auto model = testing::SlidingMassModel(0.5);
  testing::SlidingMassCost cost(kGoalX, kGoalY);
  Ilqg planner(model.get(), TestSettings());
  planner.SetCost(&cost);
  mpc_server::ThreadPool pool(2);
  planner.SetState(RestAt(0.05, 0.02, 1.0));
  for (int i = 0; i < 3; ++i) planner.Iterate(&pool);

  planner.SetState(RestAt(0.06, 0.02, 1.02));
  planner.PrepareIteration(&pool);
  mpc_server::PlannerState fresh = RestAt(0.065, 0.015, 1.03);  // 10 ms later, elsewhere
  fresh.qvel = {0.3, -0.2};
  planner.SetFreshState(fresh);
  planner.FinishIteration(&pool);

  const rollout::Trajectory& held = planner.held_trajectory();
  EXPECT_EQ(held.qpos(0)[0], fresh.qpos[0]);
  EXPECT_EQ(held.qpos(0)[1], fresh.qpos[1]);
  EXPECT_EQ(held.time(0), fresh.time);
  EXPECT_EQ(planner.stats().total_return, held.total_return());
  plan::Plan plan;
  planner.GetPlan(&plan);
  ASSERT_TRUE(plan::ValidatePlan(plan, planner.planning_model()).ok());
  EXPECT_EQ(planner.stats().diverged_rollouts, 0);

  // And the receding horizon still converges when every second half gets a state that moved on.
  mpc_server::PlannerState state = fresh;
  for (int i = 0; i < 40; ++i) {
    planner.GetPlan(&plan);
    const rollout::Trajectory& t = planner.held_trajectory();
    // The plant follows the plan exactly here, so the next state is on the held trajectory.
    state.time = t.time(1);
    state.qpos.assign(t.qpos(1), t.qpos(1) + 2);
    state.qvel.assign(t.qvel(1), t.qvel(1) + 2);
    planner.SetState(state);
    planner.PrepareIteration(&pool);
    state.time = t.time(2);
    state.qpos.assign(t.qpos(2), t.qpos(2) + 2);
    state.qvel.assign(t.qvel(2), t.qvel(2) + 2);
    planner.SetFreshState(state);
    planner.FinishIteration(&pool);
  }
  EXPECT_LT(FinalDistance(planner), 0.02);
}

TEST(IlqgTest, FinishNeedsAPreparationOfTheSameState) {
  const auto model = testing::SlidingMassModel(0.5);
  testing::SlidingMassCost cost(kGoalX, kGoalY);
  Ilqg planner(model.get(), TestSettings());
  planner.SetCost(&cost);
  mpc_server::ThreadPool pool(1);
  planner.SetState(RestAt(0.0, 0.0));
  EXPECT_THROW(planner.FinishIteration(&pool), std::logic_error);
  planner.PrepareIteration(&pool);
  planner.SetState(
      RestAt(0.01, 0.0, 0.02));  // a new state, not a fresh one: the preparation is void
  EXPECT_THROW(planner.FinishIteration(&pool), std::logic_error);
  mpc_server::PlannerState wrong = RestAt(0.0, 0.0, 0.04);
  wrong.qpos = {0.0};
  planner.PrepareIteration(&pool);
  EXPECT_THROW(planner.SetFreshState(wrong), std::invalid_argument);
}

TEST(IlqgTest, DerivativeSkippingStillConverges) {
  const auto model = testing::SlidingMassModel(1.0);
  testing::SlidingMassCost cost(kGoalX, kGoalY);
  double reference_return = 0;
  for (const int skip : {0, 1, 2}) {
    IlqgSettings settings = TestSettings();
    settings.derivative_skip = skip;
    Ilqg planner(model.get(), settings);
    planner.SetCost(&cost);
    planner.SetState(RestAt(0, 0));
    mpc_server::ThreadPool pool(2);
    const std::vector<double> returns = IterateMonotone(&planner, &pool, 25);
    EXPECT_LT(FinalDistance(planner), 0.02) << "skip " << skip;
    if (skip == 0) {
      reference_return = returns.back();
    } else {
      EXPECT_LT(returns.back(), 1.01 * reference_return) << "skip " << skip;
    }
  }
}

TEST(IlqgTest, IterationsDoNotAllocate) {
  const auto model = testing::SlidingMassModel(0.5);
  testing::SlidingMassCost cost(kGoalX, kGoalY);
  Ilqg planner(model.get(), TestSettings());
  planner.SetCost(&cost);
  mpc_server::PlannerState state = RestAt(0, 0);
  planner.SetState(state);
  mpc_server::ThreadPool pool(2);
  planner.Iterate(&pool);  // creates the per-thread scratch
  planner.Iterate(&pool);
  state.time = 0.01;
  state.qvel = {0.1, 0.0};
  {
    hbmpc::testing::CountAllocations allocations;
    planner.Iterate(&pool);
    planner.SetState(state);  // same sizes: reuses the storage
    planner.Iterate(&pool);
    planner.Iterate(&pool);
    EXPECT_EQ(allocations.count(), 0);
  }
}

TEST(IlqgTest, ResetForgetsThePlan) {
  const auto model = testing::SlidingMassModel(1.0);
  testing::SlidingMassCost cost(kGoalX, kGoalY);
  Ilqg planner(model.get(), TestSettings());
  planner.SetCost(&cost);
  planner.SetState(RestAt(0, 0));
  mpc_server::ThreadPool pool(1);
  planner.Iterate(&pool);
  planner.Iterate(&pool);
  const double second = planner.stats().total_return;
  planner.Reset();
  plan::Plan plan;
  planner.GetPlan(&plan);
  EXPECT_EQ(plan.NumKnots(), 0);
  planner.Iterate(&pool);
  planner.Iterate(&pool);
  // Starting over from the same state repeats the same iterations.
  EXPECT_EQ(planner.stats().total_return, second);
}

}  // namespace
}  // namespace hbmpc::mpc_server::ilqg
