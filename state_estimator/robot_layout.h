#pragma once
// Where the robot sits in a MuJoCo model: its floating base, the encoders (one per actuator, on
// the joint it drives), the IMU site, the feet, and the rest of the scene (objects the sensors
// message carries exactly). Built once per model; every index the estimator uses comes from here.

#include <mujoco/mujoco.h>

#include <array>
#include <string>
#include <vector>

namespace hbmpc::state_estimator {

struct RobotNames {
  std::string base_body = "pelvis";  // carries the free joint
  std::string imu_site = "imu";
  std::array<std::string, 2> foot_sites{"left_foot", "right_foot"};
  std::array<std::string, 2> sole_geoms{"left_foot_sole", "right_foot_sole"};  // boxes
};

struct RobotLayout {
  int base_body = -1;
  int base_qpos = -1, base_dof = -1;  // the free joint's addresses
  int imu_site = -1;
  std::array<int, 2> foot_sites{-1, -1};
  std::array<int, 2> sole_geoms{-1, -1};
  // Per encoder (actuator order): the joint's qpos and dof address.
  std::vector<int> joint_qpos, joint_dof;
  // The joints that are not the robot's, in model order: qpos/dof address and size.
  struct Span {
    int adr, size;
  };
  std::vector<Span> object_qpos, object_dof;
  int num_object_qpos = 0, num_object_dof = 0;
};

// Throws std::runtime_error naming what is missing: a name not in the model, a base without a free
// joint, an actuator not on a hinge or slide joint of the robot, a robot joint without an actuator
// (its angle would be unmeasured), a sole geom that is not a box.
RobotLayout MakeRobotLayout(const mjModel* m, const RobotNames& names = {});

}  // namespace hbmpc::state_estimator
