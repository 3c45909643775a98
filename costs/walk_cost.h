#pragma once
// h1-walk (58 residual entries): walk at a goal speed in a goal direction, upright and balanced.

#include "costs/h1_task_cost.h"

namespace hbmpc::costs {

// Terms (mpc-port.md, Walk): hb 1, height 1, pelvis_feet 1, balance 2, upright 8, posture 19,
// face_forward 2, walk 1, move_feet 2, control 19, friction 2 (this project's: off unless
// weight.friction is set; "goal.friction_ratio", 0.4, is the floor friction the feet plan within).
// Goals: "goal.torso_height" (1.25 m), "goal.speed" (1 m/s, > 0; also the hb reward's v*),
// "goal.direction" (0°, degrees counter-clockwise from world x; the hb reward then reads the speed
// along it, as the extended protocol's reward does), "goal.speed_offset" (0 m/s, in [−1, 1]): added
// to goal.speed in the walk term only. HumanoidBench's move factor saturates at v*, so a planner
// aiming exactly at v* settles just below it; an offset keeps aiming above whatever speed a
// schedule commands. Announced goals (AnnounceGoals) set goal.speed and goal.direction: a reset's
// at once, any other from the first planned state later than its goal_time on (BeginPlanning), so
// that in lockstep the plan for the state at which the task manager changed the goal is made, as
// the sim already awaits it, for the old one and every later plan for the new one — whenever the
// command arrives.
class WalkCost : public H1TaskCost {
 public:
  WalkCost(const mjModel* m, CostVariant variant);

  void Residual(const mjModel* m, const ResidualInputs& in, double* residual) const override;
  void AnnounceGoals(const GoalAnnouncement& goals) override;
  void BeginPlanning(const PlanningState& state) override;

 protected:
  void ValidateGoal(const std::string& name, double value) const override;

 private:
  int torso_height_;
  int speed_;
  int direction_;
  int speed_offset_;
  int friction_ratio_;
  // The announced goal not yet in force.
  bool has_scheduled_ = false;
  GoalAnnouncement scheduled_;
  void ApplyScheduled();
};

}  // namespace hbmpc::costs
