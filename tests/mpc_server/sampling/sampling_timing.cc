// Times sampling iterations (N = 10, 67-knot rollouts) with 1 and 2 threads on the point mass and
// on the H1 Push scene with a trivial cost, and prints medians. Not a test: timings are for the
// report, never asserted.

#include <algorithm>
#include <cstdio>
#include <memory>
#include <vector>

#include "model/model.h"
#include "model/reset.h"
#include "mpc_server/sampling/sampling_planner.h"
#include "mpc_server/thread_pool.h"
#include "tests/mpc_server/rollout/point_mass.h"

namespace hbmpc {
namespace {

// Keeps the robot still: joint velocities, quadratic.
class StillCost : public costs::Cost {
 public:
  explicit StillCost(int nv) {
    SetTerms({{"joint_velocity", nv, costs::Norm{costs::NormType::kQuadratic, 0, 0}, 1.0}});
  }
  void Residual(const mjModel* m, const costs::ResidualInputs& in,
                double* residual) const override {
    std::copy_n(in.qvel, m->nv, residual);
  }
};

mpc_server::PlannerState StateOf(const mjModel* m, const mjData* d) {
  mpc_server::PlannerState s;
  s.time = d->time;
  s.qpos.assign(d->qpos, d->qpos + m->nq);
  s.qvel.assign(d->qvel, d->qvel + m->nv);
  s.act.assign(d->act, d->act + m->na);
  s.mocap_pos.assign(d->mocap_pos, d->mocap_pos + 3 * m->nmocap);
  s.mocap_quat.assign(d->mocap_quat, d->mocap_quat + 4 * m->nmocap);
  s.ctrl.assign(d->ctrl, d->ctrl + m->nu);
  return s;
}

double Median(std::vector<double> values) {
  std::sort(values.begin(), values.end());
  return values[values.size() / 2];
}

// The machine is shared: 1- and 2-thread iterations alternate so that both see the same load.
void Time(const char* label, const mjModel* m, const mjData* d, const costs::Cost& cost,
          int iterations) {
  mpc_server::ThreadPool pools[2] = {mpc_server::ThreadPool(1), mpc_server::ThreadPool(2)};
  std::vector<std::unique_ptr<mpc_server::sampling::SamplingPlanner>> planners;
  for (int p = 0; p < 2; ++p) {
    planners.push_back(std::make_unique<mpc_server::sampling::SamplingPlanner>(
        m, mpc_server::sampling::SamplingSettings{}));
    planners[p]->SetCost(&cost);
    planners[p]->SetState(StateOf(m, d));
    planners[p]->Iterate(&pools[p]);  // warm-up: per-thread data
  }
  std::vector<double> total[2], rollouts[2];
  for (int k = 0; k < iterations; ++k) {
    for (int p = 0; p < 2; ++p) {
      planners[p]->Iterate(&pools[p]);
      total[p].push_back(planners[p]->stats().total_ms);
      rollouts[p].push_back(planners[p]->stats().rollouts_ms);
    }
  }
  const int n = planners[0]->settings().num_candidates;
  for (int p = 0; p < 2; ++p) {
    std::printf(
        "%-10s threads %d: iteration %.3f ms, rollouts %.3f ms (%.3f ms per rollout), "
        "medians of %d, N %d, %d knots\n",
        label, p + 1, Median(total[p]), Median(rollouts[p]), Median(rollouts[p]) / n, iterations, n,
        planners[p]->steps());
  }
}

}  // namespace
}  // namespace hbmpc

int main() {
  using namespace hbmpc;
  {
    const auto m = testing::PointMassModel();
    mjData* d = mj_makeData(m.get());
    const testing::PointMassCost cost(0.5, 0.3);
    Time("point_mass", m.get(), d, cost, 301);
    mj_deleteData(d);
  }
  {
    const model::ModelPtr m = model::LoadModel(model::ResolveScene("push"));
    const model::DataPtr d = model::MakeData(m.get());
    model::ResetToKeyframe(m.get(), d.get(), "home", 0, 0.0);
    const StillCost cost(m->nv);
    Time("h1_push", m.get(), d.get(), cost, 31);
  }
  return 0;
}
