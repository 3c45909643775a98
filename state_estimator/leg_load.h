#pragma once
// How much of the robot each foot carries, from the servo torques: the H1's actuators are position
// servos (force = kp (ctrl - q) - kd qdot, clamped to the force range), so the torques are known
// from ctrl and the encoders without a torque sensor. Quasi-static, per leg: the joint torques
// that gravity does not explain are a force at the foot, J^T F = g(q) - tau (J: the foot site's
// Jacobian over the leg's joints, world frame, with the estimated base orientation). The vertical
// component says whether the foot stands: a swing leg that skims the floor carries next to nothing.

#include <mujoco/mujoco.h>

#include <Eigen/Core>
#include <array>
#include <vector>

#include "model/model.h"
#include "state_estimator/robot_layout.h"

namespace hbmpc::state_estimator {

class LegLoad {
 public:
  // Throws std::runtime_error if an actuator is not a fixed-gain, affine-bias servo (its force
  // would not follow from ctrl and the encoders).
  LegLoad(const mjModel* m, const RobotLayout& layout);

  // Ground force on each foot (world frame, N), from the encoders (actuator order), the controls
  // and the base orientation (pelvis in world, row-major as MuJoCo's xmat or a rotation matrix).
  std::array<Eigen::Vector3d, 2> Forces(const std::vector<double>& joint_pos,
                                        const std::vector<double>& joint_vel,
                                        const std::vector<double>& ctrl,
                                        const Eigen::Matrix3d& base_rotation);
  // The robot's weight (N): the scale for a foot's load.
  double weight() const { return weight_; }

 private:
  const mjModel* m_;
  RobotLayout layout_;
  model::DataPtr d_;
  std::array<std::vector<int>, 2> leg_encoders_;  // encoder indices on each foot's chain
  std::vector<double> jacp_, bias_;
  double weight_ = 0;
};

}  // namespace hbmpc::state_estimator
