#pragma once
// A small system for the rollout and sampling tests: a unit point mass sliding in the plane (slide
// joints x, y with damping 1), pushed by two motors limited to [-1, 1], with sensors for its
// position (framepos, 3) and joint velocities (2). Its cost pulls it to a goal at rest.

#include <mujoco/mujoco.h>

#include "costs/cost.h"
#include "tests/plan/test_models.h"

namespace hbmpc::testing {

// nq = nv = nu = 2, na = 0, nsensordata = 5, timestep 0.01.
plan::testing::ModelPtr PointMassModel();

// Terms (all quadratic): "position" (2) = framepos_xy − goal, weight 1; "velocity" (2) = qvel,
// weight 0.1; "control" (2) = ctrl, weight 0.01. Stage cost
//   ½‖p − g‖² + 0.05‖v‖² + 0.005‖u‖².
class PointMassCost : public costs::Cost {
 public:
  PointMassCost(double goal_x, double goal_y);
  void Residual(const mjModel* m, const costs::ResidualInputs& in, double* residual) const override;

 private:
  double goal_[2];
};

}  // namespace hbmpc::testing
