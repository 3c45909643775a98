#include "mpc_server/latency_compensator.h"

#include <cmath>

#include "mpc_server/rollout/rollout.h"

namespace hbmpc::mpc_server {

LatencyCompensator::LatencyCompensator(const mjModel* model, LatencyCompensatorSettings settings)
    : model_(model), settings_(settings), data_(model::MakeData(model)), evaluator_(model) {}

void LatencyCompensator::Reset() {
  applied_ = plan::Plan{};
  previous_ = plan::Plan{};
  takeover_time_ = -INFINITY;
  delay_s_ = 0;
  measured_ = false;
}

void LatencyCompensator::ObserveDelay(double planned_time, double freshest_time) {
  const double delay = freshest_time - planned_time;
  if (!(delay > 0) || delay > settings_.max_delay_s) return;
  delay_s_ = measured_ ? delay_s_ + settings_.smoothing * (delay - delay_s_) : delay;
  measured_ = true;
}

void LatencyCompensator::SetAppliedPlan(const plan::Plan& plan, double answered_state_time) {
  std::swap(previous_, applied_);
  applied_ = plan;
  takeover_time_ = settings_.fixed_delay_steps > 0
                       ? answered_state_time + settings_.fixed_delay_steps * model_->opt.timestep
                       : -INFINITY;
}

int LatencyCompensator::PredictedSteps() const {
  if (settings_.fixed_delay_steps > 0) return settings_.fixed_delay_steps;
  if (!measured_) return 0;
  return static_cast<int>(std::floor(delay_s_ / model_->opt.timestep + 1e-6));
}

int LatencyCompensator::Predict(PlannerState* state) {
  const int steps = PredictedSteps();
  if (steps == 0 || applied_.NumKnots() == 0) return 0;
  const mjModel* m = model_;
  mjData* d = data_.get();
  // Also clears what the previous prediction left in d (solver warm start, warnings).
  rollout::SetPlannerState(m, *state, d);
  int taken = 0;
  for (; taken < steps; ++taken) {
    const bool before_takeover = d->time < takeover_time_ - 0.5 * m->opt.timestep;
    const plan::Plan& plan = before_takeover && previous_.NumKnots() > 0 ? previous_ : applied_;
    if (!evaluator_.Evaluate(plan, d->time, d->qpos, d->qvel, d->act, d->ctrl)) break;
    mj_step(m, d);
  }
  if (!rollout::StateIsFinite(m, d)) return 0;  // a prediction that blew up is worse than none
  state->time = d->time;
  state->qpos.assign(d->qpos, d->qpos + m->nq);
  state->qvel.assign(d->qvel, d->qvel + m->nv);
  state->act.assign(d->act, d->act + m->na);
  state->ctrl.assign(d->ctrl, d->ctrl + m->nu);
  return taken;
}

}  // namespace hbmpc::mpc_server
