#pragma once
// Realtime planning bridges its own latency. While the planner iterates on a state the robot keeps
// moving under the plan it already has, so a plan computed from the received state starts that
// latency in the past and its first knots are never applied. The compensator measures the delay
// (sim time from the planned-from state to the freshest state when the plan went out), rolls the
// received state forward by it under the plan last published — what the sim applies meanwhile —
// on the sim's own model, and the planner plans from that prediction. The plan still answers the
// received state (answers_state_seq): the sim's latency and staleness figures stay honest.
//
// A lockstep sim waits for the plan, so there is no delay to bridge — unless it holds plans back
// by a fixed number of steps (sim_server --plan-delay-steps), which the compensator is then told.

#include <mujoco/mujoco.h>

#include <cmath>
#include <utility>

#include "model/model.h"
#include "mpc_server/planner.h"
#include "plan/evaluator.h"
#include "plan/plan.h"

namespace hbmpc::mpc_server {

struct LatencyCompensatorSettings {
  double smoothing = 0.3;     // weight of each new delay in the running estimate
  double max_delay_s = 0.1;   // never predict further than this (sim s): a stall is not latency
  int fixed_delay_steps = 0;  // > 0: the delay is known (physics steps) and not measured
};

class LatencyCompensator {
 public:
  // `model` is the scene as the sim runs it (its physics timestep); it must outlive this.
  explicit LatencyCompensator(const mjModel* model, LatencyCompensatorSettings settings = {});

  // A new episode: forgets the delay estimate and the plan.
  void Reset();

  // A plan went out for a state at `planned_time`; `freshest_time` is the newest state received
  // once it was published (sim s). Non-positive or implausible delays are ignored.
  void ObserveDelay(double planned_time, double freshest_time);

  // The plan just published, in sim time (what the sim will apply until the next one), and the sim
  // time of the state it answers. A realtime sim adopts a plan on arrival, about where the next
  // prediction starts, so it counts as applied at once; with a fixed delay the sim starts it that
  // delay after the answered state, and until then the prediction runs the plan before it (exact
  // while the delay is under two planning periods). Copied into the plans held, whose buffers are
  // reused.
  void SetAppliedPlan(const plan::Plan& plan, double answered_state_time);

  // Whole physics steps the next prediction will cover.
  int PredictedSteps() const;
  double delay_estimate() const { return delay_s_; }

  // Rolls `state` forward by PredictedSteps() under the applied plan, in place (time included),
  // stopping early where the plan runs out (the sim would fall back there). Leaves it unchanged
  // without a plan, with no delay measured yet, or when the prediction is not finite. Returns the
  // steps taken.
  int Predict(PlannerState* state);

 private:
  const mjModel* model_;
  LatencyCompensatorSettings settings_;
  model::DataPtr data_;
  plan::PlanEvaluator evaluator_;
  plan::Plan applied_;
  plan::Plan previous_;               // the one before applied_, until applied_'s takeover time
  double takeover_time_ = -INFINITY;  // sim time the sim starts applying applied_
  double delay_s_ = 0;
  bool measured_ = false;
};

}  // namespace hbmpc::mpc_server
