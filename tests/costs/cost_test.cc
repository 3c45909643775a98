#include "costs/cost.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

namespace hbmpc::costs {
namespace {

// Three terms covering the parameter counts 0 (quadratic), 1 (smooth_abs) and 2 (smooth_abs2).
class ThreeTermCost : public Cost {
 public:
  ThreeTermCost() {
    SetTerms({{"posture", 2, {NormType::kQuadratic}, 2.0},
              {"height", 1, {NormType::kSmoothAbs, 0.1}, 1.0},
              {"feet", 1, {NormType::kSmoothAbs2, 0.2, 4.0}, 0.0}});
  }
  void Residual(const mjModel*, const ResidualInputs&, double*) const override {}
};

// Parameters of a cost with a goal, to check that overrides extend the listing.
class GoalCost : public ThreeTermCost {
 public:
  void SetParameter(const std::string& name, double value) override {
    if (name == "goal.speed") {
      speed_ = value;
      return;
    }
    Cost::SetParameter(name, value);
  }
  std::vector<std::string> ParameterNames() const override {
    std::vector<std::string> names = Cost::ParameterNames();
    names.push_back("goal.speed");
    return names;
  }
  double speed_ = 0.0;
};

std::string ErrorOf(Cost& cost, const std::string& name, double value) {
  try {
    cost.SetParameter(name, value);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(CostTest, StageCostIsTheWeightedSumOfNorms) {
  ThreeTermCost cost;
  EXPECT_EQ(cost.residual_dim(), 4);
  // posture: 2 · ½(1² + 2²) = 5; height: sqrt(0.3² + 0.1²) − 0.1; feet: weight 0, its residual
  // is ignored even though it is huge.
  const double r[] = {1.0, 2.0, 0.3, 1e300};
  EXPECT_NEAR(cost.StageCost(r), 5.0 + std::sqrt(0.1) - 0.1, 1e-15);
}

TEST(CostTest, ZeroWeightTermIgnoresNonFiniteResidual) {
  ThreeTermCost cost;
  const double r[] = {0.0, 0.0, 0.0, std::numeric_limits<double>::quiet_NaN()};
  EXPECT_EQ(cost.StageCost(r), 0.0);
}

TEST(CostTest, ParameterNamesListOnlyParametersTheNormsRead) {
  ThreeTermCost cost;
  const std::vector<std::string> expected = {"weight.posture", "weight.height", "height.p",
                                             "weight.feet",    "feet.p",        "feet.q"};
  EXPECT_EQ(cost.ParameterNames(), expected);
}

TEST(CostTest, SetWeightChangesTheStageCost) {
  ThreeTermCost cost;
  cost.SetParameter("weight.posture", 0.5);
  cost.SetParameter("weight.feet", 3.0);
  EXPECT_EQ(cost.terms()[0].weight, 0.5);
  EXPECT_EQ(cost.terms()[2].weight, 3.0);
  // posture 0.5 · ½ · 5 = 1.25; height 0 at r = 0; feet: 3 · ((1⁴ + 0.2⁴)^¼ − 0.2).
  const double r[] = {1.0, 2.0, 0.0, 1.0};
  EXPECT_NEAR(cost.StageCost(r), 1.25 + 3.0 * (std::pow(1.0 + 0.0016, 0.25) - 0.2), 1e-14);
}

TEST(CostTest, SetNormParametersChangeTheStageCost) {
  ThreeTermCost cost;
  cost.SetParameter("height.p", 0.4);
  cost.SetParameter("weight.feet", 1.0);
  cost.SetParameter("feet.p", 0.0);
  cost.SetParameter("feet.q", 2.0);
  EXPECT_EQ(cost.terms()[1].norm.p, 0.4);
  EXPECT_EQ(cost.terms()[2].norm.q, 2.0);
  // height: sqrt(0.3² + 0.4²) − 0.4 = 0.1; feet with p 0, q 2: |r| = 0.7.
  const double r[] = {0.0, 0.0, 0.3, -0.7};
  EXPECT_NEAR(cost.StageCost(r), 0.1 + 0.7, 1e-15);
}

TEST(CostTest, UnknownNamesThrowAndListTheAllowedNames) {
  ThreeTermCost cost;
  for (const std::string name :
       {"weight.nope", "nope.p", "posture.p", "height.q", "height.x", "height", "weight.", ""}) {
    const std::string error = ErrorOf(cost, name, 1.0);
    EXPECT_NE(error.find("'" + name + "'"), std::string::npos) << name << ": " << error;
    EXPECT_NE(error.find("weight.posture, weight.height, height.p, weight.feet, feet.p, feet.q"),
              std::string::npos)
        << error;
  }
}

TEST(CostTest, OverridesListTheirGoalsInErrors) {
  GoalCost cost;
  cost.SetParameter("goal.speed", 2.0);
  EXPECT_EQ(cost.speed_, 2.0);
  cost.SetParameter("weight.height", 4.0);
  EXPECT_EQ(cost.terms()[1].weight, 4.0);
  EXPECT_NE(ErrorOf(cost, "goal.sped", 1.0).find("feet.q, goal.speed"), std::string::npos);
}

TEST(CostTest, InvalidValuesThrowAndLeaveTheCostUnchanged) {
  ThreeTermCost cost;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  for (const double bad : {-1.0, nan, inf}) {
    EXPECT_NE(ErrorOf(cost, "weight.height", bad).find("'weight.height'"), std::string::npos);
  }
  EXPECT_EQ(cost.terms()[1].weight, 1.0);
  EXPECT_NE(ErrorOf(cost, "height.p", -0.1).find("'height.p'"), std::string::npos);
  EXPECT_NE(ErrorOf(cost, "feet.q", 0.0).find("'feet.q'"), std::string::npos);
  EXPECT_NE(ErrorOf(cost, "feet.p", nan).find("'feet.p'"), std::string::npos);
  EXPECT_EQ(cost.terms()[1].norm.p, 0.1);
  EXPECT_EQ(cost.terms()[2].norm.p, 0.2);
  EXPECT_EQ(cost.terms()[2].norm.q, 4.0);
  // Zero is a valid weight and a valid smooth_abs p (the non-smooth limit).
  EXPECT_EQ(ErrorOf(cost, "weight.height", 0.0), "");
  EXPECT_EQ(ErrorOf(cost, "height.p", 0.0), "");
}

TEST(CostTest, DefaultSetTargetThrows) {
  ThreeTermCost cost;
  const double target[3] = {1.0, 0.0, 1.0};
  try {
    cost.SetTarget(target);
    FAIL() << "SetTarget did not throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "this task has no target");
  }
}

class DeclaringCost : public Cost {
 public:
  explicit DeclaringCost(std::vector<CostTerm> terms) { SetTerms(std::move(terms)); }
  void Residual(const mjModel*, const ResidualInputs&, double*) const override {}
};

TEST(CostTest, SetTermsRejectsBadDeclarations) {
  const Norm quadratic{NormType::kQuadratic};
  EXPECT_THROW(DeclaringCost({{"a", 1, quadratic, 1.0}, {"a", 2, quadratic, 1.0}}),
               std::invalid_argument);
  EXPECT_THROW(DeclaringCost({{"", 1, quadratic, 1.0}}), std::invalid_argument);
  EXPECT_THROW(DeclaringCost({{"a", 0, quadratic, 1.0}}), std::invalid_argument);
  EXPECT_THROW(DeclaringCost({{"a", 1, quadratic, -1.0}}), std::invalid_argument);
  EXPECT_THROW(DeclaringCost({{"a", 1, {NormType::kCosh, 0.0}, 1.0}}), std::invalid_argument);
  EXPECT_EQ(DeclaringCost({{"a", 3, quadratic, 1.0}, {"b", 2, quadratic, 0.0}}).residual_dim(), 5);
}

}  // namespace
}  // namespace hbmpc::costs
