#pragma once
// h1-stand (73 residual entries): hold the head 1.65 m above the feet, still and balanced.

#include "costs/h1_task_cost.h"

namespace hbmpc::costs {

// Terms (mpc-port.md, Stand): hb 1, height 1, com_velocity 2, joint_velocity 19, balance 2,
// upright 8, posture 19, move_feet 2, control 19. Goal: "goal.head_height" (1.65 m).
class StandCost : public H1TaskCost {
 public:
  StandCost(const mjModel* m, CostVariant variant);

  void Residual(const mjModel* m, const ResidualInputs& in, double* residual) const override;

 private:
  int head_height_;
};

}  // namespace hbmpc::costs
