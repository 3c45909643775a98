#include "rewards/task_kind.h"

#include <array>
#include <stdexcept>
#include <string>

namespace hbmpc::rewards {
namespace {

template <typename Enum>
struct NamedValue {
  Enum value;
  std::string_view name;
};

constexpr std::array<NamedValue<TaskKind>, 3> kTaskNames = {{
    {TaskKind::kStand, "stand"},
    {TaskKind::kWalk, "walk"},
    {TaskKind::kPush, "push"},
}};

constexpr std::array<NamedValue<RewardVariant>, 2> kVariantNames = {{
    {RewardVariant::kHumanoidBench, "humanoidbench"},
    {RewardVariant::kMjpcPort, "mjpc_port"},
}};

template <typename Enum, size_t N>
Enum ParseNamed(const std::array<NamedValue<Enum>, N>& table, std::string_view name,
                std::string_view what) {
  std::string allowed;
  for (const NamedValue<Enum>& entry : table) {
    if (entry.name == name) return entry.value;
    if (!allowed.empty()) allowed += ", ";
    allowed += entry.name;
  }
  throw std::invalid_argument("unknown " + std::string(what) + " '" + std::string(name) +
                              "'; allowed: " + allowed);
}

template <typename Enum, size_t N>
std::string_view NameOf(const std::array<NamedValue<Enum>, N>& table, Enum value) {
  for (const NamedValue<Enum>& entry : table) {
    if (entry.value == value) return entry.name;
  }
  return "invalid";
}

}  // namespace

TaskKind ParseTaskKind(std::string_view name) { return ParseNamed(kTaskNames, name, "task"); }

std::string_view TaskKindName(TaskKind kind) { return NameOf(kTaskNames, kind); }

RewardVariant ParseRewardVariant(std::string_view name) {
  return ParseNamed(kVariantNames, name, "reward variant");
}

std::string_view RewardVariantName(RewardVariant variant) { return NameOf(kVariantNames, variant); }

}  // namespace hbmpc::rewards
