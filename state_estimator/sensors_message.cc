#include "state_estimator/sensors_message.h"

namespace hbmpc::state_estimator {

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
