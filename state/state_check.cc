#include "state/state_check.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace hbmpc::state {
namespace {

StateCheck Reject(StateRejection r, std::string detail) { return {r, std::move(detail)}; }

// A count field and its array must agree with each other and with the model.
bool SizeMismatch(const char* field, int count, size_t array_size, int expected, std::string* why) {
  if (count == expected && array_size == static_cast<size_t>(expected)) return false;
  *why = std::string(field) + " is " + std::to_string(count) + " with " +
         std::to_string(array_size) + " entries; the model has " + std::to_string(expected);
  return true;
}

bool AllFinite(const std::vector<double>& v) {
  return std::all_of(v.begin(), v.end(), [](double x) { return std::isfinite(x); });
}

}  // namespace

const char* RejectionName(StateRejection r) {
  switch (r) {
    case StateRejection::kNone:
      return "none";
    case StateRejection::kWrongModel:
      return "wrong_model";
    case StateRejection::kWrongSize:
      return "wrong_size";
    case StateRejection::kNonFinite:
      return "non_finite";
    case StateRejection::kBadValue:
      return "bad_value";
  }
  return "unknown";
}

StateCheck CheckState(const hbmpc_msgs::robot_state_t& msg, const mjModel* m, int64_t fingerprint) {
  if (msg.model_fingerprint != fingerprint) {
    return Reject(StateRejection::kWrongModel,
                  "model_fingerprint " + std::to_string(msg.model_fingerprint) +
                      " is not this model's " + std::to_string(fingerprint));
  }
  std::string why;
  if (SizeMismatch("nq", msg.nq, msg.qpos.size(), m->nq, &why) ||
      SizeMismatch("nv", msg.nv, msg.qvel.size(), m->nv, &why) ||
      SizeMismatch("na", msg.na, msg.act.size(), m->na, &why) ||
      SizeMismatch("nu", msg.nu, msg.ctrl.size(), m->nu, &why) ||
      SizeMismatch("nmocap", msg.nmocap, msg.mocap_pos.size(), m->nmocap, &why) ||
      SizeMismatch("nsensordata", msg.nsensordata, msg.sensordata.size(), m->nsensordata, &why)) {
    return Reject(StateRejection::kWrongSize, why);
  }
  if (!std::isfinite(msg.time) || msg.physics_step < 0) {
    return Reject(StateRejection::kNonFinite, "time must be finite and physics_step >= 0");
  }
  const std::pair<const char*, const std::vector<double>*> arrays[] = {
      {"qpos", &msg.qpos},
      {"qvel", &msg.qvel},
      {"act", &msg.act},
      {"ctrl", &msg.ctrl},
      {"sensordata", &msg.sensordata}};
  for (const auto& [name, values] : arrays) {
    if (!AllFinite(*values))
      return Reject(StateRejection::kNonFinite, std::string(name) + " has a non-finite entry");
  }
  if (msg.source != hbmpc_msgs::robot_state_t::SOURCE_SIM_TRUTH &&
      msg.source != hbmpc_msgs::robot_state_t::SOURCE_ESTIMATE) {
    return Reject(StateRejection::kBadValue,
                  "source " + std::to_string(msg.source) +
                      " is neither SOURCE_SIM_TRUTH (0) nor SOURCE_ESTIMATE (1)");
  }
  const std::pair<const char*, const double*> stds[] = {
      {"base_position_std", msg.base_position_std},
      {"base_orientation_std", msg.base_orientation_std},
      {"base_linear_velocity_std", msg.base_linear_velocity_std}};
  for (const auto& [name, values] : stds) {
    for (int i = 0; i < 3; ++i) {
      if (!std::isfinite(values[i]))
        return Reject(StateRejection::kNonFinite, std::string(name) + " has a non-finite entry");
      if (values[i] < 0)
        return Reject(StateRejection::kBadValue, std::string(name) + " has a negative entry");
    }
  }
  for (int i = 0; i < msg.nmocap; ++i) {
    if (msg.mocap_pos[i].size() != 3 || msg.mocap_quat[i].size() != 4) {
      return Reject(StateRejection::kWrongSize, "mocap rows must have 3 and 4 entries");
    }
    if (!AllFinite(msg.mocap_pos[i]) || !AllFinite(msg.mocap_quat[i])) {
      return Reject(StateRejection::kNonFinite, "mocap_pos/mocap_quat has a non-finite entry");
    }
  }
  return {};
}

}  // namespace hbmpc::state
