#pragma once
// A reward's factors as the parallel (names, values) arrays that episode_status_t carries.

#include <string>
#include <vector>

#include "rewards/reward.h"

namespace hbmpc::rewards {

struct FactorList {
  std::vector<std::string> names;
  std::vector<double> values;
};

// The task's factors (TaskFactors(kind), in that order) with their values in `result`.
FactorList ListFactors(TaskKind kind, const RewardResult& result);

}  // namespace hbmpc::rewards
