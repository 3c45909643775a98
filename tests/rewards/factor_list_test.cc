#include "rewards/factor_list.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace hbmpc::rewards {
namespace {

RewardResult DistinctFactors() {
  RewardResult result;
  for (int i = 0; i < kNumFactors; ++i) result.factors[i] = 10.0 + i;
  return result;
}

TEST(FactorListTest, StandListsItsFiveFactorsInOrder) {
  const FactorList list = ListFactors(TaskKind::kStand, DistinctFactors());
  EXPECT_EQ(list.names, (std::vector<std::string>{"standing", "upright", "stand_reward",
                                                  "small_control", "dont_move"}));
  EXPECT_EQ(list.values, (std::vector<double>{10, 11, 12, 13, 14}));
}

TEST(FactorListTest, WalkListsMoveInsteadOfDontMove) {
  const FactorList list = ListFactors(TaskKind::kWalk, DistinctFactors());
  EXPECT_EQ(list.names, (std::vector<std::string>{"standing", "upright", "stand_reward",
                                                  "small_control", "move"}));
  EXPECT_EQ(list.values, (std::vector<double>{10, 11, 12, 13, 15}));
}

TEST(FactorListTest, PushListsDistancesAndSuccess) {
  const FactorList list = ListFactors(TaskKind::kPush, DistinctFactors());
  EXPECT_EQ(list.names, (std::vector<std::string>{"goal_dist", "hand_dist", "success"}));
  EXPECT_EQ(list.values, (std::vector<double>{16, 17, 18}));
}

}  // namespace
}  // namespace hbmpc::rewards
