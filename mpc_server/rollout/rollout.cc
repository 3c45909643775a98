#include "mpc_server/rollout/rollout.h"

#include <algorithm>
#include <cmath>
#include <iterator>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

namespace hbmpc::mpc_server::rollout {
namespace {

void CheckSize(const char* what, const std::vector<double>& values, int expected,
               bool empty_allowed) {
  const int size = static_cast<int>(values.size());
  if (size == expected || (empty_allowed && size == 0)) return;
  throw std::invalid_argument(std::string("planner state ") + what + " has " +
                              std::to_string(size) + " entries, the model needs " +
                              std::to_string(expected));
}

bool AllFinite(const double* values, int n) {
  for (int i = 0; i < n; ++i) {
    if (!std::isfinite(values[i])) return false;
  }
  return true;
}

bool AnyWarning(const mjData* d) {
  for (int w = 0; w < mjNWARNING; ++w) {
    if (d->warning[w].number > 0) return true;
  }
  return false;
}

// Copies x_t out of d; false when it is not finite.
bool RecordState(const mjModel* m, const mjData* d, int t, Trajectory* trajectory) {
  trajectory->mutable_times()[t] = d->time;
  std::copy_n(d->qpos, m->nq, trajectory->mutable_qpos(t));
  std::copy_n(d->qvel, m->nv, trajectory->mutable_qvel(t));
  std::copy_n(d->act, m->na, trajectory->mutable_act(t));
  return StateIsFinite(m, d);
}

// Records u_t, the sensordata d holds for (x_t, u_t), the residual and the stage cost; false when
// any of it is not finite or MuJoCo warned.
bool RecordStage(const mjModel* m, const mjData* d, const costs::Cost& cost, int t,
                 Trajectory* trajectory) {
  if (AnyWarning(d)) return false;
  std::copy_n(d->ctrl, m->nu, trajectory->mutable_ctrl(t));
  std::copy_n(d->sensordata, m->nsensordata, trajectory->mutable_sensordata(t));
  costs::ResidualInputs in;
  in.sensordata = trajectory->sensordata(t);
  in.qpos = trajectory->qpos(t);
  in.qvel = trajectory->qvel(t);
  in.act = trajectory->act(t);
  in.ctrl = trajectory->ctrl(t);
  in.time = trajectory->time(t);
  double* residual = trajectory->mutable_residual(t);
  cost.Residual(m, in, residual);
  const double stage = cost.StageCost(residual);
  trajectory->mutable_costs()[t] = stage;
  return std::isfinite(stage) && AllFinite(residual, cost.residual_dim());
}

double Diverge(int t, Trajectory* trajectory) {
  trajectory->set_diverged_at(t);
  trajectory->set_total_return(std::numeric_limits<double>::infinity());
  return trajectory->total_return();
}

}  // namespace

void CheckPlannerState(const mjModel* m, const mpc_server::PlannerState& state) {
  CheckSize("qpos", state.qpos, m->nq, false);
  CheckSize("qvel", state.qvel, m->nv, false);
  CheckSize("act", state.act, m->na, true);
  CheckSize("mocap_pos", state.mocap_pos, 3 * m->nmocap, true);
  CheckSize("mocap_quat", state.mocap_quat, 4 * m->nmocap, true);
  CheckSize("ctrl", state.ctrl, m->nu, true);
}

void ResetStepInputs(const mjModel* m, mjData* d) {
  std::fill(std::begin(d->warning), std::end(d->warning), mjWarningStat{0, 0});
  std::fill_n(d->qacc_warmstart, m->nv, 0.0);
  std::fill_n(d->qfrc_applied, m->nv, 0.0);
  std::fill_n(d->xfrc_applied, 6 * m->nbody, 0.0);
  std::fill_n(d->userdata, m->nuserdata, 0.0);
  for (int b = 0; b < m->nbody; ++b) {
    const int id = m->body_mocapid[b];
    if (id < 0) continue;
    std::copy_n(m->body_pos + 3 * b, 3, d->mocap_pos + 3 * id);
    std::copy_n(m->body_quat + 4 * b, 4, d->mocap_quat + 4 * id);
  }
}

bool StateIsFinite(const mjModel* m, const mjData* d) {
  return std::isfinite(d->time) && AllFinite(d->qpos, m->nq) && AllFinite(d->qvel, m->nv) &&
         AllFinite(d->act, m->na);
}

void SetPlannerState(const mjModel* m, const mpc_server::PlannerState& state, mjData* d) {
  CheckPlannerState(m, state);
  ResetStepInputs(m, d);
  d->time = state.time;
  std::copy(state.qpos.begin(), state.qpos.end(), d->qpos);
  std::copy(state.qvel.begin(), state.qvel.end(), d->qvel);
  if (state.act.empty()) {
    std::fill_n(d->act, m->na, 0.0);
  } else {
    std::copy(state.act.begin(), state.act.end(), d->act);
  }
  if (state.ctrl.empty()) {
    std::fill_n(d->ctrl, m->nu, 0.0);
  } else {
    std::copy(state.ctrl.begin(), state.ctrl.end(), d->ctrl);
  }
  std::copy(state.mocap_pos.begin(), state.mocap_pos.end(), d->mocap_pos);
  std::copy(state.mocap_quat.begin(), state.mocap_quat.end(), d->mocap_quat);
}

double Rollout(const mjModel* m, mjData* d, plan::PlanEvaluator* evaluator,
               const mpc_server::PlannerState& state, const plan::Plan& policy,
               const costs::Cost& cost, Trajectory* trajectory) {
  if (trajectory->nq() != m->nq || trajectory->nv() != m->nv || trajectory->na() != m->na ||
      trajectory->nu() != m->nu || trajectory->nsensordata() != m->nsensordata ||
      trajectory->residual_dim() != cost.residual_dim()) {
    throw std::invalid_argument("trajectory storage is not sized for this model and cost");
  }
  SetPlannerState(m, state, d);
  trajectory->set_diverged_at(-1);
  const int steps = trajectory->steps();

  for (int t = 0; t < steps; ++t) {
    if (!RecordState(m, d, t, trajectory)) return Diverge(t, trajectory);
    const bool last = t == steps - 1;
    // The last knot keeps u_{T−2}, which d->ctrl still holds (T = 1: the policy's u_0).
    if (!last || steps == 1) {
      evaluator->Evaluate(policy, d->time, d->qpos, d->qvel, d->act, d->ctrl);
    }
    if (!AllFinite(d->ctrl, m->nu)) {
      std::copy_n(d->ctrl, m->nu, trajectory->mutable_ctrl(t));
      return Diverge(t, trajectory);
    }
    if (last) {
      mj_forward(m, d);
    } else {
      mj_step(m, d);
    }
    if (!RecordStage(m, d, cost, t, trajectory)) return Diverge(t, trajectory);
  }

  double sum = 0;
  for (int t = 0; t < steps; ++t) sum += trajectory->cost(t);
  trajectory->set_total_return(sum / steps);
  return trajectory->total_return();
}

RolloutWorker::RolloutWorker(const mjModel* m) : model_(m), data_(mj_makeData(m)), evaluator_(m) {
  if (!data_) throw std::runtime_error("mj_makeData failed");
}

}  // namespace hbmpc::mpc_server::rollout
