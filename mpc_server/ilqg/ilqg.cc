#include "mpc_server/ilqg/ilqg.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <utility>

#include "model/planning_contacts.h"
#include "mpc_server/ilqg/retime.h"
#include "mpc_server/thread_pool.h"

namespace hbmpc::mpc_server::ilqg {
namespace {

using Clock = std::chrono::steady_clock;

double Milliseconds(Clock::time_point from, Clock::time_point to) {
  return std::chrono::duration<double, std::milli>(to - from).count();
}

// Reserves a plan's storage for `steps` knots with feedback at all of them, so that filling it
// later allocates nothing.
void ReservePlan(const mjModel* m, int steps, plan::Plan* plan) {
  const std::size_t n = steps;
  plan->times.reserve(n);
  plan->actions.reserve(n * m->nu);
  plan->qpos_ref.reserve(n * m->nq);
  plan->qvel_ref.reserve(n * m->nv);
  plan->act_ref.reserve(n * m->na);
  plan->gains.reserve(n * m->nu * (2 * m->nv + m->na));
}

}  // namespace

struct Ilqg::ThreadScratch {
  ThreadScratch(const mjModel* m, const costs::Cost* cost) : worker(m) {
    if (cost != nullptr) cost_derivatives = std::make_unique<costs::CostDerivatives>(m, cost);
  }
  rollout::RolloutWorker worker;
  std::unique_ptr<costs::CostDerivatives> cost_derivatives;
};

Ilqg::Ilqg(const mjModel* model, IlqgSettings settings) : settings_(settings) {
  ValidateSettings(settings_);
  model_ = model::PlanningCopy(model, settings_.planning_timestep, settings_.end_link_contacts);
  steps_ = settings_.Steps();
  ndx_ = 2 * model_->nv + model_->na;
  nu_ = model_->nu;
  regularization_ = settings_.regularization_initial;

  for (int t = 0; t < steps_ - 1; t += settings_.derivative_skip + 1) {
    regular_knots_.push_back(t);
  }
  regular_knots_.push_back(steps_ - 1);
  evaluated_knots_ = regular_knots_;
  evaluated_knots_.reserve(steps_);
  contact_sets_.resize(steps_);
  previous_evaluated_.resize(steps_);
  next_evaluated_.resize(steps_);
  IndexEvaluatedKnots();
  knot_times_.resize(steps_);
  knots_.resize(steps_);
  for (KnotModel& knot : knots_) knot.Resize(ndx_, nu_, model_->nsensordata);
  lower_.resize(static_cast<std::size_t>(steps_ - 1) * nu_);
  upper_.resize(lower_.size());
  backward_.Resize(steps_, ndx_, nu_, settings_.box_qp);

  const int n = settings_.num_step_sizes;
  for (int i = 0; i < n; ++i) {
    const double max = settings_.max_step_size, min = settings_.min_step_size;
    step_sizes_.push_back(n == 1 ? max : max * std::pow(min / max, double(i) / (n - 1)));
  }
  active_step_sizes_ = step_sizes_;
  // One more than the step sizes: the baseline (step 0) a fresh state is compared against.
  candidates_.resize(n + 1);
  for (plan::Plan& candidate : candidates_) ReservePlan(model_.get(), steps_, &candidate);
  ReservePlan(model_.get(), steps_, &held_);
  ReservePlan(model_.get(), steps_, &warm_);
  candidate_returns_.resize(n + 1);
  for (int i = 0; i <= n; ++i) {
    candidate_trajectories_.push_back(std::make_unique<rollout::Trajectory>());
  }
  held_trajectory_ = std::make_unique<rollout::Trajectory>();
  nominal_ = std::make_unique<rollout::Trajectory>();
}

// threads_, declared after model_, are destroyed before the model their data were made for.
Ilqg::~Ilqg() = default;

void Ilqg::SetCost(const costs::Cost* cost) {
  if (cost == nullptr) throw std::invalid_argument("ilqg: SetCost needs a cost");
  cost_ = cost;
  const int dim = cost->residual_dim();
  held_trajectory_->Resize(model_.get(), dim, steps_);
  nominal_->Resize(model_.get(), dim, steps_);
  for (auto& trajectory : candidate_trajectories_) trajectory->Resize(model_.get(), dim, steps_);
  for (auto& scratch : threads_) {
    scratch->cost_derivatives = std::make_unique<costs::CostDerivatives>(model_.get(), cost);
  }
}

void Ilqg::CheckState(const mpc_server::PlannerState& state) const {
  rollout::CheckPlannerState(model_.get(), state);
  if (!std::isfinite(state.time)) throw std::invalid_argument("ilqg: state time is not finite");
}

void Ilqg::SetState(const mpc_server::PlannerState& state) {
  CheckState(state);
  state_ = state;
  has_state_ = true;
  needs_warm_start_ = true;
  prepared_ = false;  // a preparation belongs to the state it was made from
  FillKnotTimes();
  stats_.iteration = 0;
}

void Ilqg::SetFreshState(const mpc_server::PlannerState& state) {
  if (!prepared_) {
    SetState(state);  // nothing prepared to keep: an ordinary new state
    return;
  }
  CheckState(state);
  state_ = state;
  fresh_state_ = true;
}

void Ilqg::SetEffort(double effort) {
  const int n = static_cast<int>(step_sizes_.size());
  const int k = std::clamp(static_cast<int>(std::ceil(effort * n - 1e-9)), 1, n);
  active_step_sizes_.clear();  // its capacity is n: nothing allocates
  for (int j = 0; j < k; ++j) {
    active_step_sizes_.push_back(
        step_sizes_[k == 1 ? 0 : static_cast<int>(std::lround(double(j) * (n - 1) / (k - 1)))]);
  }
}

void Ilqg::Reset() {
  has_plan_ = false;
  needs_warm_start_ = has_state_;
  regularization_ = settings_.regularization_initial;
  stats_ = {};
}

void Ilqg::GetPlan(plan::Plan* out) const {
  if (!has_plan_) {
    *out = plan::Plan{};
    return;
  }
  // The held plan's first knots, element for element: what the sim evaluates inside them is what
  // the planner's own rollout of the held plan evaluated (with gains at every published feedback
  // knot; a shorter gain_horizon holds the last one instead).
  const int f = std::min(settings_.PublishedFeedbackKnots(), held_.num_feedback_knots);
  const std::size_t nf = f;
  out->interpolation = held_.interpolation;
  out->nu = held_.nu;
  out->times = held_.times;
  out->actions = held_.actions;
  out->num_feedback_knots = f;
  out->nq = held_.nq;
  out->nv = held_.nv;
  out->na = held_.na;
  out->qpos_ref.assign(held_.qpos_ref.begin(), held_.qpos_ref.begin() + nf * held_.nq);
  out->qvel_ref.assign(held_.qvel_ref.begin(), held_.qvel_ref.begin() + nf * held_.nv);
  out->act_ref.assign(held_.act_ref.begin(), held_.act_ref.begin() + nf * held_.na);
  const std::size_t ng = std::min(settings_.PublishedGainKnots(), f);
  out->gains.assign(held_.gains.begin(), held_.gains.begin() + ng * held_.nu * held_.Ndx());
}

void Ilqg::FillKnotTimes() {
  double time = state_.time;
  for (int t = 0; t < steps_; ++t) {
    knot_times_[t] = time;
    time += model_->opt.timestep;
  }
}

void Ilqg::EnsureThreads(int num_threads) {
  while (static_cast<int>(threads_.size()) < num_threads) {
    threads_.push_back(std::make_unique<ThreadScratch>(model_.get(), cost_));
  }
}

void Ilqg::InitialPlan(plan::Plan* out) const {
  const int nq = model_->nq, nv = model_->nv, na = model_->na;
  out->interpolation = plan::Interpolation::kLinear;
  out->nu = nu_;
  out->nq = nq;
  out->nv = nv;
  out->na = na;
  out->num_feedback_knots = steps_;
  out->times = knot_times_;
  out->actions.resize(static_cast<std::size_t>(steps_) * nu_);
  out->qpos_ref.resize(static_cast<std::size_t>(steps_) * nq);
  out->qvel_ref.resize(static_cast<std::size_t>(steps_) * nv);
  out->act_ref.resize(static_cast<std::size_t>(steps_) * na);
  out->gains.assign(static_cast<std::size_t>(steps_) * nu_ * ndx_, 0.0);
  for (int t = 0; t < steps_; ++t) {
    for (int i = 0; i < nu_; ++i) {
      double u = state_.ctrl.empty() ? 0.0 : state_.ctrl[i];
      if (model_->actuator_ctrllimited[i]) {
        u = std::clamp(u, model_->actuator_ctrlrange[2 * i], model_->actuator_ctrlrange[2 * i + 1]);
      }
      out->actions[t * nu_ + i] = u;
    }
    std::copy(state_.qpos.begin(), state_.qpos.end(), out->qpos_ref.begin() + t * nq);
    std::copy(state_.qvel.begin(), state_.qvel.end(), out->qvel_ref.begin() + t * nv);
    for (int i = 0; i < na; ++i) {
      out->act_ref[t * na + i] = state_.act.empty() ? 0.0 : state_.act[i];
    }
  }
}

void Ilqg::InterpolateKnot(int t, int before, int after) {
  const double s = double(t - before) / (after - before);
  const KnotModel& a = knots_[before];
  const KnotModel& b = knots_[after];
  KnotModel& k = knots_[t];
  k.A = (1 - s) * a.A + s * b.A;
  k.B = (1 - s) * a.B + s * b.B;
  k.sensor_x = (1 - s) * a.sensor_x + s * b.sensor_x;
  k.sensor_u = (1 - s) * a.sensor_u + s * b.sensor_u;
}

void Ilqg::ChooseEvaluatedKnots(mpc_server::ThreadPool* pool) {
  const mjModel* m = model_.get();
  const rollout::Trajectory& nominal = *nominal_;
  // Without contact knots the set is the regular one, indexed once at construction.
  if (!settings_.contact_knots || settings_.derivative_skip == 0) return;
  pool->ParallelFor(steps_, [&](int t, int thread) {
    mjData* d = threads_[thread]->worker.data();
    rollout::ResetStepInputs(m, d);
    std::copy_n(nominal.qpos(t), m->nq, d->qpos);
    mj_fwdPosition(m, d);
    uint64_t touching = 0;
    for (int c = 0; c < d->ncon; ++c) {
      touching |= uint64_t{1} << (d->contact[c].geom1 % 64);
      touching |= uint64_t{1} << (d->contact[c].geom2 % 64);
    }
    contact_sets_[t] = touching;
  });
  evaluated_knots_.clear();
  size_t next_regular = 0;
  for (int t = 0; t < steps_; ++t) {
    const bool regular = next_regular < regular_knots_.size() && regular_knots_[next_regular] == t;
    if (regular) ++next_regular;
    const bool changes_here = t > 0 && contact_sets_[t] != contact_sets_[t - 1];
    const bool changes_next = t + 1 < steps_ && contact_sets_[t + 1] != contact_sets_[t];
    if (regular || changes_here || changes_next) evaluated_knots_.push_back(t);
  }
  IndexEvaluatedKnots();
}

void Ilqg::IndexEvaluatedKnots() {
  // The evaluated knots on either side of each knot, for the interpolation.
  size_t i = 0;
  for (int t = 0; t < steps_; ++t) {
    while (i + 1 < evaluated_knots_.size() && evaluated_knots_[i + 1] <= t) ++i;
    previous_evaluated_[t] = evaluated_knots_[i];
    next_evaluated_[t] = evaluated_knots_[std::min(i + 1, evaluated_knots_.size() - 1)];
  }
}

void Ilqg::ComputeDerivatives(mpc_server::ThreadPool* pool) {
  const mjModel* m = model_.get();
  const rollout::Trajectory& nominal = *nominal_;
  ChooseEvaluatedKnots(pool);
  pool->ParallelFor(static_cast<int>(evaluated_knots_.size()), [&](int i, int thread) {
    const int t = evaluated_knots_[i];
    mjData* d = threads_[thread]->worker.data();
    // A fresh start per knot, so that the result does not depend on which thread (and which
    // earlier knot) used this mjData.
    rollout::ResetStepInputs(m, d);
    d->time = nominal.time(t);
    std::copy_n(nominal.qpos(t), m->nq, d->qpos);
    std::copy_n(nominal.qvel(t), m->nv, d->qvel);
    std::copy_n(nominal.act(t), m->na, d->act);
    std::copy_n(nominal.ctrl(t), m->nu, d->ctrl);
    std::copy(state_.mocap_pos.begin(), state_.mocap_pos.end(), d->mocap_pos);
    std::copy(state_.mocap_quat.begin(), state_.mocap_quat.end(), d->mocap_quat);
    mj_forward(m, d);
    KnotModel& k = knots_[t];
    // Forward differences: in MuJoCo 2.2.2 the centred sensor derivatives with respect to the
    // controls come out with the wrong sign (tests/costs checks this).
    mjd_transitionFD(m, d, settings_.finite_difference_eps, 0, k.A.data(), k.B.data(),
                     k.sensor_x.data(), k.sensor_u.data());
  });

  const double scale = 1.0 / steps_;
  pool->ParallelFor(steps_, [&](int t, int thread) {
    if (previous_evaluated_[t] != t) InterpolateKnot(t, previous_evaluated_[t], next_evaluated_[t]);
    costs::ResidualInputs in;
    in.sensordata = nominal.sensordata(t);
    in.qpos = nominal.qpos(t);
    in.qvel = nominal.qvel(t);
    in.act = nominal.act(t);
    in.ctrl = nominal.ctrl(t);
    in.time = nominal.time(t);
    KnotModel& k = knots_[t];
    costs::CostDerivatives& derivatives = *threads_[thread]->cost_derivatives;
    derivatives.ComputeResidualJacobians(in, k.sensor_x.data(), k.sensor_u.data());
    derivatives.ComputeStageDerivatives(scale);
    k.cost = derivatives.value();
    k.cost_x = derivatives.cost_x();
    k.cost_u = derivatives.cost_u();
    k.cost_xx = derivatives.cost_xx();
    k.cost_uu = derivatives.cost_uu();
    k.cost_ux = derivatives.cost_ux();
  });
}

void Ilqg::BuildCandidate(double alpha, plan::Plan* out) const {
  const rollout::Trajectory& nominal = *nominal_;
  const int nq = model_->nq, nv = model_->nv, na = model_->na;
  out->interpolation = plan::Interpolation::kLinear;
  out->nu = nu_;
  out->nq = nq;
  out->nv = nv;
  out->na = na;
  out->num_feedback_knots = steps_;
  out->times.resize(steps_);
  out->actions.resize(static_cast<std::size_t>(steps_) * nu_);
  out->qpos_ref.resize(static_cast<std::size_t>(steps_) * nq);
  out->qvel_ref.resize(static_cast<std::size_t>(steps_) * nv);
  out->act_ref.resize(static_cast<std::size_t>(steps_) * na);
  out->gains.resize(static_cast<std::size_t>(steps_) * nu_ * ndx_);
  for (int t = 0; t < steps_; ++t) {
    // The last knot's control is held from the one before (the rollout convention).
    const int u_knot = std::min(t, steps_ - 2);
    out->times[t] = nominal.time(t);
    const double* u = nominal.ctrl(u_knot);
    const Eigen::VectorXd& du = backward_.du(u_knot);
    for (int i = 0; i < nu_; ++i) out->actions[t * nu_ + i] = u[i] + alpha * du[i];
    std::copy_n(nominal.qpos(t), nq, out->qpos_ref.data() + t * nq);
    std::copy_n(nominal.qvel(t), nv, out->qvel_ref.data() + t * nv);
    std::copy_n(nominal.act(t), na, out->act_ref.data() + t * na);
    Eigen::Map<RowMajorMatrix>(out->gains.data() + t * nu_ * ndx_, nu_, ndx_) =
        backward_.gains(u_knot);
  }
}

void Ilqg::Iterate(mpc_server::ThreadPool* pool) {
  PrepareIteration(pool);
  FinishIteration(pool);
}

void Ilqg::PrepareIteration(mpc_server::ThreadPool* pool) {
  if (cost_ == nullptr) throw std::logic_error("ilqg: Iterate before SetCost");
  if (!has_state_) throw std::logic_error("ilqg: Iterate before SetState");
  const Clock::time_point start = Clock::now();
  prepare_start_ = start;
  fresh_state_ = false;
  EnsureThreads(pool->num_threads());
  stats_.diverged_rollouts = 0;
  stats_.improved = false;
  stats_.step_size = 0;
  stats_.derivatives_ms = 0;
  stats_.derivative_knots = 0;
  stats_.backward_pass_ms = 0;

  if (needs_warm_start_) {
    if (has_plan_) {
      RetimePlan(model_.get(), held_, knot_times_.data(), steps_, &warm_);
      std::swap(held_, warm_);
    } else {
      InitialPlan(&held_);
      has_plan_ = true;
    }
    needs_warm_start_ = false;
  }

  rollout::RolloutWorker& main_worker = threads_[0]->worker;
  double nominal_return = main_worker.Rollout(state_, held_, *cost_, nominal_.get());
  if (nominal_->diverged()) {
    // The warm start no longer works from this state: start over from holding the controls.
    ++stats_.diverged_rollouts;
    InitialPlan(&held_);
    nominal_return = main_worker.Rollout(state_, held_, *cost_, nominal_.get());
  }
  const Clock::time_point nominal_done = Clock::now();
  prepare_rollouts_ms_ = Milliseconds(start, nominal_done);
  nominal_return_ = nominal_return;
  solved_ = false;
  prepared_ = true;
  if (nominal_->diverged()) {
    ++stats_.diverged_rollouts;
    return;
  }
  {
    ComputeDerivatives(pool);
    const Clock::time_point derivatives_done = Clock::now();
    stats_.derivatives_ms = Milliseconds(nominal_done, derivatives_done);
    stats_.derivative_knots = static_cast<int>(evaluated_knots_.size());

    for (int t = 0; t < steps_ - 1; ++t) {
      const double* u = nominal_->ctrl(t);
      for (int i = 0; i < nu_; ++i) {
        double lo = -std::numeric_limits<double>::infinity();
        double hi = std::numeric_limits<double>::infinity();
        if (model_->actuator_ctrllimited[i]) {
          // The applied controls are clamped, so 0 lies in the box (max/min guard rounding).
          lo = std::min(model_->actuator_ctrlrange[2 * i] - u[i], 0.0);
          hi = std::max(model_->actuator_ctrlrange[2 * i + 1] - u[i], 0.0);
        }
        lower_[t * nu_ + i] = lo;
        upper_[t * nu_ + i] = hi;
      }
    }
    bool solved = false;
    for (int attempt = 0; attempt <= settings_.max_regularization_retries; ++attempt) {
      solved = backward_.Run(knots_, lower_.data(), upper_.data(), regularization_);
      if (solved) break;
      regularization_ =
          std::min(regularization_ * settings_.regularization_factor, settings_.regularization_max);
    }
    const Clock::time_point backward_done = Clock::now();
    stats_.backward_pass_ms = Milliseconds(derivatives_done, backward_done);
    solved_ = solved;
  }
}

void Ilqg::FinishIteration(mpc_server::ThreadPool* pool) {
  if (!prepared_) throw std::logic_error("ilqg: FinishIteration before PrepareIteration");
  prepared_ = false;
  const Clock::time_point finish_start = Clock::now();
  double rollouts_ms = prepare_rollouts_ms_;
  double nominal_return = nominal_return_;
  const bool solved = solved_;
  if (nominal_->diverged()) {
    std::swap(held_trajectory_, nominal_);
  } else {
    int best = -1;
    if (solved) {
      const int n = static_cast<int>(active_step_sizes_.size());
      // From a fresh state the nominal's return (from the prepared state) is no baseline: the
      // step-0 candidate — the nominal controls with the new feedback — rolled out from the
      // fresh state is, in the same parallel batch.
      const int count = fresh_state_ ? n + 1 : n;
      pool->ParallelFor(count, [&](int i, int thread) {
        BuildCandidate(i < n ? active_step_sizes_[i] : 0.0, &candidates_[i]);
        candidate_returns_[i] = threads_[thread]->worker.Rollout(state_, candidates_[i], *cost_,
                                                                 candidate_trajectories_[i].get());
      });
      if (fresh_state_ && candidate_trajectories_[n]->diverged()) {
        ++stats_.diverged_rollouts;  // keep the plan held unless a step improves on nothing
        nominal_return = std::numeric_limits<double>::infinity();
      } else if (fresh_state_) {
        // The baseline replaces the nominal: it is what "no step" means from the fresh state.
        nominal_return = candidate_returns_[n];
        std::swap(held_, candidates_[n]);
        std::swap(nominal_, candidate_trajectories_[n]);
      }
      double best_return = nominal_return;
      for (int i = 0; i < n; ++i) {
        if (candidate_trajectories_[i]->diverged()) {
          ++stats_.diverged_rollouts;
        } else if (candidate_returns_[i] < best_return) {
          best_return = candidate_returns_[i];
          best = i;
        }
      }
    }
    if (best >= 0) {
      const double alpha = active_step_sizes_[best];
      const double expected =
          -(alpha * backward_.expected_linear() + alpha * alpha * backward_.expected_quadratic());
      const double actual = nominal_return - candidate_returns_[best];
      if (actual > 0.5 * expected || alpha > 0.3) {
        regularization_ = std::max(regularization_ / settings_.regularization_factor,
                                   settings_.regularization_min);
      }
      std::swap(held_, candidates_[best]);
      std::swap(held_trajectory_, candidate_trajectories_[best]);
      stats_.improved = true;
      stats_.step_size = alpha;
    } else {
      if (solved) {
        regularization_ = std::min(regularization_ * settings_.regularization_factor,
                                   settings_.regularization_max);
      }
      std::swap(held_trajectory_, nominal_);
    }
    rollouts_ms += Milliseconds(finish_start, Clock::now());
  }

  ++stats_.iteration;
  stats_.rollouts_ms = rollouts_ms;
  stats_.total_return = held_trajectory_->total_return();
  stats_.regularization = regularization_;
  stats_.total_ms = Milliseconds(prepare_start_, Clock::now());
}

}  // namespace hbmpc::mpc_server::ilqg
