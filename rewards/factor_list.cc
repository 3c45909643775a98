#include "rewards/factor_list.h"

namespace hbmpc::rewards {

FactorList ListFactors(TaskKind kind, const RewardResult& result) {
  FactorList list;
  for (const Factor factor : TaskFactors(kind)) {
    list.names.emplace_back(FactorName(factor));
    list.values.push_back(result[factor]);
  }
  return list;
}

}  // namespace hbmpc::rewards
