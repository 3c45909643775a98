// disturbances/spec_json.h: the scenario layout read back exactly, and every bad input named.

#include "disturbances/spec_json.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace hbmpc::disturbances {
namespace {

TEST(SpecJson, ReadsTheScenarioLayoutWithDefaults) {
  const nlohmann::json j = nlohmann::json::parse(R"({
    "pushes": [{"at": 6, "body": "torso_link", "force": [0, 150, 0], "duration": 0.1},
               {"at": 9, "force": [-80, 0, 0]}],
    "random_pushes": {"every": [4, 8], "impulse": 20},
    "velocity_kicks": {"every": [15, 15], "max_dv_xy": 1}})");
  const DisturbanceSpec s = DisturbanceSpecFromJson(j);
  ASSERT_EQ(s.pushes.size(), 2u);
  EXPECT_EQ(s.pushes[0].at, 6.0);
  EXPECT_EQ(s.pushes[0].body, "torso_link");
  EXPECT_EQ(s.pushes[0].force[1], 150.0);
  EXPECT_EQ(s.pushes[1].body, "pelvis");
  EXPECT_EQ(s.pushes[1].duration, 0.1);
  ASSERT_TRUE(s.random_pushes);
  EXPECT_EQ(s.random_pushes->every.lo, 4.0);
  EXPECT_EQ(s.random_pushes->every.hi, 8.0);
  EXPECT_EQ(s.random_pushes->impulse, 20.0);
  EXPECT_EQ(s.random_pushes->duration, 0.1);
  EXPECT_EQ(s.random_pushes->start, 0.0);
  ASSERT_TRUE(s.velocity_kicks);
  EXPECT_EQ(s.velocity_kicks->max_dv_xy, 1.0);
  EXPECT_EQ(s.velocity_kicks->max_dv_z, 0.0);
  // Describe writes every value; reading it back gives the same spec.
  EXPECT_EQ(Describe(DisturbanceSpecFromJson(Describe(s))), Describe(s));
  EXPECT_TRUE(DisturbanceSpecFromJson(nlohmann::json::object()).IsEmpty());
  EXPECT_EQ(Describe(DisturbanceSpec{}).dump(),
            R"({"pushes":[],"random_pushes":null,"velocity_kicks":null})");
}

TEST(SpecJson, BadInputsNameTheKey) {
  auto message = [](const char* text) -> std::string {
    try {
      DisturbanceSpecFromJson(nlohmann::json::parse(text));
    } catch (const DisturbanceError& e) {
      return e.what();
    }
    return "no error";
  };
  auto expect = [&](const char* text, const std::vector<std::string>& parts) {
    const std::string what = message(text);
    for (const std::string& part : parts) {
      EXPECT_NE(what.find(part), std::string::npos) << "'" << part << "' not in: " << what;
    }
  };
  expect(R"({"pushs": []})", {"disturbances.pushs", "unknown key", "pushes, random_pushes"});
  expect(R"({"pushes": [{"at": 1, "force": [1, 0]}]})", {"pushes[0].force", "[x, y, z]"});
  expect(R"({"pushes": [{"force": [1, 0, 0]}]})", {"pushes[0].at", "missing"});
  expect(R"({"pushes": [{"at": 1, "force": [1, 0, 0], "when": 2}]})", {"pushes[0].when"});
  expect(R"({"pushes": [{"at": "6", "force": [1, 0, 0]}]})", {"pushes[0].at", "a number"});
  expect(R"({"pushes": [{"at": 1, "force": [1, 0, 0], "duration": 0}]})",
         {"pushes[0].duration", "(0, inf)"});
  expect(R"({"random_pushes": {"every": 4, "impulse": 20}})", {"random_pushes.every", "[lo, hi]"});
  expect(R"({"random_pushes": {"every": [4, 8]}})", {"random_pushes.impulse", "missing"});
  expect(R"({"random_pushes": {"every": [8, 4], "impulse": 20}})", {"random_pushes.every"});
  expect(R"({"velocity_kicks": {"every": [15, 15], "max_dv_xy": -1}})",
         {"velocity_kicks.max_dv_xy"});
  expect(R"({"velocity_kicks": {"every": [15, 15], "max_dv_xy": 1, "body": 3}})",
         {"velocity_kicks.body", "body name"});
}

}  // namespace
}  // namespace hbmpc::disturbances
