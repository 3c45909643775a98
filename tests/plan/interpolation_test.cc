// Feedforward evaluation: knot search, the three interpolations, the plan's time domain.

#include <gtest/gtest.h>

#include <cmath>
#include <utility>
#include <vector>

#include "plan/evaluator.h"
#include "plan/plan.h"
#include "plan/plan_validation.h"
#include "tests/plan/test_models.h"

namespace hbmpc::plan {
namespace {

using testing::ArmModel;
using testing::ModelPtr;

// Knots at t = 0, 1, 3; actuator 0: 0, 1, 0; actuator 1: 0, -1, 1; actuator 2: constant 2.
// All values inside the ctrlranges, so clamping plays no part here.
Plan ThreeKnotPlan(Interpolation interpolation) {
  Plan plan;
  plan.interpolation = interpolation;
  plan.nu = 3;
  plan.times = {0, 1, 3};
  plan.actions = {0, 0,  2,  //
                  1, -1, 2,  //
                  0, 1,  2};
  return plan;
}

std::vector<double> EvaluateAt(PlanEvaluator& evaluator, const Plan& plan, double t) {
  std::vector<double> ctrl(plan.nu, -99);
  EXPECT_TRUE(evaluator.Evaluate(plan, t, nullptr, nullptr, nullptr, ctrl.data())) << "t = " << t;
  return ctrl;
}

void ExpectNear(const std::vector<double>& actual, const std::vector<double>& expected,
                double tolerance = 1e-12) {
  ASSERT_EQ(actual.size(), expected.size());
  for (size_t k = 0; k < actual.size(); ++k) {
    EXPECT_NEAR(actual[k], expected[k], tolerance) << "entry " << k;
  }
}

class InterpolationTest : public ::testing::Test {
 protected:
  ModelPtr model_ = ArmModel();
  PlanEvaluator evaluator_{model_.get()};
};

TEST_F(InterpolationTest, TestPlanIsValid) {
  EXPECT_TRUE(ValidatePlan(ThreeKnotPlan(Interpolation::kCubic), model_.get()).ok());
}

TEST_F(InterpolationTest, ZeroOrderHoldsEachKnotUntilTheNext) {
  const Plan plan = ThreeKnotPlan(Interpolation::kZero);
  ExpectNear(EvaluateAt(evaluator_, plan, -0.5), {0, 0, 2});
  ExpectNear(EvaluateAt(evaluator_, plan, 0), {0, 0, 2});
  ExpectNear(EvaluateAt(evaluator_, plan, 0.5), {0, 0, 2});
  ExpectNear(EvaluateAt(evaluator_, plan, 0.999999), {0, 0, 2});
  ExpectNear(EvaluateAt(evaluator_, plan, 1), {1, -1, 2});
  ExpectNear(EvaluateAt(evaluator_, plan, 2.9), {1, -1, 2});
  ExpectNear(EvaluateAt(evaluator_, plan, 3), {0, 1, 2});
}

TEST_F(InterpolationTest, LinearAtKnotsAndMidpoints) {
  const Plan plan = ThreeKnotPlan(Interpolation::kLinear);
  ExpectNear(EvaluateAt(evaluator_, plan, -2), {0, 0, 2});
  ExpectNear(EvaluateAt(evaluator_, plan, 0), {0, 0, 2});
  ExpectNear(EvaluateAt(evaluator_, plan, 0.5), {0.5, -0.5, 2});
  ExpectNear(EvaluateAt(evaluator_, plan, 1), {1, -1, 2});
  ExpectNear(EvaluateAt(evaluator_, plan, 2), {0.5, 0, 2});
  ExpectNear(EvaluateAt(evaluator_, plan, 2.5), {0.25, 0.5, 2});
  ExpectNear(EvaluateAt(evaluator_, plan, 3), {0, 1, 2});
}

// Slopes: actuator 0: m = 1, 0, -0.5; actuator 1: m = -1, 1/3, 1. At a midpoint (s = 1/2) the
// Hermite basis is h00 = h01 = 1/2, h10 = 1/8, h11 = -1/8:
//   [0, 1] at 0.5: act0 = 1/8·1 + 1/2·1 = 0.625; act1 = -1/8 - 1/2 - 1/8·1/3 = -2/3.
//   [1, 3] at 2 (h = 2): act0 = 1/2 + 1/8·2·1/2 = 0.625; act1 = -1/2 + 1/8·2/3 + 1/2 - 1/8·2 =
//   -1/6.
TEST_F(InterpolationTest, CubicAtKnotsAndMidpoints) {
  const Plan plan = ThreeKnotPlan(Interpolation::kCubic);
  ExpectNear(EvaluateAt(evaluator_, plan, -1), {0, 0, 2});
  ExpectNear(EvaluateAt(evaluator_, plan, 0), {0, 0, 2});
  ExpectNear(EvaluateAt(evaluator_, plan, 0.5), {0.625, -2.0 / 3, 2});
  ExpectNear(EvaluateAt(evaluator_, plan, 1), {1, -1, 2});
  ExpectNear(EvaluateAt(evaluator_, plan, 2), {0.625, -1.0 / 6, 2});
  ExpectNear(EvaluateAt(evaluator_, plan, 3), {0, 1, 2});
}

TEST_F(InterpolationTest, PastTheLastKnotReturnsFalseAndLeavesCtrl) {
  for (Interpolation interpolation :
       {Interpolation::kZero, Interpolation::kLinear, Interpolation::kCubic}) {
    const Plan plan = ThreeKnotPlan(interpolation);
    std::vector<double> ctrl = {7, 8, 9};
    EXPECT_FALSE(evaluator_.Evaluate(plan, 3.000001, nullptr, nullptr, nullptr, ctrl.data()));
    EXPECT_FALSE(evaluator_.Evaluate(plan, 100, nullptr, nullptr, nullptr, ctrl.data()));
    EXPECT_FALSE(evaluator_.Evaluate(plan, std::nan(""), nullptr, nullptr, nullptr, ctrl.data()));
    EXPECT_EQ(ctrl, (std::vector<double>{7, 8, 9}));
  }
}

// Left and right one-sided difference quotients of actuator u's action at t.
std::pair<double, double> OneSidedSlopes(PlanEvaluator& evaluator, const Plan& plan, double t,
                                         int u) {
  const double eps = 1e-6;
  const double at = EvaluateAt(evaluator, plan, t)[u];
  const double left = (at - EvaluateAt(evaluator, plan, t - eps)[u]) / eps;
  const double right = (EvaluateAt(evaluator, plan, t + eps)[u] - at) / eps;
  return {left, right};
}

TEST_F(InterpolationTest, CubicIsC1AtInteriorKnot) {
  const Plan plan = ThreeKnotPlan(Interpolation::kCubic);
  const double expected_slope[] = {0, 1.0 / 3};
  for (int u = 0; u < 2; ++u) {
    const auto [left, right] = OneSidedSlopes(evaluator_, plan, 1, u);
    EXPECT_NEAR(left, right, 1e-4) << "actuator " << u;
    EXPECT_NEAR(left, expected_slope[u], 1e-4) << "actuator " << u;
  }
}

// Guards the C1 test above: the same difference quotients do see the kink of linear interpolation.
TEST_F(InterpolationTest, LinearHasAKinkAtInteriorKnot) {
  const Plan plan = ThreeKnotPlan(Interpolation::kLinear);
  const auto [left, right] = OneSidedSlopes(evaluator_, plan, 1, 0);
  EXPECT_NEAR(left, 1, 1e-4);
  EXPECT_NEAR(right, -0.5, 1e-4);
}

TEST_F(InterpolationTest, CubicReproducesLinearDataOnUnevenKnots) {
  Plan plan;
  plan.interpolation = Interpolation::kCubic;
  plan.nu = 3;
  plan.times = {0, 0.3, 1.0, 1.2, 2.5};
  auto line = [](double t) { return std::vector<double>{2 + 3 * t, -1 + 0.5 * t, 0.25 * t}; };
  for (double t : plan.times) {
    const std::vector<double> y = line(t);
    plan.actions.insert(plan.actions.end(), y.begin(), y.end());
  }
  for (double t = 0; t <= 2.5; t += 0.01) ExpectNear(EvaluateAt(evaluator_, plan, t), line(t));
}

TEST_F(InterpolationTest, CubicWithTwoKnotsIsLinear) {
  Plan plan;
  plan.interpolation = Interpolation::kCubic;
  plan.nu = 3;
  plan.times = {1, 3};
  plan.actions = {0, 1,  -1,  //
                  1, -1, 1};
  ExpectNear(EvaluateAt(evaluator_, plan, 1.5), {0.25, 0.5, -0.5});
  ExpectNear(EvaluateAt(evaluator_, plan, 2.5), {0.75, -0.5, 0.5});
}

TEST_F(InterpolationTest, SingleKnotIsValidUpToItsTime) {
  for (Interpolation interpolation :
       {Interpolation::kZero, Interpolation::kLinear, Interpolation::kCubic}) {
    Plan plan;
    plan.interpolation = interpolation;
    plan.nu = 3;
    plan.times = {2};
    plan.actions = {0.1, 0.2, 0.3};
    ExpectNear(EvaluateAt(evaluator_, plan, 0), {0.1, 0.2, 0.3});
    ExpectNear(EvaluateAt(evaluator_, plan, 2), {0.1, 0.2, 0.3});
    std::vector<double> ctrl(3, 5);
    EXPECT_FALSE(evaluator_.Evaluate(plan, 2.001, nullptr, nullptr, nullptr, ctrl.data()));
  }
}

// The search hint must not leak between calls: jumping around in time, and alternating plans of
// different lengths on one evaluator, gives what a fresh evaluator gives.
// (The elbow actuator, clamped to [-2, 2], stays at 0 in the long plan.)
TEST_F(InterpolationTest, SearchHintNeverChangesTheAnswer) {
  Plan long_plan;
  long_plan.interpolation = Interpolation::kZero;
  long_plan.nu = 3;
  for (int k = 0; k < 20; ++k) {
    long_plan.times.push_back(0.1 * k);
    long_plan.actions.insert(long_plan.actions.end(), {double(k), 0, -double(k)});
  }
  const Plan short_plan = ThreeKnotPlan(Interpolation::kZero);
  const double times[] = {1.85, 0.05, 1.9, 1.0, 0.95, 0.15, 0.25, 1.75, 0.0, 1.899, 1.9};
  for (double t : times) {
    PlanEvaluator fresh(model_.get());
    ExpectNear(EvaluateAt(evaluator_, long_plan, t), EvaluateAt(fresh, long_plan, t));
    ExpectNear(EvaluateAt(evaluator_, short_plan, t * 1.5), EvaluateAt(fresh, short_plan, t * 1.5));
  }
  // Knot k holds on [0.1k, 0.1(k+1)).
  ExpectNear(EvaluateAt(evaluator_, long_plan, 0.35), {3, 0, -3});
  ExpectNear(EvaluateAt(evaluator_, long_plan, 1.85), {18, 0, -18});
  ExpectNear(EvaluateAt(evaluator_, long_plan, 0.45), {4, 0, -4});
}

TEST_F(InterpolationTest, ActionsAreClampedToCtrlrangeOfLimitedActuatorsOnly) {
  Plan plan;
  plan.nu = 3;
  plan.times = {0, 1};
  plan.actions = {5,  5,  5,  //
                  -7, -7, -7};
  ExpectNear(EvaluateAt(evaluator_, plan, 0), {5, 2, 5});
  ExpectNear(EvaluateAt(evaluator_, plan, 1), {-7, -2, -7});
}

TEST_F(InterpolationTest, PlanNotFittingTheModelIsNotEvaluated) {
  Plan plan = ThreeKnotPlan(Interpolation::kZero);
  plan.nu = 2;
  std::vector<double> ctrl(3, 5);
  EXPECT_FALSE(evaluator_.Evaluate(plan, 0, nullptr, nullptr, nullptr, ctrl.data()));
  EXPECT_FALSE(evaluator_.Evaluate(Plan{}, 0, nullptr, nullptr, nullptr, ctrl.data()));
  EXPECT_EQ(ctrl, (std::vector<double>(3, 5)));
}

}  // namespace
}  // namespace hbmpc::plan
