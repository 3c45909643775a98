#include "state/sensors_check.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace hbmpc::state {
namespace {

SensorsCheck Reject(SensorsRejection r, std::string detail) { return {r, std::move(detail)}; }

// A count field and its array must agree with each other and with the model.
bool SizeMismatch(const char* field, int count, size_t array_size, size_t expected,
                  std::string* why) {
  if (count >= 0 && static_cast<size_t>(count) == expected && array_size == expected) return false;
  *why = std::string(field) + " is " + std::to_string(count) + " with " +
         std::to_string(array_size) + " entries; the model has " + std::to_string(expected);
  return true;
}

bool AllFinite(const double* v, size_t n) {
  return std::all_of(v, v + n, [](double x) { return std::isfinite(x); });
}

bool AllFinite(const std::vector<double>& v) { return AllFinite(v.data(), v.size()); }

}  // namespace

const char* RejectionName(SensorsRejection r) {
  switch (r) {
    case SensorsRejection::kNone:
      return "none";
    case SensorsRejection::kWrongModel:
      return "wrong_model";
    case SensorsRejection::kWrongSize:
      return "wrong_size";
    case SensorsRejection::kNonFinite:
      return "non_finite";
    case SensorsRejection::kBadValue:
      return "bad_value";
  }
  return "unknown";
}

SensorsCheck CheckSensors(const hbmpc_msgs::robot_sensors_t& msg, const mjModel* m,
                          const sensors::SensorLayout& layout, int64_t fingerprint) {
  if (msg.model_fingerprint != fingerprint) {
    return Reject(SensorsRejection::kWrongModel,
                  "model_fingerprint " + std::to_string(msg.model_fingerprint) +
                      " is not this model's " + std::to_string(fingerprint));
  }
  std::string why;
  const auto nu = static_cast<size_t>(m->nu);
  if (SizeMismatch("num_joints", msg.num_joints, msg.joint_pos.size(), nu, &why) ||
      SizeMismatch("num_joints", msg.num_joints, msg.joint_vel.size(), nu, &why) ||
      SizeMismatch("nu", msg.nu, msg.ctrl.size(), nu, &why) ||
      SizeMismatch("num_object_qpos", msg.num_object_qpos, msg.object_qpos.size(),
                   layout.object_qpos.size(), &why) ||
      SizeMismatch("num_object_qvel", msg.num_object_qvel, msg.object_qvel.size(),
                   layout.object_dof.size(), &why) ||
      SizeMismatch("nmocap", msg.nmocap, msg.mocap_pos.size(), static_cast<size_t>(m->nmocap),
                   &why) ||
      SizeMismatch("nmocap", msg.nmocap, msg.mocap_quat.size(), static_cast<size_t>(m->nmocap),
                   &why)) {
    return Reject(SensorsRejection::kWrongSize, why);
  }
  for (int i = 0; i < msg.nmocap; ++i) {
    if (msg.mocap_pos[static_cast<size_t>(i)].size() != 3 ||
        msg.mocap_quat[static_cast<size_t>(i)].size() != 4) {
      return Reject(SensorsRejection::kWrongSize, "mocap rows must have 3 and 4 entries");
    }
  }
  if (msg.physics_step < 0) {
    return Reject(SensorsRejection::kBadValue, "physics_step must be >= 0");
  }
  const std::pair<const char*, const std::vector<double>*> arrays[] = {
      {"joint_pos", &msg.joint_pos},
      {"joint_vel", &msg.joint_vel},
      {"ctrl", &msg.ctrl},
      {"object_qpos", &msg.object_qpos},
      {"object_qvel", &msg.object_qvel}};
  for (const auto& [name, values] : arrays) {
    if (!AllFinite(*values)) {
      return Reject(SensorsRejection::kNonFinite, std::string(name) + " has a non-finite entry");
    }
  }
  if (!AllFinite(msg.gyro, 3) || !AllFinite(msg.accelerometer, 3)) {
    return Reject(SensorsRejection::kNonFinite, "gyro/accelerometer has a non-finite entry");
  }
  for (int i = 0; i < msg.nmocap; ++i) {
    if (!AllFinite(msg.mocap_pos[static_cast<size_t>(i)]) ||
        !AllFinite(msg.mocap_quat[static_cast<size_t>(i)])) {
      return Reject(SensorsRejection::kNonFinite, "mocap_pos/mocap_quat has a non-finite entry");
    }
  }
  if (msg.has_orientation) {
    if (!AllFinite(msg.orientation, 4)) {
      return Reject(SensorsRejection::kNonFinite, "orientation has a non-finite entry");
    }
    const double norm = std::sqrt(
        msg.orientation[0] * msg.orientation[0] + msg.orientation[1] * msg.orientation[1] +
        msg.orientation[2] * msg.orientation[2] + msg.orientation[3] * msg.orientation[3]);
    if (std::abs(norm - 1) > 1e-6) {
      return Reject(SensorsRejection::kBadValue,
                    "orientation is not a unit quaternion (norm " + std::to_string(norm) + ")");
    }
  }
  using T = hbmpc_msgs::robot_sensors_t;
  if (msg.noise != T::NOISE_OFF && msg.noise != T::NOISE_MODEL && msg.noise != T::NOISE_HARDWARE) {
    return Reject(SensorsRejection::kBadValue,
                  "noise " + std::to_string(msg.noise) +
                      " is not NOISE_OFF (0), NOISE_MODEL (1) or NOISE_HARDWARE (2)");
  }
  return {};
}

}  // namespace hbmpc::state
