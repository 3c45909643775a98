#include "costs/walk_cost.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "costs/shaping.h"

namespace hbmpc::costs {
namespace {

// The pelvis/feet term is active only once the pelvis sinks more than this below the mean foot
// height (the table's constant).
constexpr double kPelvisFeetOffset = 0.2;
// The friction term: the share of a foot's normal force it may use sideways (a floor this slippery
// still holds), the force a foot's own weight and swing may show without contact (N), and the
// robot's weight (N) that scales the residual.
constexpr double kDefaultFrictionRatio = 0.4;
constexpr double kFrictionDeadband = 15.0;
constexpr double kRobotWeight = 51.65 * 9.81;

}  // namespace

WalkCost::WalkCost(const mjModel* m, CostVariant variant)
    : H1TaskCost(m, rewards::TaskKind::kWalk, variant) {
  torso_height_ = DeclareGoal("goal.torso_height", 1.25);
  speed_ = DeclareGoal("goal.speed", rewards::kWalkSpeed);
  direction_ = DeclareGoal("goal.direction", 0.0);
  speed_offset_ = DeclareGoal("goal.speed_offset", 0.0);
  friction_ratio_ = DeclareGoal("goal.friction_ratio", kDefaultFrictionRatio);
  DeclareTerms({
      {"hb", 1, {NormType::kSmoothAbs, 0.01}, 0.0},
      {"height", 1, {NormType::kSmoothAbs2, 0.1, 4.0}, 5.0},
      {"pelvis_feet", 1, {NormType::kRectify, 0.05}, 1.0},
      {"balance", 2, {NormType::kL22, 0.02, 4.0}, 5.0},
      {"upright", 8, {NormType::kL2, 0.01}, 5.0},
      {"posture", kH1Joints, {NormType::kQuadratic}, 0.025},
      {"face_forward", 2, {NormType::kSmoothAbs2, 0.5, 3.0}, 1.0},
      {"walk", 1, {NormType::kSmoothAbs2, 0.5, 3.0}, 1.0},
      {"move_feet", 2, {NormType::kSmoothAbs2, 0.2, 4.0}, 0.625},
      {"control", kH1Joints, {NormType::kCosh, 0.3}, 0.1},
      {"friction", 2, {NormType::kQuadratic}, 0.0},
  });
}

void WalkCost::ValidateGoal(const std::string& name, double value) const {
  if (name == "goal.speed_offset" && std::abs(value) > 1.0) {
    throw std::invalid_argument("cost parameter 'goal.speed_offset' must lie in [-1, 1] m/s (got " +
                                std::to_string(value) + ")");
  }
  if (name == "goal.friction_ratio" && !(value > 0.0)) {
    throw std::invalid_argument("cost parameter 'goal.friction_ratio' must be > 0 (got " +
                                std::to_string(value) +
                                "): the floor's friction coefficient to plan within");
  }
  if (name == "goal.speed" && value <= 0.0) {
    throw std::invalid_argument("cost parameter 'goal.speed' must be > 0 (got " +
                                std::to_string(value) + "): HumanoidBench's walk reward needs it");
  }
}

void WalkCost::AnnounceGoals(const GoalAnnouncement& goals) {
  // A new episode forgets a change its predecessor announced and never reached.
  if (goals.reset) has_scheduled_ = false;
  if (!(goals.walk_speed > 0)) return;
  scheduled_ = goals;
  has_scheduled_ = true;
  if (goals.reset) ApplyScheduled();
}

void WalkCost::BeginPlanning(const PlanningState& state) {
  if (has_scheduled_ && state.time > scheduled_.goal_time) ApplyScheduled();
}

void WalkCost::ApplyScheduled() {
  has_scheduled_ = false;
  SetParameter("goal.speed", scheduled_.walk_speed);
  SetParameter("goal.direction", scheduled_.walk_direction * 180.0 / std::numbers::pi);  // degrees
}

void WalkCost::Residual(const mjModel* /*m*/, const ResidualInputs& in, double* residual) const {
  const H1Readings s = Read(in.sensordata);
  // Walk clamps the torso_link subtree COM height at 0 before shaping (mpc-port.md).
  const double torso_height = s.torso_subtreecom[2];
  const double standing = Standing(std::max(torso_height, 0.0));
  double com_velocity[2];
  ComVelocityXy(s, com_velocity);
  double heading[2];
  HeadingXy(s, heading);
  const double direction = goal(direction_) * std::numbers::pi / 180.0;

  double* r = residual;
  rewards::Goals hb_goals;
  hb_goals.walk_speed = goal(speed_);
  hb_goals.walk_direction = direction;
  r = AppendHb(in, hb_goals, r);
  *r++ = torso_height - goal(torso_height_);
  *r++ = MeanFeetHeight(s) - s.pelvis_pos[2] - kPelvisFeetOffset;
  BalanceResidual(s, standing, r);
  r += 2;
  UprightResidual(s, standing, r);
  r += 8;
  r = AppendPosture(in, r);
  *r++ = (heading[0] - std::cos(direction)) * standing;
  *r++ = (heading[1] - std::sin(direction)) * standing;
  *r++ = standing * (com_velocity[0] * heading[0] + com_velocity[1] * heading[1] -
                     (goal(speed_) + goal(speed_offset_)));
  MoveFeetResidual(s, com_velocity, standing, r);
  r += 2;
  r = AppendControl(in, r);
  FrictionResidual(s, goal(friction_ratio_), kFrictionDeadband, kRobotWeight, r);
  r += 2;
  assert(r - residual == residual_dim());
  (void)r;
}

}  // namespace hbmpc::costs
