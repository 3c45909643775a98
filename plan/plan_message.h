#pragma once
// Conversion between Plan and the wire type plan_t, with all the validation a received plan must
// pass.

#include <mujoco/mujoco.h>

#include <cstdint>
#include <string>

#include "hbmpc_msgs/plan_t.hpp"
#include "plan/plan.h"
#include "plan/plan_validation.h"

namespace hbmpc::plan {

// Validates msg against the model and its fingerprint and, only if valid, fills *out (which is left
// untouched otherwise). Validates, first failure wins: fingerprint; num_knots ≥ 1 and
// num_feedback_knots in [0, num_knots]; interpolation; ndx == 2·nv + na; every array's length
// (outer and inner) against the counts; then ValidatePlan (sizes against the model, times,
// finiteness, quaternions). Without feedback knots nq, nv and na may each be 0 or the model's.
PlanValidation FromMessage(const hbmpc_msgs::plan_t& msg, const mjModel* m, int64_t fingerprint,
                           Plan* out);

// Fills the plan part of msg (interpolation, knots, actions, feedback; gains rounded to float, so
// a gain beyond float range arrives as Inf and is rejected). The plan's array lengths must match
// its counts (ValidatePlan validates that).
// Header fields (utime, seq, answers_state_seq, fingerprint, episode_id, planner) are the caller's.
void ToMessage(const Plan& plan, hbmpc_msgs::plan_t* msg);

}  // namespace hbmpc::plan
