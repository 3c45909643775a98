#pragma once
// The interface every planner implements (iLQG in ilqg/, predictive sampling in sampling/).
// mpc_server owns one planner: it sets the state it plans from, runs iterations (exactly N per
// state in lockstep, continuously in realtime) and publishes the plan after each.

#include <mujoco/mujoco.h>

#include <cstdint>
#include <string>
#include <vector>

#include "costs/cost.h"
#include "plan/plan.h"

namespace hbmpc::mpc_server {

class ThreadPool;

// The state to plan from: a robot_state_t's physics part.
struct PlannerState {
  double time = 0;
  std::vector<double> qpos, qvel, act;
  std::vector<double> mocap_pos, mocap_quat;  // nmocap × 3, × 4
  std::vector<double> ctrl;                   // the controls last applied (warm start hint)
};

// Wall time of the last iteration by phase (ms), and what it achieved.
struct IterationStats {
  int iteration = 0;  // iterations run since the last SetState
  double total_ms = 0;
  double derivatives_ms = 0;    // dynamics and cost derivatives (iLQG)
  int derivative_knots = 0;     // knots with their own finite-difference derivatives (iLQG)
  double backward_pass_ms = 0;  // iLQG
  double rollouts_ms = 0;       // nominal + line search (iLQG) / candidates (sampling)
  double total_return = 0;      // mean stage cost of the plan now held
  double regularization = 0;    // iLQG
  double step_size = 0;         // iLQG: the accepted line-search step (0: none improved)
  int diverged_rollouts = 0;    // rollouts discarded as diverging (non-finite or MuJoCo warning)
  bool improved = false;        // the iteration lowered the return
};

class Planner {
 public:
  virtual ~Planner() = default;

  virtual std::string name() const = 0;  // "ilqg", "sampling"

  // The cost the planner minimises; it stays owned by the caller and must outlive the planner.
  // Changing the cost's parameters between iterations is allowed.
  virtual void SetCost(const costs::Cost* cost) = 0;

  // The state to plan from. The previous plan is kept and re-timed as the warm start.
  virtual void SetState(const PlannerState& state) = 0;

  // One planning iteration; uses the pool's threads for its parallel parts. Deterministic: the same
  // state, settings and seed give the same plan whatever the pool's thread count.
  virtual void Iterate(ThreadPool* pool) = 0;
  // Real-time iteration: one iteration in two halves, so that the newest state enters as late as
  // possible and a plan answers a state only as old as the second half. PrepareIteration does what
  // needs only the state set before (iLQG: the nominal rollout, derivatives and backward pass);
  // SetFreshState then swaps in a newer state without re-timing the warm start; FinishIteration
  // does the rest from it (iLQG: the line search, whose feedback absorbs the difference).
  // Prepare + Finish without a fresh state is exactly Iterate. Planners with nothing to prepare
  // keep these defaults: the fresh state is an ordinary SetState and Finish is the whole iteration.
  virtual void PrepareIteration(ThreadPool* /*pool*/) {}
  virtual void SetFreshState(const PlannerState& state) { SetState(state); }
  virtual void FinishIteration(ThreadPool* pool) { Iterate(pool); }

  // The plan now held, in sim time from the planned-from state's time on (with feedback knots for
  // iLQG). Empty (no knots) before the first iteration.
  virtual void GetPlan(plan::Plan* out) const = 0;

  virtual const IterationStats& stats() const = 0;

  // Forgets the warm start (a new episode).
  virtual void Reset() = 0;

  // The fraction, in (0, 1], of a full iteration's optional work the next iterations do, for a
  // realtime planner that must answer sooner (degradation.h): sampling rolls out fewer
  // candidates, iLQG's line search tries fewer step sizes. 1 (the default, and all lockstep
  // ever uses) is the planner as configured, bit for bit.
  virtual void SetEffort(double /*effort*/) {}
};

}  // namespace hbmpc::mpc_server
