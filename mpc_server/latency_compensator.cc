#include "mpc_server/latency_compensator.h"

#include <algorithm>
#include <cmath>

namespace hbmpc::planners {

LatencyCompensator::LatencyCompensator(const mjModel* model, LatencyCompensatorSettings settings)
    : model_(model), settings_(settings), data_(model::MakeData(model)), evaluator_(model) {}

void LatencyCompensator::Reset() {
  applied_ = plan::Plan{};
  delay_s_ = 0;
  measured_ = false;
}

void LatencyCompensator::ObserveDelay(double planned_time, double freshest_time) {
  const double delay = freshest_time - planned_time;
  if (!(delay > 0) || delay > settings_.max_delay_s) return;
  delay_s_ = measured_ ? delay_s_ + settings_.smoothing * (delay - delay_s_) : delay;
  measured_ = true;
}

int LatencyCompensator::PredictedSteps() const {
  if (!measured_) return 0;
  return static_cast<int>(std::floor(delay_s_ / model_->opt.timestep + 1e-6));
}

int LatencyCompensator::Predict(PlannerState* state) {
  const int steps = PredictedSteps();
  if (steps == 0 || applied_.NumKnots() == 0) return 0;
  const mjModel* m = model_;
  mjData* d = data_.get();
  d->time = state->time;
  std::copy(state->qpos.begin(), state->qpos.end(), d->qpos);
  std::copy(state->qvel.begin(), state->qvel.end(), d->qvel);
  std::copy(state->act.begin(), state->act.end(), d->act);
  std::copy(state->mocap_pos.begin(), state->mocap_pos.end(), d->mocap_pos);
  std::copy(state->mocap_quat.begin(), state->mocap_quat.end(), d->mocap_quat);
  std::copy(state->ctrl.begin(), state->ctrl.end(), d->ctrl);
  int taken = 0;
  for (; taken < steps; ++taken) {
    if (!evaluator_.Evaluate(applied_, d->time, d->qpos, d->qvel, d->act, d->ctrl)) break;
    mj_step(m, d);
  }
  // A prediction that blew up is worse than none.
  for (int i = 0; i < m->nq; ++i) {
    if (!std::isfinite(d->qpos[i])) return 0;
  }
  for (int i = 0; i < m->nv; ++i) {
    if (!std::isfinite(d->qvel[i])) return 0;
  }
  state->time = d->time;
  std::copy(d->qpos, d->qpos + m->nq, state->qpos.begin());
  std::copy(d->qvel, d->qvel + m->nv, state->qvel.begin());
  std::copy(d->act, d->act + m->na, state->act.begin());
  std::copy(d->ctrl, d->ctrl + m->nu, state->ctrl.begin());
  return taken;
}

}  // namespace hbmpc::planners
