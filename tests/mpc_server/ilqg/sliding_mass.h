#pragma once
// The iLQG tests' small system: a 1 kg mass sliding in the plane (slide joints x, y, damping 0.5)
// pushed by two motors with a configurable symmetric control limit, with sensors for its position
// (framepos, 3) and velocity (framelinvel, 3). No contacts: smooth everywhere.

#include <mujoco/mujoco.h>

#include "costs/cost.h"
#include "tests/plan/test_models.h"

namespace hbmpc::mpc_server::ilqg::testing {

// nq = nv = nu = 2, na = 0, nsensordata = 6, timestep 0.005. with_wall: a wall whose face is at
// x = 0.4 and a mass that collides with it (radius 0.05: contact from x = 0.35 on).
plan::testing::ModelPtr SlidingMassModel(double control_limit, bool with_wall = false);

// Terms: "position" (2) = position_xy − goal, smooth_abs p 0.1, weight 1 (non-quadratic, so the
// Gauss–Newton Hessian is not the exact one); "velocity" (2) = sensed velocity_xy, quadratic,
// weight 0.1; "control" (2) = ctrl, quadratic, weight 0.01.
class SlidingMassCost : public costs::Cost {
 public:
  SlidingMassCost(double goal_x, double goal_y);
  void Residual(const mjModel* m, const costs::ResidualInputs& in, double* residual) const override;

 private:
  double goal_[2];
};

}  // namespace hbmpc::mpc_server::ilqg::testing
