#include "mpc_server/sampling/sampling_planner.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "model/planning_contacts.h"
#include "mpc_server/sampling/candidate_noise.h"
#include "mpc_server/thread_pool.h"
#include "random/rng.h"

namespace hbmpc::mpc_server::sampling {
namespace {

using Clock = std::chrono::steady_clock;

double MillisecondsSince(Clock::time_point start) {
  return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

void CheckSettings(const SamplingSettings& s) {
  const auto fail = [](const std::string& what) {
    throw std::invalid_argument("sampling settings: " + what);
  };
  if (!(s.planning_timestep > 0) || !std::isfinite(s.planning_timestep)) {
    fail("planning_timestep must be finite and > 0");
  }
  if (!(s.horizon >= s.planning_timestep) || !std::isfinite(s.horizon)) {
    fail("horizon must be finite and at least one planning timestep");
  }
  if (s.num_knots < 1) fail("num_knots must be >= 1");
  if (s.num_candidates < 1) fail("num_candidates must be >= 1");
  if (!(s.noise_std >= 0) || !std::isfinite(s.noise_std)) fail("noise_std must be finite, >= 0");
  if (s.interpolation != plan::Interpolation::kZero &&
      s.interpolation != plan::Interpolation::kLinear &&
      s.interpolation != plan::Interpolation::kCubic) {
    fail("unknown interpolation");
  }
}

}  // namespace

int PlanningSteps(double horizon, double timestep) {
  return static_cast<int>(std::floor(horizon / timestep + 1));
}

SamplingPlanner::SamplingPlanner(const mjModel* model, const SamplingSettings& settings)
    : settings_((CheckSettings(settings), settings)),
      model_(model::PlanningCopy(model, settings.planning_timestep, settings.end_link_contacts)),
      steps_(PlanningSteps(settings.horizon, settings.planning_timestep)),
      noise_scales_(model->nu),
      resampler_(model_.get()),
      candidates_(settings.num_candidates),
      active_candidates_(settings.num_candidates) {
  NoiseScales(model_.get(), settings_.noise_std, settings_.absolute_noise, noise_scales_.data());
  const int nu = model_->nu;
  for (plan::Plan& candidate : candidates_) {
    candidate.interpolation = settings_.interpolation;
    candidate.nu = nu;
    candidate.times.resize(settings_.num_knots);
    candidate.actions.resize(settings_.num_knots * nu);
  }
  best_ = candidates_[0];
  stats_.total_return = std::numeric_limits<double>::infinity();
}

SamplingPlanner::~SamplingPlanner() = default;

void SamplingPlanner::SetCost(const costs::Cost* cost) {
  cost_ = cost;
  if (!cost) return;
  if (trajectories_.empty() || trajectories_[0].residual_dim() != cost->residual_dim()) {
    trajectories_.assign(settings_.num_candidates,
                         rollout::Trajectory(model_.get(), cost->residual_dim(), steps_));
  }
}

void SamplingPlanner::SetState(const mpc_server::PlannerState& state) {
  rollout::CheckPlannerState(model_.get(), state);
  // Assignment keeps the vectors' capacity: no allocation once the sizes have been seen.
  state_.time = state.time;
  state_.qpos.assign(state.qpos.begin(), state.qpos.end());
  state_.qvel.assign(state.qvel.begin(), state.qvel.end());
  state_.act.assign(state.act.begin(), state.act.end());
  state_.mocap_pos.assign(state.mocap_pos.begin(), state.mocap_pos.end());
  state_.mocap_quat.assign(state.mocap_quat.begin(), state.mocap_quat.end());
  state_.ctrl.assign(state.ctrl.begin(), state.ctrl.end());
  has_state_ = true;
  stats_.iteration = 0;
}

void SamplingPlanner::Reset() {
  has_plan_ = false;
  winner_ = 0;
  iterations_since_reset_ = 0;
  stats_ = mpc_server::IterationStats();
  stats_.total_return = std::numeric_limits<double>::infinity();
}

void SamplingPlanner::GetPlan(plan::Plan* out) const {
  if (!has_plan_) {
    *out = plan::Plan();
    out->interpolation = settings_.interpolation;
    out->nu = model_->nu;
    return;
  }
  *out = best_;
}

void SamplingPlanner::SetKnotTimes(double start_time) {
  // Evenly over the rollout's span, so that the last knot is the last rollout knot's time.
  const int p = settings_.num_knots;
  const double span = (steps_ - 1) * model_->opt.timestep;
  std::vector<double>& times = candidates_[0].times;
  for (int k = 0; k < p; ++k) times[k] = p == 1 ? start_time : start_time + span * k / (p - 1);
  for (int i = 1; i < settings_.num_candidates; ++i) candidates_[i].times = times;
}

void SamplingPlanner::WriteNominal() {
  const int nu = model_->nu;
  plan::Plan& nominal = candidates_[0];
  for (int k = 0; k < settings_.num_knots; ++k) {
    double* action = nominal.actions.data() + k * nu;
    if (has_plan_) {
      // Past the held plan's end: its last action, as the sim would hold it.
      if (!resampler_.Evaluate(best_, nominal.times[k], nullptr, nullptr, nullptr, action)) {
        std::copy_n(best_.Action(best_.NumKnots() - 1), nu, action);
      }
    } else if (!state_.ctrl.empty()) {
      std::copy_n(state_.ctrl.data(), nu, action);
    } else {
      std::fill_n(action, nu, 0.0);
    }
  }
  ClampActions(model_.get(), settings_.num_knots, nominal.actions.data());
}

void SamplingPlanner::RolloutCandidate(int i, int thread) {
  plan::Plan& candidate = candidates_[i];
  if (i > 0) {
    const uint64_t seed =
        random::DeriveSeed(settings_.seed, CandidateStream(iterations_since_reset_, i));
    PerturbActions(model_.get(), candidates_[0].actions.data(), settings_.num_knots,
                   noise_scales_.data(), seed, candidate.actions.data());
  }
  workers_[thread]->Rollout(state_, candidate, *cost_, &trajectories_[i]);
}

void SamplingPlanner::SetEffort(double effort) {
  const int n = settings_.num_candidates;
  active_candidates_ =
      std::clamp(static_cast<int>(std::ceil(effort * n - 1e-9)), std::min(2, n), n);
}

void SamplingPlanner::Iterate(mpc_server::ThreadPool* pool) {
  if (!cost_) throw std::logic_error("SamplingPlanner::Iterate: no cost set");
  if (!has_state_) throw std::logic_error("SamplingPlanner::Iterate: no state set");
  const Clock::time_point start = Clock::now();
  const int threads = pool ? pool->num_threads() : 1;
  while (static_cast<int>(workers_.size()) < threads) {
    workers_.push_back(std::make_unique<rollout::RolloutWorker>(model_.get()));
  }

  SetKnotTimes(state_.time);
  WriteNominal();

  const Clock::time_point rollouts_start = Clock::now();
  const int n = active_candidates_;
  const auto task = [this](int i, int thread) { RolloutCandidate(i, thread); };
  if (pool) {
    pool->ParallelFor(n, task);
  } else {
    for (int i = 0; i < n; ++i) task(i, 0);
  }
  stats_.rollouts_ms = MillisecondsSince(rollouts_start);

  // Strictly lower wins, so ties keep the lowest index; +inf (diverged) never wins over a finite
  // return, and if everything diverged the nominal stays.
  int winner = 0;
  int diverged = 0;
  for (int i = 0; i < n; ++i) {
    const rollout::Trajectory& trajectory = trajectories_[i];
    if (trajectory.diverged()) {
      ++diverged;
      continue;
    }
    if (trajectory.total_return() < trajectories_[winner].total_return() ||
        trajectories_[winner].diverged()) {
      winner = i;
    }
  }
  winner_ = winner;
  best_.times = candidates_[winner].times;
  best_.actions = candidates_[winner].actions;
  has_plan_ = true;
  ++iterations_since_reset_;

  ++stats_.iteration;
  stats_.total_return = trajectories_[winner].total_return();
  stats_.diverged_rollouts = diverged;
  stats_.improved = winner != 0;
  stats_.total_ms = MillisecondsSince(start);
}

}  // namespace hbmpc::mpc_server::sampling
