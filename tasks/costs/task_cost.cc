#include "tasks/costs/task_cost.h"

#include "tasks/costs/push_cost.h"
#include "tasks/costs/stand_cost.h"
#include "tasks/costs/walk_cost.h"
#include "tasks/humanoidbench/task_kind.h"

namespace hbmpc::tasks::costs {

std::unique_ptr<Cost> MakeTaskCost(const mjModel* m, std::string_view task,
                                   std::string_view variant) {
  // Both names are checked before the model, so a typo is reported as such.
  const humanoidbench::TaskKind kind = humanoidbench::ParseTaskKind(task);
  const CostVariant cost_variant = ParseCostVariant(variant);
  switch (kind) {
    case humanoidbench::TaskKind::kStand:
      return std::make_unique<StandCost>(m, cost_variant);
    case humanoidbench::TaskKind::kWalk:
      return std::make_unique<WalkCost>(m, cost_variant);
    case humanoidbench::TaskKind::kPush:
      return std::make_unique<PushCost>(m, cost_variant);
  }
  return nullptr;
}

}  // namespace hbmpc::tasks::costs
