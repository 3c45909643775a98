#include "state_estimator/sensors_message.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace hbmpc::state_estimator {
namespace {

SensorsCheck Reject(SensorsRejection r, std::string detail) { return {r, std::move(detail)}; }

bool SizeMismatch(const char* field, int count, size_t array_size, int expected, std::string* why) {
  if (count == expected && array_size == static_cast<size_t>(expected)) return false;
  *why = std::string(field) + " is " + std::to_string(count) + " with " +
         std::to_string(array_size) + " entries; the model has " + std::to_string(expected);
  return true;
}

template <class Array>
bool AllFinite(const Array& v) {
  return std::all_of(std::begin(v), std::end(v), [](double x) { return std::isfinite(x); });
}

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
    case SensorsRejection::kBadOrientation:
      return "bad_orientation";
  }
  return "unknown";
}

SensorsCheck CheckSensors(const hbmpc_msgs::robot_sensors_t& msg, const mjModel* m,
                          const RobotLayout& layout, int64_t fingerprint) {
  if (msg.model_fingerprint != fingerprint) {
    return Reject(SensorsRejection::kWrongModel,
                  "model_fingerprint " + std::to_string(msg.model_fingerprint) +
                      " is not this model's " + std::to_string(fingerprint));
  }
  std::string why;
  const int joints = static_cast<int>(layout.joint_qpos.size());
  if (SizeMismatch("num_joints (joint_pos)", msg.num_joints, msg.joint_pos.size(), joints, &why) ||
      SizeMismatch("num_joints (joint_vel)", msg.num_joints, msg.joint_vel.size(), joints, &why) ||
      SizeMismatch("nu", msg.nu, msg.ctrl.size(), m->nu, &why) ||
      SizeMismatch("num_object_qpos", msg.num_object_qpos, msg.object_qpos.size(),
                   layout.num_object_qpos, &why) ||
      SizeMismatch("num_object_qvel", msg.num_object_qvel, msg.object_qvel.size(),
                   layout.num_object_dof, &why) ||
      SizeMismatch("nmocap", msg.nmocap, msg.mocap_pos.size(), m->nmocap, &why) ||
      SizeMismatch("nmocap (mocap_quat)", msg.nmocap, msg.mocap_quat.size(), m->nmocap, &why)) {
    return Reject(SensorsRejection::kWrongSize, why);
  }
  if (msg.physics_step < 0 || msg.utime < 0) {
    return Reject(SensorsRejection::kNonFinite, "utime and physics_step must be >= 0");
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
  if (!AllFinite(msg.gyro) || !AllFinite(msg.accelerometer)) {
    return Reject(SensorsRejection::kNonFinite, "gyro/accelerometer has a non-finite entry");
  }
  for (int i = 0; i < msg.nmocap; ++i) {
    if (msg.mocap_pos[i].size() != 3 || msg.mocap_quat[i].size() != 4) {
      return Reject(SensorsRejection::kWrongSize, "mocap rows must have 3 and 4 entries");
    }
    if (!AllFinite(msg.mocap_pos[i]) || !AllFinite(msg.mocap_quat[i])) {
      return Reject(SensorsRejection::kNonFinite, "mocap_pos/mocap_quat has a non-finite entry");
    }
  }
  if (msg.has_orientation) {
    if (!AllFinite(msg.orientation)) {
      return Reject(SensorsRejection::kNonFinite, "orientation has a non-finite entry");
    }
    double norm2 = 0;
    for (double x : msg.orientation) norm2 += x * x;
    // A filter's quaternion is unit to its arithmetic; 1e-3 leaves room for float32 on-board.
    if (std::abs(std::sqrt(norm2) - 1) > 1e-3) {
      return Reject(
          SensorsRejection::kBadOrientation,
          "orientation must be a unit quaternion (norm " + std::to_string(std::sqrt(norm2)) + ")");
    }
  }
  return {};
}

void ToReading(const hbmpc_msgs::robot_sensors_t& msg, SensorReading* r) {
  r->joint_pos.assign(msg.joint_pos.begin(), msg.joint_pos.end());
  r->joint_vel.assign(msg.joint_vel.begin(), msg.joint_vel.end());
  r->gyro = Eigen::Vector3d(msg.gyro[0], msg.gyro[1], msg.gyro[2]);
  r->accel = Eigen::Vector3d(msg.accelerometer[0], msg.accelerometer[1], msg.accelerometer[2]);
  r->has_orientation = msg.has_orientation;
  r->orientation = Eigen::Quaterniond(msg.orientation[0], msg.orientation[1], msg.orientation[2],
                                      msg.orientation[3]);
  r->object_qpos.assign(msg.object_qpos.begin(), msg.object_qpos.end());
  r->object_qvel.assign(msg.object_qvel.begin(), msg.object_qvel.end());
  r->ctrl.assign(msg.ctrl.begin(), msg.ctrl.end());
}

}  // namespace hbmpc::state_estimator
