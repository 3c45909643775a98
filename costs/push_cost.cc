#include "costs/push_cost.h"

#include <cassert>
#include <cmath>
#include <stdexcept>

#include "costs/shaping.h"

namespace hbmpc::costs {

PushCost::PushCost(const mjModel* m, CostVariant variant)
    : H1TaskCost(m, rewards::TaskKind::kPush, variant) {
  const int body = mj_name2id(m, mjOBJ_BODY, "target");
  const int mocap = body < 0 ? -1 : m->body_mocapid[body];
  if (mocap < 0) {
    throw std::runtime_error("H1 push cost: the model has no mocap body 'target' (the goal)");
  }
  target_mocap_ = mocap;
  for (int i = 0; i < 3; ++i) target_[i] = m->key_mpos[3 * (home_key() * m->nmocap + mocap) + i];
  head_height_ = DeclareGoal("goal.head_height", rewards::kStandHeight);
  // 0: the table's hand terms (hands at the box centre). d > 0: at the box centre moved d metres
  // away from the target in the horizontal plane, i.e. behind the box as seen from the target,
  // so that a target nearer to the robot than the box is pulled and one to the side pushed from
  // the other side (docs/research/push.md, idea 4).
  hand_offset_ = DeclareGoal("goal.hand_offset", 0.0);
  DeclareTerms({
      {"hb", 1, {NormType::kSmoothAbs, 0.01}, 0.0},
      {"height", 1, {NormType::kSmoothAbs, 0.1}, 5.0},
      {"com_velocity", 2, {NormType::kQuadratic}, 10.0},
      {"joint_velocity", kH1Joints, {NormType::kQuadratic}, 0.01},
      {"balance", 2, {NormType::kL22, 0.02, 4.0}, 5.0},
      {"upright", 8, {NormType::kL2, 0.01}, 5.0},
      {"base_position", kH1FirstJointQpos, {NormType::kQuadratic}, 0.025},
      {"posture", kH1Joints, {NormType::kQuadratic}, 0.025},
      {"move_feet", 2, {NormType::kSmoothAbs2, 0.2, 4.0}, 0.625},
      {"control", kH1Joints, {NormType::kCosh, 0.3}, 0.1},
      {"goal_distance", 3, {NormType::kSmoothAbs, 0.1}, 37.0},
      {"left_hand_box", 3, {NormType::kSmoothAbs, 0.1}, 10.0},
      {"right_hand_box", 3, {NormType::kSmoothAbs, 0.1}, 10.0},
  });
}

void PushCost::SetTarget(const double target[3]) {
  for (int i = 0; i < 3; ++i) {
    if (!std::isfinite(target[i])) {
      throw std::invalid_argument("push target must be finite (entry " + std::to_string(i) +
                                  " is " + std::to_string(target[i]) + ")");
    }
  }
  for (int i = 0; i < 3; ++i) target_[i] = target[i];
}

void PushCost::BeginPlanning(const PlanningState& state) {
  if (state.nmocap > target_mocap_) SetTarget(state.mocap_pos + 3 * target_mocap_);
}

void PushCost::Residual(const mjModel* /*m*/, const ResidualInputs& in, double* residual) const {
  const H1Readings s = Read(in.sensordata);
  // As Stand: the unclamped torso_link subtree COM height.
  const double standing = Standing(s.torso_subtreecom[2]);
  double* r = residual;
  rewards::Goals hb_goals;
  hb_goals.push_target = {target_[0], target_[1], target_[2]};
  r = AppendHb(in, hb_goals, r);
  *r++ = s.head_pos[2] - MeanFeetHeight(s) - goal(head_height_);
  // The table's "CoM velocity xy" read as Stand's: the torso subtree's linear velocity.
  *r++ = s.torso_subtreelinvel[0];
  *r++ = s.torso_subtreelinvel[1];
  // Robot dofs only: the box's free joint (qvel[25:31]) is not the robot's to keep still.
  r = AppendJointVelocity(in, r);
  BalanceResidual(s, standing, r);
  r += 2;
  UprightResidual(s, standing, r);
  r += 8;
  r = AppendBasePosition(in, r);
  r = AppendPosture(in, r);
  double com_velocity[2];
  ComVelocityXy(s, com_velocity);
  MoveFeetResidual(s, com_velocity, standing, r);
  r += 2;
  r = AppendControl(in, r);
  for (int i = 0; i < 3; ++i) *r++ = (s.box_pos[i] - target_[i]) * standing;
  double aim[3] = {s.box_pos[0], s.box_pos[1], s.box_pos[2]};
  if (const double offset = goal(hand_offset_); offset != 0) {
    // Smoothly normalised (ε = 2 cm), so that the aim stays differentiable at the target, where
    // the offset fades out.
    const double dx = target_[0] - s.box_pos[0], dy = target_[1] - s.box_pos[1];
    const double scale = offset / std::sqrt(dx * dx + dy * dy + kHandOffsetEpsilon2);
    aim[0] -= scale * dx;
    aim[1] -= scale * dy;
  }
  for (int i = 0; i < 3; ++i) *r++ = s.left_hand_pos[i] - aim[i];
  for (int i = 0; i < 3; ++i) *r++ = s.right_hand_pos[i] - aim[i];
  assert(r - residual == residual_dim());
  (void)r;
}

}  // namespace hbmpc::costs
