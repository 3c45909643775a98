#pragma once
// h1-walk (56 residual entries): walk at a goal speed in a goal direction, upright and balanced.

#include "costs/h1_task_cost.h"

namespace hbmpc::costs {

// Terms (mpc-port.md, Walk): hb 1, height 1, pelvis_feet 1, balance 2, upright 8, posture 19,
// face_forward 2, walk 1, move_feet 2, control 19. Goals: "goal.torso_height" (1.25 m),
// "goal.speed" (1 m/s, > 0; also the hb reward's v*), "goal.direction" (0°, degrees
// counter-clockwise from world x; the hb reward then reads the speed along it, as the extended
// protocol's reward does), "goal.speed_offset" (0 m/s, in [−1, 1]): added to goal.speed in the
// walk term only. HumanoidBench's move factor saturates at v*, so a planner aiming exactly at v*
// settles just below it; an offset keeps aiming above whatever speed a schedule commands.
class WalkCost : public H1TaskCost {
 public:
  WalkCost(const mjModel* m, CostVariant variant);

  void Residual(const mjModel* m, const ResidualInputs& in, double* residual) const override;

 protected:
  void ValidateGoal(const std::string& name, double value) const override;

 private:
  int torso_height_;
  int speed_;
  int direction_;
  int speed_offset_;
};

}  // namespace hbmpc::costs
