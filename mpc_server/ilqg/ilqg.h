#pragma once
// iLQG (iterative LQR with Gauss–Newton cost Hessians and control limits) on a copy of the model
// stepping with the planning timestep. One Iterate:
//  1. Warm start (first iteration after SetState): the held plan re-timed onto the new knot times
//     (retime.h); with no plan yet, the state's ctrl (else zeros), clamped, held over the horizon.
//  2. Nominal rollout of the held plan (rollout::Rollout, the sim's plan evaluation): x̄_t, ū_t.
//  3. Derivatives at the knots in parallel: mjd_transitionFD (forward differences; the dynamics
//     A, B and the sensor Jacobians), every (skip + 1)-th knot and the last, linear in between;
//     then Gauss–Newton cost derivatives (costs/cost_derivatives.h) with weights / T.
//  4. Backward pass (backward_pass.h) with μ raised ×factor and retried on failure.
//  5. Line search: the policies u = ū_t + α du_t + K_t (x ⊖ x̄_t), clamped, expressed as plans
//     with feedback at every knot, rolled out in parallel for the log-spaced step sizes; the
//     lowest return wins if it beats the nominal's, otherwise the held plan is kept. μ shrinks
//     on a good step (actual / expected improvement > 0.5 or α > 0.3), grows when nothing
//     improved, and stays otherwise; it is clamped to its bounds.
// Diverging rollouts (non-finite, MuJoCo warnings) count in stats().diverged_rollouts and never
// win. Results do not depend on the pool's thread count: every knot and candidate has its own
// slot, and every mjData is reset before use.
//
// Allocation: SetCost and SetState size the storage; an Iterate with a pool larger than any seen
// before creates the extra per-thread scratch; otherwise iterations allocate nothing.

#include <mujoco/mujoco.h>

#include <chrono>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "costs/cost_derivatives.h"
#include "model/model.h"
#include "mpc_server/ilqg/backward_pass.h"
#include "mpc_server/ilqg/ilqg_settings.h"
#include "mpc_server/ilqg/knot_model.h"
#include "mpc_server/planner.h"
#include "mpc_server/rollout/rollout.h"
#include "mpc_server/rollout/trajectory.h"
#include "plan/plan.h"

namespace hbmpc::mpc_server::ilqg {

class Ilqg : public mpc_server::Planner {
 public:
  // Copies `model` (which need not outlive the planner) and sets the copy's timestep to
  // settings.planning_timestep. Throws std::invalid_argument for bad settings.
  explicit Ilqg(const mjModel* model, IlqgSettings settings = {});
  ~Ilqg() override;

  std::string name() const override { return "ilqg"; }
  void SetCost(const costs::Cost* cost) override;
  void SetState(const mpc_server::PlannerState& state) override;
  // Throws std::logic_error before SetCost and SetState.
  void Iterate(mpc_server::ThreadPool* pool) override;
  void PrepareIteration(mpc_server::ThreadPool* pool) override;
  // After PrepareIteration: the line search starts from `state`, against the step-0 plan rolled
  // out from it. Before any preparation it is SetState. Both throw std::invalid_argument for a
  // state that does not fit the model or has a non-finite time.
  void SetFreshState(const mpc_server::PlannerState& state) override;
  // Throws std::logic_error without a PrepareIteration before it.
  void FinishIteration(mpc_server::ThreadPool* pool) override;
  // The held plan with feedback at its first settings().PublishedFeedbackKnots() knots only, and
  // gains at the first settings().PublishedGainKnots() of those.
  void GetPlan(plan::Plan* out) const override;
  const mpc_server::IterationStats& stats() const override { return stats_; }
  void Reset() override;
  // The line search's step sizes: ⌈effort × num_step_sizes⌉ of them, spread over the whole range
  // (the largest and the smallest kept), all of them at 1.
  void SetEffort(double effort) override;
  const std::vector<double>& active_step_sizes() const { return active_step_sizes_; }

  const IlqgSettings& settings() const { return settings_; }
  const mjModel* planning_model() const { return model_.get(); }
  int steps() const { return steps_; }
  double regularization() const { return regularization_; }
  // The last backward pass (knots t < steps − 1): whether control row `row` was clamped by the
  // box QP, i.e. its feedback gains are zero.
  bool clamped(int t, int row) const { return backward_.clamped(t, row); }
  // The rollout of the plan now held (valid after an Iterate).
  const rollout::Trajectory& held_trajectory() const { return *held_trajectory_; }
  // The knots whose derivatives the last iteration evaluated (the rest were interpolated).
  const std::vector<int>& evaluated_knots() const { return evaluated_knots_; }

 private:
  struct ThreadScratch;

  void CheckState(const mpc_server::PlannerState& state) const;
  void EnsureThreads(int num_threads);
  void InitialPlan(plan::Plan* out) const;
  // Knot times of the horizon from the state's time, accumulated as mj_step advances d->time.
  void FillKnotTimes();
  // With contact_knots: the regular knots plus both knots around each contact change along the
  // nominal (contacts from mj_fwdPosition at each knot, as a bit set of the geoms touching).
  void ChooseEvaluatedKnots(mpc_server::ThreadPool* pool);
  // previous_evaluated_ and next_evaluated_ from evaluated_knots_.
  void IndexEvaluatedKnots();
  void ComputeDerivatives(mpc_server::ThreadPool* pool);
  void InterpolateKnot(int t, int before, int after);
  // Candidate plan for step size alpha around the nominal trajectory.
  void BuildCandidate(double alpha, plan::Plan* out) const;

  IlqgSettings settings_;
  model::ModelPtr model_;
  const costs::Cost* cost_ = nullptr;
  int steps_ = 0, ndx_ = 0, nu_ = 0;

  mpc_server::PlannerState state_;
  bool has_state_ = false;
  bool needs_warm_start_ = false;
  bool has_plan_ = false;
  plan::Plan held_, warm_;
  std::unique_ptr<rollout::Trajectory> held_trajectory_, nominal_;

  std::vector<std::unique_ptr<ThreadScratch>> threads_;
  std::vector<double> knot_times_;
  std::vector<int> regular_knots_;      // every (skip + 1)-th and the last
  std::vector<int> evaluated_knots_;    // knots with their own mjd_transitionFD, ascending
  std::vector<uint64_t> contact_sets_;  // per knot, for contact_knots
  std::vector<int> previous_evaluated_, next_evaluated_;  // per knot: the evaluated ones around it
  std::vector<KnotModel> knots_;
  std::vector<double> lower_, upper_;  // du bounds, (steps − 1) × nu
  BackwardPass backward_;
  double regularization_ = 1.0;

  std::vector<double> step_sizes_;
  std::vector<double> active_step_sizes_;  // what the line search tries (SetEffort)
  std::vector<plan::Plan> candidates_;
  std::vector<std::unique_ptr<rollout::Trajectory>> candidate_trajectories_;
  std::vector<double> candidate_returns_;

  mpc_server::IterationStats stats_;

  // Between PrepareIteration and FinishIteration.
  bool prepared_ = false;
  bool solved_ = false;        // the backward pass succeeded
  bool fresh_state_ = false;   // SetFreshState since the preparation (cleared by the next one)
  double nominal_return_ = 0;  // of the nominal from the prepared state
  double prepare_rollouts_ms_ = 0;
  std::chrono::steady_clock::time_point prepare_start_;
};

}  // namespace hbmpc::mpc_server::ilqg
