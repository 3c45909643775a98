#pragma once
// The validation a plan must pass before it is evaluated against a model, whether it arrived on the
// bus (FromMessage runs it) or was built in-process (planners may run it in debug paths and tests).

#include <mujoco/mujoco.h>

#include <string>

#include "plan/plan.h"

namespace hbmpc::plan {

// Why a plan was rejected. Names are stable: they become counter names ("plan_rejected_" + name)
// in heartbeats.
enum class PlanRejection {
  kNone,
  kWrongModel,        // model_fingerprint differs from the receiver's model
  kWrongSize,         // nu, nq, nv, na, ndx or array lengths disagree with the model or the counts
  kNoKnots,           // num_knots < 1, or num_feedback_knots outside [0, num_knots]
  kBadTimes,          // knot times not finite or not strictly increasing
  kNonFinite,         // a non-finite action, reference or gain
  kBadInterpolation,  // interpolation not one of the INTERP_* constants
  kBadQuaternion,     // a free/ball joint's reference quaternion is far from unit norm (e.g. zero)
};
// "none", "wrong_model", "wrong_size", "no_knots", "bad_times", "non_finite", "bad_interpolation",
// "bad_quaternion".
const char* RejectionName(PlanRejection r);

// The outcome of validating a plan (ValidatePlan, FromMessage): ok, or the first rejection found.
struct PlanValidation {
  PlanRejection rejection = PlanRejection::kNone;
  std::string detail;  // human-readable: which field, what was expected
  bool ok() const { return rejection == PlanRejection::kNone; }
};

// Reference quaternions whose norm differs from 1 by more than this are rejected; smaller errors
// are renormalised away by the evaluator.
inline constexpr double kQuaternionNormTolerance = 1e-2;

// Validates in this order, reporting the first failure: knot counts, interpolation, sizes against
// the model, array lengths against the counts, times, finiteness, reference quaternions.
PlanValidation ValidatePlan(const Plan& plan, const mjModel* m);

}  // namespace hbmpc::plan
