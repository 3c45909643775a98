// iLQG on the H1 Stand task with the shaped cost, from the `home` keyframe: a few iterations must
// lower the return and never raise it.

#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <memory>
#include <vector>

#include "costs/task_cost.h"
#include "model/model.h"
#include "model/reset.h"
#include "mpc_server/ilqg/ilqg.h"
#include "mpc_server/thread_pool.h"
#include "plan/plan_validation.h"

namespace hbmpc::mpc_server::ilqg {
namespace {

TEST(IlqgH1StandTest, ReturnDecreasesFromHome) {
  const model::ModelPtr m = model::LoadModel(model::ResolveScene("stand"));
  const model::DataPtr d = model::MakeData(m.get());
  model::ResetToKeyframe(m.get(), d.get(), "home", 7, 0.0);
  const std::unique_ptr<costs::Cost> cost = costs::MakeTaskCost(m.get(), "stand", "shaped");

  Ilqg planner(m.get());
  EXPECT_EQ(planner.steps(), 24);
  planner.SetCost(cost.get());
  mpc_server::PlannerState state;
  state.time = d->time;
  state.qpos.assign(d->qpos, d->qpos + m->nq);
  state.qvel.assign(d->qvel, d->qvel + m->nv);
  state.act.assign(d->act, d->act + m->na);
  state.ctrl.assign(d->ctrl, d->ctrl + m->nu);
  planner.SetState(state);
  mpc_server::ThreadPool pool(2);

  std::vector<double> returns;
  int improved = 0;
  for (int i = 0; i < 4; ++i) {
    planner.Iterate(&pool);
    const mpc_server::IterationStats& stats = planner.stats();
    EXPECT_EQ(stats.diverged_rollouts, 0) << "iteration " << i;
    if (!returns.empty()) {
      EXPECT_LE(stats.total_return, returns.back()) << "iteration " << i;
    }
    improved += stats.improved ? 1 : 0;
    returns.push_back(stats.total_return);
  }
  EXPECT_GE(improved, 1);
  plan::Plan plan;
  planner.GetPlan(&plan);
  EXPECT_TRUE(plan::ValidatePlan(plan, m.get()).ok());
  EXPECT_EQ(plan.NumKnots(), 24);
  // Gains for the default feedback_horizon (0.02 s) only: 1 + ⌈0.02 / 0.015⌉ knots.
  EXPECT_EQ(plan.num_feedback_knots, 3);
}

}  // namespace
}  // namespace hbmpc::mpc_server::ilqg
