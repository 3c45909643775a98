#include "plan/plan_validation.h"

#include <cmath>
#include <cstddef>
#include <initializer_list>
#include <iterator>
#include <sstream>
#include <vector>

namespace hbmpc::plan {
namespace {

std::string Num(double x) {
  std::ostringstream out;
  out.precision(17);
  out << x;
  return out.str();
}

PlanValidation Reject(PlanRejection r, std::string detail) { return {r, std::move(detail)}; }

// Names an element of a flat row-major array the way plan_t indexes it, e.g. "qpos_ref[2][7]" or
// "gains[1][4][30]": dims are the lengths of the inner dimensions.
std::string Element(const char* field, std::size_t flat_index, std::initializer_list<int> dims) {
  std::vector<std::size_t> index(dims.size() + 1);
  std::size_t k = dims.size();
  for (auto d = std::rbegin(dims); d != std::rend(dims); ++d, --k) {
    index[k] = flat_index % *d;
    flat_index /= *d;
  }
  index[0] = flat_index;
  std::ostringstream out;
  out << field;
  for (std::size_t i : index) out << '[' << i << ']';
  return out.str();
}

PlanValidation ValidateSize(const char* field, int value, int model_value, const char* what) {
  if (value == model_value) return {};
  return Reject(PlanRejection::kWrongSize, std::string(field) + " is " + std::to_string(value) +
                                               ", the model has " + std::to_string(model_value) +
                                               " " + what);
}

PlanValidation ValidateLength(const char* field, std::size_t length, std::size_t expected,
                              const std::string& expected_as) {
  if (length == expected) return {};
  return Reject(PlanRejection::kWrongSize, std::string(field) + " has " + std::to_string(length) +
                                               " entries, expected " + expected_as + " = " +
                                               std::to_string(expected));
}

PlanValidation ValidateFinite(const char* field, const std::vector<double>& values,
                              std::initializer_list<int> dims) {
  for (std::size_t k = 0; k < values.size(); ++k) {
    if (!std::isfinite(values[k])) {
      return Reject(PlanRejection::kNonFinite,
                    Element(field, k, dims) + " is " + Num(values[k]) + ", expected finite");
    }
  }
  return {};
}

}  // namespace

const char* RejectionName(PlanRejection r) {
  switch (r) {
    case PlanRejection::kNone:
      return "none";
    case PlanRejection::kWrongModel:
      return "wrong_model";
    case PlanRejection::kWrongSize:
      return "wrong_size";
    case PlanRejection::kNoKnots:
      return "no_knots";
    case PlanRejection::kBadTimes:
      return "bad_times";
    case PlanRejection::kNonFinite:
      return "non_finite";
    case PlanRejection::kBadInterpolation:
      return "bad_interpolation";
    case PlanRejection::kBadQuaternion:
      return "bad_quaternion";
  }
  return "unknown";
}

PlanValidation ValidatePlan(const Plan& plan, const mjModel* m) {
  const int n = plan.NumKnots();
  const int f = plan.num_feedback_knots;
  if (n < 1) return Reject(PlanRejection::kNoKnots, "num_knots is 0, expected at least 1");
  if (f < 0 || f > n) {
    return Reject(PlanRejection::kNoKnots, "num_feedback_knots is " + std::to_string(f) +
                                               ", expected 0.." + std::to_string(n) +
                                               " (num_knots)");
  }

  const int interp = static_cast<int>(plan.interpolation);
  if (interp < static_cast<int>(Interpolation::kZero) ||
      interp > static_cast<int>(Interpolation::kCubic)) {
    return Reject(PlanRejection::kBadInterpolation, "interpolation is " + std::to_string(interp) +
                                                        ", expected 0 (zero), 1 (linear) or 2 "
                                                        "(cubic)");
  }

  if (PlanValidation c = ValidateSize("nu", plan.nu, m->nu, "actuators"); !c.ok()) return c;
  // Without feedback the state sizes are unused: 0 is accepted as well as the model's.
  const bool need_state = f > 0;
  if (need_state || plan.nq != 0) {
    if (PlanValidation c = ValidateSize("nq", plan.nq, m->nq, "qpos entries"); !c.ok()) return c;
  }
  if (need_state || plan.nv != 0) {
    if (PlanValidation c = ValidateSize("nv", plan.nv, m->nv, "dofs"); !c.ok()) return c;
  }
  if (need_state || plan.na != 0) {
    if (PlanValidation c = ValidateSize("na", plan.na, m->na, "activations"); !c.ok()) return c;
  }

  const std::size_t nk = n, nf = f;
  const std::size_t nu = plan.nu, nq = plan.nq, nv = plan.nv, na = plan.na, ndx = plan.Ndx();
  const PlanValidation lengths[] = {
      ValidateLength("actions", plan.actions.size(), nk * nu, "num_knots*nu"),
      ValidateLength("qpos_ref", plan.qpos_ref.size(), nf * nq, "num_feedback_knots*nq"),
      ValidateLength("qvel_ref", plan.qvel_ref.size(), nf * nv, "num_feedback_knots*nv"),
      ValidateLength("act_ref", plan.act_ref.size(), nf * na, "num_feedback_knots*na"),
  };
  for (const PlanValidation& c : lengths) {
    if (!c.ok()) return c;
  }
  // Gains at the first 1..F feedback knots (none without feedback): whole knots only.
  const std::size_t per_gain_knot = nu * ndx;
  const std::size_t gain_knots = per_gain_knot == 0 ? 0 : plan.gains.size() / per_gain_knot;
  if (f == 0 || per_gain_knot == 0) {
    if (PlanValidation c = ValidateLength("gains", plan.gains.size(), 0, "0 without feedback");
        !c.ok()) {
      return c;
    }
  } else if (plan.gains.size() % per_gain_knot != 0 || gain_knots < 1 || gain_knots > nf) {
    return Reject(PlanRejection::kWrongSize,
                  "gains has " + std::to_string(plan.gains.size()) +
                      " entries, expected num_gain_knots*nu*ndx with num_gain_knots in 1.." +
                      std::to_string(f) +
                      " (num_feedback_knots), nu*ndx = " + std::to_string(per_gain_knot));
  }

  for (int k = 0; k < n; ++k) {
    if (!std::isfinite(plan.times[k])) {
      return Reject(PlanRejection::kBadTimes, "knot_times[" + std::to_string(k) + "] is " +
                                                  Num(plan.times[k]) + ", expected finite");
    }
    if (k > 0 && !(plan.times[k] > plan.times[k - 1])) {
      return Reject(PlanRejection::kBadTimes,
                    "knot_times[" + std::to_string(k) + "] is " + Num(plan.times[k]) +
                        ", expected more than knot_times[" + std::to_string(k - 1) +
                        "] = " + Num(plan.times[k - 1]));
    }
  }

  const PlanValidation finite[] = {
      ValidateFinite("actions", plan.actions, {plan.nu}),
      ValidateFinite("qpos_ref", plan.qpos_ref, {plan.nq}),
      ValidateFinite("qvel_ref", plan.qvel_ref, {plan.nv}),
      ValidateFinite("act_ref", plan.act_ref, {plan.na}),
      ValidateFinite("gains", plan.gains, {plan.nu, plan.Ndx()}),
  };
  for (const PlanValidation& c : finite) {
    if (!c.ok()) return c;
  }

  for (int k = 0; k < f; ++k) {
    for (int j = 0; j < m->njnt; ++j) {
      const int type = m->jnt_type[j];
      if (type != mjJNT_FREE && type != mjJNT_BALL) continue;
      const int adr = m->jnt_qposadr[j] + (type == mjJNT_FREE ? 3 : 0);
      const double* q = plan.QposRef(k) + adr;
      const double norm = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
      if (std::abs(norm - 1) > kQuaternionNormTolerance) {
        const char* name = mj_id2name(m, mjOBJ_JOINT, j);
        return Reject(PlanRejection::kBadQuaternion,
                      "qpos_ref[" + std::to_string(k) + "][" + std::to_string(adr) + ".." +
                          std::to_string(adr + 3) + "] (quaternion of joint '" +
                          (name ? name : std::to_string(j)) + "') has norm " + Num(norm) +
                          ", expected 1");
      }
    }
  }
  return {};
}

}  // namespace hbmpc::plan
