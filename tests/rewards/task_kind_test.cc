#include "rewards/task_kind.h"

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

namespace hbmpc::rewards {
namespace {

TEST(TaskKindTest, ParsesEachTaskAndNamesItBack) {
  for (const TaskKind kind : {TaskKind::kStand, TaskKind::kWalk, TaskKind::kPush}) {
    EXPECT_EQ(ParseTaskKind(TaskKindName(kind)), kind);
  }
  EXPECT_EQ(ParseTaskKind("stand"), TaskKind::kStand);
  EXPECT_EQ(ParseTaskKind("walk"), TaskKind::kWalk);
  EXPECT_EQ(ParseTaskKind("push"), TaskKind::kPush);
}

TEST(TaskKindTest, UnknownTaskErrorNamesItAndTheAllowedValues) {
  try {
    ParseTaskKind("Run");
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& error) {
    const std::string message = error.what();
    EXPECT_NE(message.find("'Run'"), std::string::npos) << message;
    EXPECT_NE(message.find("stand, walk, push"), std::string::npos) << message;
  }
}

TEST(TaskKindTest, ParsesVariantsAndRejectsOthersListingTheAllowed) {
  EXPECT_EQ(ParseRewardVariant("humanoidbench"), RewardVariant::kHumanoidBench);
  EXPECT_EQ(ParseRewardVariant("mjpc_port"), RewardVariant::kMjpcPort);
  EXPECT_EQ(RewardVariantName(RewardVariant::kMjpcPort), "mjpc_port");
  try {
    ParseRewardVariant("mjpc");
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& error) {
    EXPECT_NE(std::string(error.what()).find("humanoidbench, mjpc_port"), std::string::npos)
        << error.what();
  }
}

}  // namespace
}  // namespace hbmpc::rewards
