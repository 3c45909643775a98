#include "costs/task_cost.h"

#include "costs/push_cost.h"
#include "costs/stand_cost.h"
#include "costs/walk_cost.h"
#include "rewards/task_kind.h"

namespace hbmpc::costs {

std::unique_ptr<Cost> MakeTaskCost(const mjModel* m, std::string_view task,
                                   std::string_view variant) {
  // Both names are checked before the model, so a typo is reported as such.
  const rewards::TaskKind kind = rewards::ParseTaskKind(task);
  const CostVariant cost_variant = ParseCostVariant(variant);
  switch (kind) {
    case rewards::TaskKind::kStand:
      return std::make_unique<StandCost>(m, cost_variant);
    case rewards::TaskKind::kWalk:
      return std::make_unique<WalkCost>(m, cost_variant);
    case rewards::TaskKind::kPush:
      return std::make_unique<PushCost>(m, cost_variant);
  }
  return nullptr;
}

}  // namespace hbmpc::costs
