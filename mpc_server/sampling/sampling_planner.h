#pragma once
// Predictive sampling (the MJPC port's sampling planner): the plan is a spline of P knots spread
// over the horizon. Each iteration re-times the current plan to knots starting at the state's time
// (the warm start), keeps it noise-free as candidate 0 (the nominal), perturbs N − 1 copies with
// seeded Gaussian noise, rolls all N out in parallel on the planning model and keeps the lowest
// return (ties: lowest index; diverged candidates are discarded and counted). Because the nominal
// is always rolled out again, the return cannot increase while the state stays the same.

#include <mujoco/mujoco.h>

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "model/model.h"
#include "mpc_server/planner.h"
#include "mpc_server/rollout/rollout.h"
#include "mpc_server/rollout/trajectory.h"
#include "plan/evaluator.h"
#include "plan/plan.h"

namespace hbmpc::mpc_server::sampling {

struct SamplingSettings {
  double horizon = 1.0;              // s; the rollouts have floor(horizon / timestep + 1) knots
  double planning_timestep = 0.015;  // s; the planner's model copy steps with this
  int num_knots = 3;                 // P ≥ 1 spline knots, evenly spread over the rollout span
  plan::Interpolation interpolation = plan::Interpolation::kCubic;
  int num_candidates = 10;  // N ≥ 1, the nominal included
  double noise_std = 0.05;  // × half the control range (absolute for actuators without a range)
  // noise_std in ctrl units (rad for the H1's position servos) for every actuator. Relative noise
  // gives the joints with the widest ranges the most: on the H1 a hip pitch 0.14 rad, a hip roll
  // 0.02, though the rolls and ankles are what keep it standing (docs/research/realtime.md, P24).
  bool absolute_noise = false;
  uint64_t seed = 0;
  // Roll out on a copy whose only contacts are the feet and hands against the world and free
  // objects (model::KeepEndLinkContacts): ≈ 25 % cheaper steps on the Push scene.
  bool end_link_contacts = false;
};

// floor(horizon / timestep + 1): 67 for 1.0 s at 0.015 s, 24 for 0.35 s.
int PlanningSteps(double horizon, double timestep);

class SamplingPlanner final : public mpc_server::Planner {
 public:
  // Copies the model (with the planning timestep). Throws std::invalid_argument for settings out
  // of range.
  SamplingPlanner(const mjModel* model, const SamplingSettings& settings);
  ~SamplingPlanner() override;

  std::string name() const override { return "sampling"; }
  // Allocates when the residual dimension changes (the trajectories are resized).
  void SetCost(const costs::Cost* cost) override;
  // Throws std::invalid_argument when the state does not fit the model.
  void SetState(const mpc_server::PlannerState& state) override;
  // Needs a cost and a state (std::logic_error otherwise). A null pool runs inline. Allocates only
  // when the pool has more threads than any before (one mjData per thread).
  void Iterate(mpc_server::ThreadPool* pool) override;
  void GetPlan(plan::Plan* out) const override;
  const mpc_server::IterationStats& stats() const override { return stats_; }
  void Reset() override;
  // Rolls out ⌈effort × num_candidates⌉ candidates (at least 2 when there are, the nominal and
  // one perturbed), the first ones: the same noise as at full effort, fewer draws.
  void SetEffort(double effort) override;
  int active_candidates() const { return active_candidates_; }

  // For tests and diagnostics: the last iteration's candidates (candidate 0 is the nominal).
  const SamplingSettings& settings() const { return settings_; }
  const mjModel* planning_model() const { return model_.get(); }
  const std::vector<double>& noise_scales() const { return noise_scales_; }  // σ per actuator
  int steps() const { return steps_; }
  int winner() const { return winner_; }
  const plan::Plan& candidate(int i) const { return candidates_[i]; }
  const rollout::Trajectory& candidate_trajectory(int i) const { return trajectories_[i]; }

 private:
  void SetKnotTimes(double start_time);
  void WriteNominal();  // candidate 0: the plan held, re-timed, or the state's controls
  void RolloutCandidate(int i, int thread);

  SamplingSettings settings_;
  model::ModelPtr model_;
  int steps_ = 0;
  std::vector<double> noise_scales_;  // nu

  const costs::Cost* cost_ = nullptr;
  mpc_server::PlannerState state_;
  bool has_state_ = false;

  std::vector<std::unique_ptr<rollout::RolloutWorker>> workers_;  // one per pool thread
  plan::PlanEvaluator resampler_;                                 // re-times the held plan
  std::vector<plan::Plan> candidates_;                            // N
  std::vector<rollout::Trajectory> trajectories_;                 // N
  plan::Plan best_;                                               // the plan held
  bool has_plan_ = false;
  int winner_ = 0;
  int active_candidates_ = 0;            // set from settings_ in the constructor
  uint64_t iterations_since_reset_ = 0;  // the noise streams' iteration index
  mpc_server::IterationStats stats_;
};

}  // namespace hbmpc::mpc_server::sampling
