// The factory's names, SetParameter's names and effects, and SetTarget.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "costs/h1_task_cost.h"
#include "costs/push_cost.h"
#include "costs/task_cost.h"
#include "tests/costs/h1_scene.h"
#include "tests/plan/test_models.h"

namespace hbmpc::costs {
namespace {

using testing::H1Scene;
using testing::ResidualAt;
using testing::TermOffset;

// The message of the std::invalid_argument `f` throws ("" if it throws none).
template <typename F>
std::string InvalidArgumentMessage(F&& f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(MakeTaskCost, UnknownNamesListTheAllowedOnes) {
  H1Scene scene("stand");
  std::string message =
      InvalidArgumentMessage([&] { MakeTaskCost(scene.m.get(), "run", "shaped"); });
  EXPECT_NE(message.find("'run'"), std::string::npos) << message;
  EXPECT_NE(message.find("stand, walk, push"), std::string::npos) << message;
  message = InvalidArgumentMessage([&] { MakeTaskCost(scene.m.get(), "stand", "ours"); });
  EXPECT_NE(message.find("'ours'"), std::string::npos) << message;
  EXPECT_NE(message.find("shaped, hb"), std::string::npos) << message;
}

TEST(MakeTaskCost, PushNeedsThePushScene) {
  H1Scene scene("stand");
  try {
    MakeTaskCost(scene.m.get(), "push", "shaped");
    FAIL() << "push accepted the stand scene";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("box_pos"), std::string::npos) << e.what();
  }
}

TEST(MakeTaskCost, RejectsAModelWithoutTheH1Sensors) {
  const plan::testing::ModelPtr m = plan::testing::FloatingModel();
  try {
    MakeTaskCost(m.get(), "stand", "shaped");
    FAIL() << "a model without sensors was accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("head_pos"), std::string::npos) << e.what();
  }
}

TEST(SetParameter, WeightChangesTheStageCostByItsTerm) {
  H1Scene scene("stand");
  const auto cost = MakeTaskCost(scene.m.get(), "stand", "shaped");
  const ResidualInputs in = scene.SyntheticInputs();
  scene.SensorInCopy("head_pos")[2] = 1.4;  // head 25 cm low: the height term is far from 0
  const std::vector<double> r = ResidualAt(*cost, scene.m.get(), in);
  const double height = r[TermOffset(*cost, "height")];
  const double n = std::sqrt(height * height + 0.1 * 0.1) - 0.1;  // SmoothAbs(0.1)
  ASSERT_GT(n, 0.05);
  const double before = cost->StageCost(r.data());
  cost->SetParameter("weight.height", 40.0);
  EXPECT_NEAR(cost->StageCost(r.data()), before - 60.0 * n, 1e-9 * before);
  EXPECT_EQ(cost->terms()[TermOffset(*cost, "height")].weight, 40.0);  // offset 1 = index 1
}

TEST(SetParameter, NormParametersChangeTheNorm) {
  H1Scene scene("walk");
  const auto cost = MakeTaskCost(scene.m.get(), "walk", "shaped");
  cost->SetParameter("balance.p", 0.05);
  cost->SetParameter("balance.q", 2.0);
  const CostTerm& balance = cost->terms()[3];
  ASSERT_EQ(balance.name, "balance");
  EXPECT_EQ(balance.norm.p, 0.05);
  EXPECT_EQ(balance.norm.q, 2.0);
  // Quadratic terms have no parameters.
  EXPECT_NE(InvalidArgumentMessage([&] { cost->SetParameter("posture.p", 1.0); }), "");
  EXPECT_NE(InvalidArgumentMessage([&] { cost->SetParameter("weight.posture", -1.0); }), "");
}

TEST(SetParameter, UnknownNamesListEverythingAllowed) {
  H1Scene scene("walk");
  const auto cost = MakeTaskCost(scene.m.get(), "walk", "hb");
  const std::string message = InvalidArgumentMessage([&] { cost->SetParameter("goal.sped", 1.0); });
  EXPECT_NE(message.find("'goal.sped'"), std::string::npos) << message;
  for (const char* name : {"goal.speed", "goal.direction", "goal.torso_height", "weight.hb",
                           "weight.face_forward", "face_forward.p", "face_forward.q", "hb.p"}) {
    EXPECT_NE(message.find(name), std::string::npos) << name << " missing from: " << message;
  }
  EXPECT_NE(InvalidArgumentMessage([&] { cost->SetParameter("weight.nothing", 1.0); }), "");
}

TEST(SetParameter, GoalsAreTaskSpecificAndChecked) {
  H1Scene scene("push");
  const auto walk = MakeTaskCost(scene.m.get(), "walk", "shaped");
  EXPECT_NE(InvalidArgumentMessage([&] { walk->SetParameter("goal.speed", 0.0); }), "");
  EXPECT_NE(InvalidArgumentMessage([&] { walk->SetParameter("goal.direction", NAN); }), "");
  walk->SetParameter("goal.torso_height", 1.1);
  EXPECT_EQ(dynamic_cast<const H1TaskCost&>(*walk).GoalValue("goal.torso_height"), 1.1);
  const std::vector<double> r = ResidualAt(*walk, scene.m.get(), scene.Inputs());
  const double* com =
      scene.d->sensordata +
      scene.m->sensor_adr[mj_name2id(scene.m.get(), mjOBJ_SENSOR, "torso_subtreecom")];
  EXPECT_NEAR(r[TermOffset(*walk, "height")], com[2] - 1.1, 1e-15);

  const auto stand = MakeTaskCost(scene.m.get(), "stand", "shaped");
  EXPECT_NE(InvalidArgumentMessage([&] { stand->SetParameter("goal.speed", 1.0); }), "");
  const double before = ResidualAt(*stand, scene.m.get(), scene.Inputs())[1];
  stand->SetParameter("goal.head_height", 1.5);
  EXPECT_NEAR(ResidualAt(*stand, scene.m.get(), scene.Inputs())[1], before + 0.15, 1e-12);
}

TEST(SetTarget, OnlyPushHasOneAndItMustBeFinite) {
  H1Scene scene("push");
  const double target[3] = {0.8, -0.2, 1.0};
  EXPECT_NE(InvalidArgumentMessage(
                [&] { MakeTaskCost(scene.m.get(), "stand", "shaped")->SetTarget(target); }),
            "");
  PushCost push(scene.m.get(), CostVariant::kShaped);
  EXPECT_EQ(push.target()[0], 0.85);  // the keyframe's marker position
  push.SetTarget(target);
  EXPECT_EQ(push.target()[1], -0.2);
  const double bad[3] = {0.8, INFINITY, 1.0};
  EXPECT_NE(InvalidArgumentMessage([&] { push.SetTarget(bad); }), "");
  EXPECT_EQ(push.target()[1], -0.2);
}

}  // namespace
}  // namespace hbmpc::costs
