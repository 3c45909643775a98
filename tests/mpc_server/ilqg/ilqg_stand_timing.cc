// Not a test: prints iLQG's per-phase iteration times (medians) on H1 Stand, shaped cost, from the
// `home` keyframe, with 1 and 2 threads. Usage: ilqg_stand_timing [iterations]

#include <mujoco/mujoco.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <vector>

#include "costs/task_cost.h"
#include "model/model.h"
#include "model/reset.h"
#include "mpc_server/ilqg/ilqg.h"
#include "mpc_server/thread_pool.h"

namespace {

double Median(std::vector<double> values) {
  std::sort(values.begin(), values.end());
  return values[values.size() / 2];
}

}  // namespace

int main(int argc, char** argv) {
  using namespace hbmpc;
  const int iterations = argc > 1 ? std::atoi(argv[1]) : 20;
  const model::ModelPtr m = model::LoadModel(model::ResolveScene("stand"));
  const model::DataPtr d = model::MakeData(m.get());
  model::ResetToKeyframe(m.get(), d.get(), "home", 7, 0.0);
  const std::unique_ptr<costs::Cost> cost = costs::MakeTaskCost(m.get(), "stand", "shaped");
  mpc_server::PlannerState state;
  state.time = d->time;
  state.qpos.assign(d->qpos, d->qpos + m->nq);
  state.qvel.assign(d->qvel, d->qvel + m->nv);
  state.ctrl.assign(d->ctrl, d->ctrl + m->nu);
  std::printf("nq %d nv %d nu %d nsensordata %d residual_dim %d\n", m->nq, m->nv, m->nu,
              m->nsensordata, cost->residual_dim());
  for (const int skip : {0, 1}) {
    for (const int threads : {1, 2}) {
      mpc_server::ilqg::IlqgSettings settings;
      settings.derivative_skip = skip;
      mpc_server::ilqg::Ilqg planner(m.get(), settings);
      planner.SetCost(cost.get());
      mpc_server::ThreadPool pool(threads);
      std::vector<double> total, derivatives, backward, rollouts;
      double first = 0, last = 0;
      for (int i = 0; i < iterations; ++i) {
        // Re-planning from the same state each time, as in lockstep with a fixed state.
        if (i % 2 == 0) planner.SetState(state);
        planner.Iterate(&pool);
        const mpc_server::IterationStats& s = planner.stats();
        if (i == 0) first = s.total_return;
        last = s.total_return;
        total.push_back(s.total_ms);
        derivatives.push_back(s.derivatives_ms);
        backward.push_back(s.backward_pass_ms);
        rollouts.push_back(s.rollouts_ms);
      }
      std::printf(
          "skip %d threads %d: total %.2f ms (derivatives %.2f, backward %.2f, rollouts %.2f) "
          "median of %d; return %.5f -> %.5f\n",
          skip, threads, Median(total), Median(derivatives), Median(backward), Median(rollouts),
          iterations, first, last);
    }
  }
  return 0;
}
