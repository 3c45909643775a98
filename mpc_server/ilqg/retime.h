#pragma once
// iLQG's warm start: the plan held for the previous state, re-timed onto the knot times of the new
// state's horizon. Actions, reference states and gains are linear in time between the old knots
// (free and ball joint quaternions: normalised linear interpolation on the shorter arc, as the plan
// evaluator does); before the first old knot and past the last one the nearest knot is held, which
// extends the plan by holding its last action.

#include <mujoco/mujoco.h>

#include "plan/plan.h"

namespace hbmpc::mpc_server::ilqg {

// `in` must carry feedback at every knot (num_feedback_knots == NumKnots(), with the model's nq,
// nv, na), as iLQG's plans do. `out` gets the same layout at `num_times` knots `times`; its
// storage is reused, so re-timing between equal sizes allocates nothing. `in` and `out` must be
// different objects.
void RetimePlan(const mjModel* m, const plan::Plan& in, const double* times, int num_times,
                plan::Plan* out);

}  // namespace hbmpc::mpc_server::ilqg
