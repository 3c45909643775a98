#pragma once
// The three HumanoidBench tasks this project scores, and the two reward variants: the benchmark's
// own, and the one the paper's MJPC port optimised (which differs only in small_control).

#include <string_view>

namespace hbmpc::rewards {

enum class TaskKind { kStand, kWalk, kPush };

// "stand", "walk", "push". Throws std::invalid_argument naming the allowed values.
TaskKind ParseTaskKind(std::string_view name);
std::string_view TaskKindName(TaskKind kind);

enum class RewardVariant {
  // small_control from actuator force (the `<actuator>_force` sensors), value_at_margin 0: what
  // HumanoidBench scores. The default.
  kHumanoidBench,
  // small_control from ctrl (joint targets, rad), value_at_margin 0.1: what the paper's port
  // computed as r_hb. See reward.h for the assumptions this variant makes.
  kMjpcPort,
};

// "humanoidbench", "mjpc_port". Throws std::invalid_argument naming the allowed values.
RewardVariant ParseRewardVariant(std::string_view name);
std::string_view RewardVariantName(RewardVariant variant);

}  // namespace hbmpc::rewards
