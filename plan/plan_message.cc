#include "plan/plan_message.h"

#include <cstddef>
#include <utility>
#include <vector>

namespace hbmpc::plan {
namespace {

PlanValidation Reject(PlanRejection r, std::string detail) { return {r, std::move(detail)}; }

bool HasLength(std::size_t length, int count) {
  return count >= 0 && length == static_cast<std::size_t>(count);
}

PlanValidation WrongLength(const std::string& field, std::size_t length, const char* count_name,
                           int count) {
  return Reject(PlanRejection::kWrongSize, field + " has " + std::to_string(length) + " entries, " +
                                               count_name + " is " + std::to_string(count));
}

// A rows × cols array on the wire: outer and every inner length must match the counts.
template <typename T>
PlanValidation ValidateMatrix(const char* field, const std::vector<std::vector<T>>& rows,
                              const char* rows_name, int num_rows, const char* cols_name,
                              int num_cols) {
  if (!HasLength(rows.size(), num_rows)) {
    return WrongLength(field, rows.size(), rows_name, num_rows);
  }
  for (std::size_t r = 0; r < rows.size(); ++r) {
    if (!HasLength(rows[r].size(), num_cols)) {
      return WrongLength(std::string(field) + "[" + std::to_string(r) + "]", rows[r].size(),
                         cols_name, num_cols);
    }
  }
  return {};
}

PlanValidation ValidateLengths(const hbmpc_msgs::plan_t& msg) {
  const int n = msg.num_knots, f = msg.num_feedback_knots;
  if (!HasLength(msg.knot_times.size(), n)) {
    return WrongLength("knot_times", msg.knot_times.size(), "num_knots", n);
  }
  const PlanValidation matrices[] = {
      ValidateMatrix("actions", msg.actions, "num_knots", n, "nu", msg.nu),
      ValidateMatrix("qpos_ref", msg.qpos_ref, "num_feedback_knots", f, "nq", msg.nq),
      ValidateMatrix("qvel_ref", msg.qvel_ref, "num_feedback_knots", f, "nv", msg.nv),
      ValidateMatrix("act_ref", msg.act_ref, "num_feedback_knots", f, "na", msg.na),
  };
  for (const PlanValidation& c : matrices) {
    if (!c.ok()) return c;
  }
  if (!HasLength(msg.gains.size(), msg.num_gain_knots)) {
    return WrongLength("gains", msg.gains.size(), "num_gain_knots", msg.num_gain_knots);
  }
  for (std::size_t k = 0; k < msg.gains.size(); ++k) {
    const std::string field = "gains[" + std::to_string(k) + "]";
    if (PlanValidation c =
            ValidateMatrix(field.c_str(), msg.gains[k], "nu", msg.nu, "ndx", msg.ndx);
        !c.ok()) {
      return c;
    }
  }
  return {};
}

template <typename T>
void AppendRows(const std::vector<std::vector<T>>& rows, std::vector<double>* flat) {
  for (const std::vector<T>& row : rows) flat->insert(flat->end(), row.begin(), row.end());
}

// Into the rows the message already has, so that a message reused for every plan (realtime
// publishes one per iteration) stops allocating once it has held the largest plan.
template <typename T>
void FillRows(const double* flat, int num_rows, int num_cols, std::vector<std::vector<T>>* rows) {
  rows->resize(num_rows);
  for (int r = 0; r < num_rows; ++r) {
    const double* begin = flat + static_cast<std::ptrdiff_t>(r) * num_cols;
    (*rows)[r].assign(begin, begin + num_cols);
  }
}

}  // namespace

PlanValidation FromMessage(const hbmpc_msgs::plan_t& msg, const mjModel* m, int64_t fingerprint,
                           Plan* out) {
  if (msg.model_fingerprint != fingerprint) {
    return Reject(PlanRejection::kWrongModel,
                  "model_fingerprint is " + std::to_string(msg.model_fingerprint) +
                      ", the receiver's model has " + std::to_string(fingerprint));
  }
  if (msg.num_knots < 1) {
    return Reject(PlanRejection::kNoKnots,
                  "num_knots is " + std::to_string(msg.num_knots) + ", expected at least 1");
  }
  if (msg.num_feedback_knots < 0 || msg.num_feedback_knots > msg.num_knots) {
    return Reject(PlanRejection::kNoKnots,
                  "num_feedback_knots is " + std::to_string(msg.num_feedback_knots) +
                      ", expected 0.." + std::to_string(msg.num_knots) + " (num_knots)");
  }
  if (msg.num_gain_knots < 0 || msg.num_gain_knots > msg.num_feedback_knots) {
    return Reject(PlanRejection::kNoKnots,
                  "num_gain_knots is " + std::to_string(msg.num_gain_knots) + ", expected 0.." +
                      std::to_string(msg.num_feedback_knots) + " (num_feedback_knots)");
  }
  if (msg.interpolation != hbmpc_msgs::plan_t::INTERP_ZERO &&
      msg.interpolation != hbmpc_msgs::plan_t::INTERP_LINEAR &&
      msg.interpolation != hbmpc_msgs::plan_t::INTERP_CUBIC) {
    return Reject(PlanRejection::kBadInterpolation,
                  "interpolation is " + std::to_string(msg.interpolation) +
                      ", expected 0 (zero), 1 (linear) or 2 (cubic)");
  }
  // 64-bit: a hostile nv must not overflow.
  const int64_t expected_ndx = 2 * int64_t{msg.nv} + msg.na;
  if (msg.ndx != expected_ndx) {
    return Reject(PlanRejection::kWrongSize,
                  "ndx is " + std::to_string(msg.ndx) +
                      ", expected 2*nv + na = " + std::to_string(expected_ndx));
  }
  if (PlanValidation c = ValidateLengths(msg); !c.ok()) return c;

  Plan plan;
  plan.interpolation = static_cast<Interpolation>(msg.interpolation);
  plan.nu = msg.nu;
  plan.times = msg.knot_times;
  plan.actions.reserve(static_cast<std::size_t>(msg.num_knots) * msg.nu);
  AppendRows(msg.actions, &plan.actions);
  plan.num_feedback_knots = msg.num_feedback_knots;
  plan.nq = msg.nq;
  plan.nv = msg.nv;
  plan.na = msg.na;
  AppendRows(msg.qpos_ref, &plan.qpos_ref);
  AppendRows(msg.qvel_ref, &plan.qvel_ref);
  AppendRows(msg.act_ref, &plan.act_ref);
  plan.gains.reserve(static_cast<std::size_t>(msg.num_gain_knots) * msg.nu * msg.ndx);
  for (const auto& knot_gains : msg.gains) AppendRows(knot_gains, &plan.gains);

  if (PlanValidation c = ValidatePlan(plan, m); !c.ok()) return c;
  *out = std::move(plan);
  return {};
}

void ToMessage(const Plan& plan, hbmpc_msgs::plan_t* msg) {
  const int n = plan.NumKnots(), f = plan.num_feedback_knots, ndx = plan.Ndx();
  msg->interpolation = static_cast<int8_t>(plan.interpolation);
  msg->num_knots = n;
  msg->knot_times = plan.times;
  msg->nu = plan.nu;
  FillRows(plan.actions.data(), n, plan.nu, &msg->actions);
  msg->num_feedback_knots = f;
  msg->nq = plan.nq;
  msg->nv = plan.nv;
  msg->na = plan.na;
  FillRows(plan.qpos_ref.data(), f, plan.nq, &msg->qpos_ref);
  FillRows(plan.qvel_ref.data(), f, plan.nv, &msg->qvel_ref);
  FillRows(plan.act_ref.data(), f, plan.na, &msg->act_ref);
  msg->ndx = ndx;
  const int g = plan.NumGainKnots();
  msg->num_gain_knots = g;
  msg->gains.resize(g);
  for (int k = 0; k < g; ++k) FillRows(plan.Gains(k), plan.nu, ndx, &msg->gains[k]);
}

}  // namespace hbmpc::plan
