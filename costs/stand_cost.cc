#include "costs/stand_cost.h"

#include <cassert>

#include "costs/shaping.h"

namespace hbmpc::costs {

StandCost::StandCost(const mjModel* m, CostVariant variant)
    : H1TaskCost(m, rewards::TaskKind::kStand, variant) {
  head_height_ = DeclareGoal("goal.head_height", rewards::kStandHeight);
  DeclareTerms({
      {"hb", 1, {NormType::kSmoothAbs, 0.01}, 0.0},
      {"height", 1, {NormType::kSmoothAbs, 0.1}, 100.0},
      {"com_velocity", 2, {NormType::kQuadratic}, 10.0},
      {"joint_velocity", kH1Joints, {NormType::kQuadratic}, 0.01},
      {"balance", 2, {NormType::kL22, 0.02, 4.0}, 5.0},
      {"upright", 8, {NormType::kL2, 0.01}, 5.0},
      {"posture", kH1Joints, {NormType::kQuadratic}, 0.025},
      {"move_feet", 2, {NormType::kSmoothAbs2, 0.2, 4.0}, 0.625},
      {"control", kH1Joints, {NormType::kCosh, 0.3}, 0.1},
  });
}

void StandCost::Residual(const mjModel* /*m*/, const ResidualInputs& in, double* residual) const {
  const H1Readings s = Read(in.sensordata);
  // "Torso COM" is the torso_link subtree COM (torso and arms), not the whole robot's.
  const double standing = Standing(s.torso_subtreecom[2]);
  double* r = residual;
  r = AppendHb(in, rewards::Goals{}, r);
  *r++ = s.head_pos[2] - MeanFeetHeight(s) - goal(head_height_);
  // The table's "CoM velocity (torso subtree)": torso_subtreelinvel, not the averaged com_vel.
  *r++ = s.torso_subtreelinvel[0];
  *r++ = s.torso_subtreelinvel[1];
  r = AppendJointVelocity(in, r);
  BalanceResidual(s, standing, r);
  r += 2;
  UprightResidual(s, standing, r);
  r += 8;
  r = AppendPosture(in, r);
  double com_velocity[2];
  ComVelocityXy(s, com_velocity);
  MoveFeetResidual(s, com_velocity, standing, r);
  r += 2;
  r = AppendControl(in, r);
  assert(r - residual == residual_dim());
  (void)r;
}

}  // namespace hbmpc::costs
