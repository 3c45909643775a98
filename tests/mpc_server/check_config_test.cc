// mpc_server --check-config's check (mpc_server/check_config.h): what `hbmpc run` relies on to
// refuse a scenario's cost and planner settings before it starts a process.

#include "mpc_server/check_config.h"

#include <gtest/gtest.h>

#include "model/model.h"

namespace hbmpc::mpc_server {
namespace {

class CheckConfigTest : public ::testing::Test {
 protected:
  model::ModelPtr stand_ = model::LoadModel(model::ResolveScene("stand"));
};

TEST_F(CheckConfigTest, TheShippedDefaultsFit) {
  EXPECT_FALSE(CheckConfig(
      stand_.get(),
      {"stand", "shaped", {{"weight.posture", 0.1}}, true, "ilqg", {{"horizon", 0.35}}}));
  EXPECT_FALSE(
      CheckConfig(stand_.get(), {"stand", "hb", {}, true, "sampling", {{"num_candidates", 8}}}));
}

TEST_F(CheckConfigTest, ACostOfAnotherSceneIsRefusedOnTheCostFlag) {
  // Push's cost reads the box, which the stand scene lacks.
  const auto refusal = CheckConfig(stand_.get(), {"push", "shaped", {}, true, "ilqg", {}});
  ASSERT_TRUE(refusal);
  EXPECT_EQ(refusal->flag, "--cost");
  EXPECT_EQ(refusal->name, "");
  EXPECT_NE(refusal->why.find("box_pos"), std::string::npos) << refusal->why;
}

TEST_F(CheckConfigTest, AnUnknownCostParameterIsRefusedByName) {
  const auto refusal =
      CheckConfig(stand_.get(), {"stand", "shaped", {{"weight.speed", 1}}, true, "ilqg", {}});
  ASSERT_TRUE(refusal);
  EXPECT_EQ(refusal->flag, "--cost-param");
  EXPECT_EQ(refusal->name, "weight.speed");
  EXPECT_NE(refusal->why.find("allowed: goal.head_height"), std::string::npos) << refusal->why;
  EXPECT_EQ(refusal->Line().rfind("refused --cost-param weight.speed: ", 0), 0u) << refusal->Line();
}

TEST_F(CheckConfigTest, ASettingOfAnotherPlannerIsRefusedUnlessOnlyTheCostIsChecked) {
  ConfigToCheck config{"stand", "shaped", {}, true, "sampling", {{"derivative_skip", 1}}};
  const auto refusal = CheckConfig(stand_.get(), config);
  ASSERT_TRUE(refusal);
  EXPECT_EQ(refusal->flag, "--setting");
  EXPECT_NE(refusal->why.find("no setting 'derivative_skip'"), std::string::npos) << refusal->why;
  EXPECT_EQ(refusal->Line(), "refused --setting: " + refusal->why);
  config.check_planner = false;  // a scripted run: its planner is not mpc_server's
  EXPECT_FALSE(CheckConfig(stand_.get(), config));
}

}  // namespace
}  // namespace hbmpc::mpc_server
