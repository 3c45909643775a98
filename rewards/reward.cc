#include "rewards/reward.h"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "rewards/tolerance.h"

namespace hbmpc::rewards {
namespace {

constexpr std::array<std::string_view, kNumFactors> kFactorNames = {
    "standing", "upright",   "stand_reward", "small_control", "dont_move",
    "move",     "goal_dist", "hand_dist",    "success",
};

constexpr std::array<Factor, 5> kStandFactors = {Factor::kStanding, Factor::kUpright,
                                                 Factor::kStandReward, Factor::kSmallControl,
                                                 Factor::kDontMove};
constexpr std::array<Factor, 5> kWalkFactors = {Factor::kStanding, Factor::kUpright,
                                                Factor::kStandReward, Factor::kSmallControl,
                                                Factor::kMove};
constexpr std::array<Factor, 3> kPushFactors = {Factor::kGoalDist, Factor::kHandDist,
                                                Factor::kSuccess};

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kStandMargin = kStandHeight / 4.0;
constexpr double kUprightBound = 0.9;
constexpr double kUprightMargin = 1.9;
constexpr double kControlMargin = 10.0;
constexpr double kDontMoveMargin = 2.0;
constexpr double kHandDistWeight = 0.1;

double Distance3(const double* a, const double* b) {
  const double dx = a[0] - b[0];
  const double dy = a[1] - b[1];
  const double dz = a[2] - b[2];
  return std::sqrt(dx * dx + dy * dy + dz * dz);
}

void Set(RewardResult* result, Factor factor, double value) {
  result->factors[static_cast<int>(factor)] = value;
}

[[noreturn]] void ThrowSize(const char* what, size_t got, int expected) {
  throw std::invalid_argument("humanoidbench reward: " + std::string(what) + " has " +
                              std::to_string(got) + " values, the model has " +
                              std::to_string(expected));
}

}  // namespace

std::string_view FactorName(Factor factor) {
  const int index = static_cast<int>(factor);
  return index >= 0 && index < kNumFactors ? kFactorNames[index] : "invalid";
}

std::span<const Factor> TaskFactors(TaskKind kind) {
  switch (kind) {
    case TaskKind::kStand:
      return kStandFactors;
    case TaskKind::kWalk:
      return kWalkFactors;
    case TaskKind::kPush:
      return kPushFactors;
  }
  return {};
}

double MaxReward(TaskKind kind) { return kind == TaskKind::kPush ? kPushSuccessBonus : 1.0; }

Reward::Reward(const mjModel* m, TaskKind kind, RewardVariant variant)
    : kind_(kind), variant_(variant), sensors_(ResolveSensors(m, kind)) {}

double Reward::SmallControl(std::span<const double> sensordata,
                            std::span<const double> ctrl) const {
  const bool from_ctrl = variant_ == RewardVariant::kMjpcPort;
  const double value_at_margin = from_ctrl ? 0.1 : 0.0;
  double sum = 0;
  for (int i = 0; i < sensors_.nu; ++i) {
    const double effort = from_ctrl ? ctrl[i] : sensordata[sensors_.actuator_force[i]];
    sum += Tolerance(effort, 0.0, 0.0, kControlMargin, Sigmoid::kQuadratic, value_at_margin);
  }
  return (4.0 + sum / sensors_.nu) / 5.0;
}

RewardResult Reward::Compute(std::span<const double> sensordata, std::span<const double> ctrl,
                             std::span<const double> qpos, const Goals& goals) const {
  if (kind_ != TaskKind::kPush || variant_ != RewardVariant::kHumanoidBench) {
    return Compute(sensordata, ctrl, goals);
  }
  CheckSizes(sensordata, ctrl);
  if (static_cast<int>(qpos.size()) != sensors_.nq) ThrowSize("qpos", qpos.size(), sensors_.nq);
  return ComputeWithBox(sensordata, ctrl, qpos.data() + sensors_.box_qpos, goals);
}

RewardResult Reward::Compute(std::span<const double> sensordata, std::span<const double> ctrl,
                             const Goals& goals) const {
  CheckSizes(sensordata, ctrl);
  const double* box = kind_ == TaskKind::kPush ? sensordata.data() + sensors_.box_pos : nullptr;
  return ComputeWithBox(sensordata, ctrl, box, goals);
}

void Reward::CheckSizes(std::span<const double> sensordata, std::span<const double> ctrl) const {
  if (static_cast<int>(sensordata.size()) != sensors_.nsensordata) {
    ThrowSize("sensordata", sensordata.size(), sensors_.nsensordata);
  }
  if (variant_ == RewardVariant::kMjpcPort && static_cast<int>(ctrl.size()) != sensors_.nu) {
    ThrowSize("ctrl", ctrl.size(), sensors_.nu);
  }
}

RewardResult Reward::ComputeWithBox(std::span<const double> sensordata,
                                    std::span<const double> ctrl, const double* box,
                                    const Goals& goals) const {
  RewardResult result;
  result.factors.fill(std::numeric_limits<double>::quiet_NaN());
  const double* s = sensordata.data();

  if (kind_ == TaskKind::kPush) {
    const double* target = goals.push_target.data();
    if (std::isnan(target[0]) || std::isnan(target[1]) || std::isnan(target[2])) {
      throw std::invalid_argument("humanoidbench push reward: the push target is not set");
    }
    const double goal_dist = Distance3(box, target);
    const double hand_dist = Distance3(s + sensors_.left_hand_pos, box);
    const double success = goal_dist < kPushSuccessDistance ? 1.0 : 0.0;
    Set(&result, Factor::kGoalDist, goal_dist);
    Set(&result, Factor::kHandDist, hand_dist);
    Set(&result, Factor::kSuccess, success);
    result.reward = -kHandDistWeight * hand_dist - goal_dist + kPushSuccessBonus * success;
    return result;
  }

  const double standing = Tolerance(s[sensors_.head_pos + 2], kStandHeight, kInf, kStandMargin);
  const double upright = Tolerance(s[sensors_.torso_zaxis + 2], kUprightBound, kInf, kUprightMargin,
                                   Sigmoid::kLinear, 0.0);
  const double stand_reward = standing * upright;
  const double small_control = SmallControl(sensordata, ctrl);
  Set(&result, Factor::kStanding, standing);
  Set(&result, Factor::kUpright, upright);
  Set(&result, Factor::kStandReward, stand_reward);
  Set(&result, Factor::kSmallControl, small_control);
  const double* com_velocity = s + sensors_.pelvis_subtreelinvel;

  if (kind_ == TaskKind::kStand) {
    const double dont_move = 0.5 * (Tolerance(com_velocity[0], 0.0, 0.0, kDontMoveMargin) +
                                    Tolerance(com_velocity[1], 0.0, 0.0, kDontMoveMargin));
    Set(&result, Factor::kDontMove, dont_move);
    result.reward = small_control * stand_reward * dont_move;
    return result;
  }

  const double speed = goals.walk_speed;
  if (!(speed > 0.0) || !std::isfinite(speed)) {
    throw std::invalid_argument(
        "humanoidbench walk reward: walk speed must be finite and > 0 (got " +
        std::to_string(speed) + ")");
  }
  const double direction = goals.walk_direction;
  if (!std::isfinite(direction)) {
    throw std::invalid_argument("humanoidbench walk reward: walk direction must be finite");
  }
  // HumanoidBench's forward speed is world x; the extended protocol's goal direction turns it.
  // Direction 0 takes vx itself, so HumanoidBench's own numbers stay bit for bit.
  const double forward_speed = direction == 0.0 ? com_velocity[0]
                                                : com_velocity[0] * std::cos(direction) +
                                                      com_velocity[1] * std::sin(direction);
  const double move =
      (5.0 * Tolerance(forward_speed, speed, kInf, speed, Sigmoid::kLinear, 0.0) + 1.0) / 6.0;
  Set(&result, Factor::kMove, move);
  result.reward = small_control * stand_reward * move;
  return result;
}

bool Reward::Terminated(std::span<const double> qpos, const RewardResult& result) const {
  return kind_ == TaskKind::kPush ? result.success() : Fell(qpos);
}

bool Fell(std::span<const double> qpos) {
  if (qpos.size() < 3) {
    throw std::invalid_argument("humanoidbench: qpos has " + std::to_string(qpos.size()) +
                                " values; the pelvis height is qpos[2]");
  }
  return qpos[2] < kFallHeight;
}

}  // namespace hbmpc::rewards
