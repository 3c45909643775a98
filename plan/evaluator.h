#pragma once
// Evaluates a plan into controls at a time and state, without allocating after construction.
// The semantics (interpolation, feedback window, clamping) are documented in plan/plan.h.

#include <mujoco/mujoco.h>

#include <vector>

#include "plan/plan.h"

namespace hbmpc::plan {

// Not thread-safe (it keeps scratch and a search hint): use one evaluator per thread.
class PlanEvaluator {
 public:
  // Sizes its scratch for the model; plans evaluated must fit it (see ValidatePlan). The model must
  // outlive the evaluator.
  explicit PlanEvaluator(const mjModel* m);

  // Writes nu controls for sim time t and the state in (qpos, qvel, act):
  //   ctrl = interpolate(actions, t) [+ K(t)·(x ⊖ x_ref(t)) inside the feedback knots], clamped
  //   to the model's ctrlrange for ctrl-limited actuators.
  // Before the first knot the first knot's values are used. Returns false (and leaves ctrl
  // untouched) when t is past the last knot (or NaN): the plan has run out and the caller falls
  // back. Also returns false, as a safety net, for a plan whose sizes do not fit the model; other
  // defects (non-increasing times, non-finite numbers) are ValidatePlan's job, not checked here.
  // The state pointers are read only when feedback applies at t; act may be null when na == 0.
  bool Evaluate(const Plan& plan, double t, const double* qpos, const double* qvel,
                const double* act, double* ctrl);

 private:
  // Knot i and fraction s in [0, 1) of [t_i, t_{i+1}) for t; i == N-1 (s == 0) only at the last
  // knot time. Returns false past the last knot.
  bool Locate(const Plan& plan, double t, int* i, double* s);
  void InterpolateActions(const Plan& plan, int i, double s, double* ctrl) const;
  void AddFeedback(const Plan& plan, int i, double s, const double* qpos, const double* qvel,
                   const double* act, double* ctrl);

  const mjModel* model_;
  std::vector<int> quat_adr_;     // qpos addresses of free/ball joint quaternions
  std::vector<double> qpos_ref_;  // interpolated reference, nq
  std::vector<double> dx_;        // state deviation, ndx
  int hint_ = 0;                  // interval of the last call; verified before use
};

}  // namespace hbmpc::plan
