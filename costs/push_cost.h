#pragma once
// h1-push (89 residual entries): push the box on the table to a target while staying upright.

#include "costs/h1_task_cost.h"

namespace hbmpc::costs {

// Terms (mpc-port.md, Push): hb 1, height 1, com_velocity 2, joint_velocity 19, balance 2,
// upright 8, base_position 7, posture 19, move_feet 2, control 19, goal_distance 3,
// left_hand_box 3, right_hand_box 3. Goals: "goal.head_height" (1.65 m) and "goal.hand_offset"
// (m, 0: the table's hand terms; see Residual). The target starts at the
// `home` keyframe's position of the mocap body `target` and follows SetTarget; before each plan
// (BeginPlanning) it is taken from that marker's position in the state planned from, so that a
// lockstep run does not depend on when a command arrived.
class PushCost : public H1TaskCost {
 public:
  PushCost(const mjModel* m, CostVariant variant);

  void Residual(const mjModel* m, const ResidualInputs& in, double* residual) const override;
  // Throws std::invalid_argument for a non-finite entry.
  void SetTarget(const double target[3]) override;
  // The target from the state's mocap body `target`; throws std::invalid_argument for a
  // non-finite entry (as SetTarget). A state without mocap bodies leaves it as it is.
  void BeginPlanning(const PlanningState& state) override;

  const double* target() const { return target_; }

 private:
  static constexpr double kHandOffsetEpsilon2 = 0.02 * 0.02;  // m², see Residual
  int head_height_;
  int hand_offset_;
  int target_mocap_;  // the mocap index of body `target`
  double target_[3];
};

}  // namespace hbmpc::costs
