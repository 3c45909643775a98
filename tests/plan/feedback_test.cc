// Feedback: the reference and gain interpolation, the feedback window, and the tangent-space
// deviation of free-joint quaternions.

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "plan/evaluator.h"
#include "plan/plan.h"
#include "plan/plan_validation.h"
#include "tests/plan/test_models.h"

namespace hbmpc::plan {
namespace {

using testing::ArmModel;
using testing::FloatingModel;
using testing::ModelPtr;

void ExpectNear(const std::vector<double>& actual, const std::vector<double>& expected,
                double tolerance = 1e-12) {
  ASSERT_EQ(actual.size(), expected.size());
  for (size_t k = 0; k < actual.size(); ++k) {
    EXPECT_NEAR(actual[k], expected[k], tolerance) << "entry " << k;
  }
}

// Arm (nq = nv = 2, na = 1, ndx = 5), knots at 0, 1, 2 holding actions (0.1, 0.2, 0.3); feedback
// at the first two knots:
//   x_ref(0) = (q 0 0 | v 0 0 | a 0),  K0 = [1 0 0 0 0; 0 0 1 0 0; 0 0 0 0 1]
//   x_ref(1) = (q 1 2 | v 2 4 | a 1),  K1 = [3 0 0 0 0; 0 2 0 0 0; 0 0 0 0 3]
Plan ArmFeedbackPlan() {
  Plan plan;
  plan.interpolation = Interpolation::kZero;
  plan.nu = 3;
  plan.times = {0, 1, 2};
  plan.actions = {0.1, 0.2, 0.3, 0.1, 0.2, 0.3, 0.1, 0.2, 0.3};
  plan.num_feedback_knots = 2;
  plan.nq = 2;
  plan.nv = 2;
  plan.na = 1;
  plan.qpos_ref = {0, 0, 1, 2};
  plan.qvel_ref = {0, 0, 2, 4};
  plan.act_ref = {0, 1};
  plan.gains = {1, 0, 0, 0, 0, 0, 0, 1, 0, 0, 0, 0, 0, 0, 1,   // K0
                3, 0, 0, 0, 0, 0, 2, 0, 0, 0, 0, 0, 0, 0, 3};  // K1
  return plan;
}

class ArmFeedbackTest : public ::testing::Test {
 protected:
  std::vector<double> EvaluateAt(double t, const std::vector<double>& qpos,
                                 const std::vector<double>& qvel, const std::vector<double>& act) {
    std::vector<double> ctrl(3, -99);
    EXPECT_TRUE(evaluator_.Evaluate(plan_, t, qpos.data(), qvel.data(), act.data(), ctrl.data()));
    return ctrl;
  }

  ModelPtr model_ = ArmModel();
  PlanEvaluator evaluator_{model_.get()};
  Plan plan_ = ArmFeedbackPlan();
};

TEST_F(ArmFeedbackTest, TestPlanIsValid) { EXPECT_TRUE(ValidatePlan(plan_, model_.get()).ok()); }

// t = 0.5: x_ref = (0.5 1 | 1 2 | 0.5), K = [2 0 0 0 0; 0 1 0.5 0 0; 0 0 0 0 2].
// x = (0.6 0.7 | 1.5 2 | 0) → dx = (0.1 -0.3 | 0.5 0 | -0.5)
// ctrl = (0.1 + 0.2, 0.2 - 0.3 + 0.25, 0.3 - 1) = (0.3, 0.15, -0.7).
TEST_F(ArmFeedbackTest, InterpolatesReferenceAndGainsBetweenFeedbackKnots) {
  ExpectNear(EvaluateAt(0.5, {0.6, 0.7}, {1.5, 2}, {0}), {0.3, 0.15, -0.7});
}

// t = 1 is the last feedback knot: x_ref(1), K1. dx = (-0.4 -1.3 | -0.5 -2 | -1)
// ctrl = (0.1 - 1.2, 0.2 - 2.6 → clamped to -2, 0.3 - 3).
TEST_F(ArmFeedbackTest, LastFeedbackKnotUsesItsGainsAndClamps) {
  ExpectNear(EvaluateAt(1, {0.6, 0.7}, {1.5, 2}, {0}), {-1.1, -2, -2.7});
}

TEST_F(ArmFeedbackTest, NoFeedbackPastTheFeedbackKnots) {
  ExpectNear(EvaluateAt(1.0001, {0.6, 0.7}, {1.5, 2}, {0}), {0.1, 0.2, 0.3});
  ExpectNear(EvaluateAt(2, {0.6, 0.7}, {1.5, 2}, {0}), {0.1, 0.2, 0.3});
}

// A plan that outlives its feedback knots (planners send gains only for the knots the sim is
// expected to reach) stays valid to its last knot and says it is feed-forward there: FeedbackAt
// agrees with what Evaluate did, for F = 0, 1, 2 and 3, before, on and between the knots.
TEST_F(ArmFeedbackTest, FeedbackAtTellsWhereEvaluateAddsFeedback) {
  const std::vector<double> qpos = {0.6, 0.7}, qvel = {1.5, 2}, act = {0};
  Plan full = ArmFeedbackPlan();
  full.num_feedback_knots = 3;
  full.qpos_ref.insert(full.qpos_ref.end(), {1, 2});
  full.qvel_ref.insert(full.qvel_ref.end(), {2, 4});
  full.act_ref.push_back(1);
  full.gains.insert(full.gains.end(), full.gains.begin() + 15, full.gains.end());
  for (int f = 0; f <= 3; ++f) {
    plan_ = full;
    plan_.num_feedback_knots = f;
    plan_.qpos_ref.resize(2 * f);
    plan_.qvel_ref.resize(2 * f);
    plan_.act_ref.resize(f);
    plan_.gains.resize(15 * f);
    ASSERT_TRUE(ValidatePlan(plan_, model_.get()).ok());
    for (double t : {-0.5, 0.0, 0.5, 0.999, 1.0, 1.0001, 1.5, 2.0}) {
      const std::vector<double> ctrl = EvaluateAt(t, qpos, qvel, act);
      const bool feedforward = ctrl == std::vector<double>{0.1, 0.2, 0.3};
      EXPECT_EQ(plan_.FeedbackAt(t), !feedforward) << "F = " << f << ", t = " << t;
    }
  }
  plan_.num_feedback_knots = 2;
  EXPECT_TRUE(plan_.FeedbackAt(1.0));
  EXPECT_FALSE(plan_.FeedbackAt(1.0001));
}

// Gains at fewer knots than the references: past the last gain knot its gain is held against the
// reference, which goes on. References at knots 0, 1, 2 with x_ref(2) = (q 2 4 | v 4 8 | a 2);
// gains at knots 0 and 1. At t = 1.5:
//   x_ref = (1.5 3 | 3 6 | 1.5),  K = K1 = [3 0 0 0 0; 0 2 0 0 0; 0 0 0 0 3]
//   x = (2 3 | 3 6 | 2)  →  dx = (0.5 0 | 0 0 | 0.5),  K1·dx = (1.5, 0, 1.5)
//   ctrl = (1.6, 0.2, 1.8).
// Before the last gain knot nothing changes, and the plan equals one that repeats K1 at knot 2,
// bit for bit.
TEST_F(ArmFeedbackTest, PastTheLastGainKnotItsGainIsHeldAgainstTheMovingReference) {
  plan_.num_feedback_knots = 3;
  plan_.qpos_ref.insert(plan_.qpos_ref.end(), {2, 4});
  plan_.qvel_ref.insert(plan_.qvel_ref.end(), {4, 8});
  plan_.act_ref.push_back(2);
  ASSERT_EQ(plan_.NumGainKnots(), 2);
  ASSERT_TRUE(ValidatePlan(plan_, model_.get()).ok());
  ExpectNear(EvaluateAt(1.5, {2, 3}, {3, 6}, {2}), {1.6, 0.2, 1.8});
  ExpectNear(EvaluateAt(0.5, {0.6, 0.7}, {1.5, 2}, {0}), {0.3, 0.15, -0.7});  // as with F = 2

  Plan repeated = plan_;
  repeated.gains.insert(repeated.gains.end(), plan_.gains.begin() + 15, plan_.gains.end());
  ASSERT_EQ(repeated.NumGainKnots(), 3);
  const std::vector<double> qpos = {0.6, 0.7}, qvel = {1.5, 2}, act = {0};
  for (double t : {-0.5, 0.0, 0.5, 1.0, 1.25, 1.999, 2.0}) {
    std::vector<double> held(3), copied(3);
    ASSERT_TRUE(evaluator_.Evaluate(plan_, t, qpos.data(), qvel.data(), act.data(), held.data()));
    ASSERT_TRUE(
        evaluator_.Evaluate(repeated, t, qpos.data(), qvel.data(), act.data(), copied.data()));
    EXPECT_EQ(held, copied) << "t = " << t;
  }
}

// Gains must come in whole knots, at least one and at most one per feedback knot.
TEST_F(ArmFeedbackTest, GainsInWholeKnotsWithinTheFeedbackKnots) {
  Plan plan = plan_;
  plan.gains.pop_back();
  EXPECT_EQ(ValidatePlan(plan, model_.get()).rejection, PlanRejection::kWrongSize);
  plan = plan_;
  plan.gains.insert(plan.gains.end(), plan_.gains.begin(), plan_.gains.begin() + 15);  // 3 > F
  EXPECT_EQ(ValidatePlan(plan, model_.get()).rejection, PlanRejection::kWrongSize);
  plan = plan_;
  plan.gains.clear();  // references without gains
  EXPECT_EQ(ValidatePlan(plan, model_.get()).rejection, PlanRejection::kWrongSize);
  plan.num_feedback_knots = 0;
  plan.qpos_ref.clear();
  plan.qvel_ref.clear();
  plan.act_ref.clear();
  EXPECT_TRUE(ValidatePlan(plan, model_.get()).ok());
}

// Before t_0 knot 0 holds: dx = (0.6 0.7 | 1.5 2 | 0), K0·dx = (0.6, 1.5, 0).
TEST_F(ArmFeedbackTest, BeforeTheFirstKnotUsesTheFirstFeedbackKnot) {
  ExpectNear(EvaluateAt(-1, {0.6, 0.7}, {1.5, 2}, {0}), {0.7, 1.7, 0.3});
}

TEST_F(ArmFeedbackTest, AtTheReferenceStateCtrlIsTheAction) {
  ExpectNear(EvaluateAt(0.25, {0.25, 0.5}, {0.5, 1}, {0.25}), {0.1, 0.2, 0.3});
  ExpectNear(EvaluateAt(1, {1, 2}, {2, 4}, {1}), {0.1, 0.2, 0.3});
}

// F == 1: knot 0's reference and gains hold on [t_0, t_1), then feedforward only.
TEST_F(ArmFeedbackTest, OneFeedbackKnotHoldsUntilTheSecondKnot) {
  plan_.num_feedback_knots = 1;
  plan_.qpos_ref.resize(2);
  plan_.qvel_ref.resize(2);
  plan_.act_ref.resize(1);
  plan_.gains.resize(15);
  ASSERT_TRUE(ValidatePlan(plan_, model_.get()).ok());
  ExpectNear(EvaluateAt(0.9, {0.6, 0.7}, {1.5, 2}, {0}), {0.7, 1.7, 0.3});
  ExpectNear(EvaluateAt(1, {0.6, 0.7}, {1.5, 2}, {0}), {0.1, 0.2, 0.3});
}

TEST_F(ArmFeedbackTest, OneKnotPlanWithFeedback) {
  plan_.times = {0};
  plan_.actions.resize(3);
  plan_.num_feedback_knots = 1;
  plan_.qpos_ref.resize(2);
  plan_.qvel_ref.resize(2);
  plan_.act_ref.resize(1);
  plan_.gains.resize(15);
  ASSERT_TRUE(ValidatePlan(plan_, model_.get()).ok());
  ExpectNear(EvaluateAt(0, {0.6, 0.7}, {1.5, 2}, {0}), {0.7, 1.7, 0.3});
}

// Floating box: qpos = (pos 3, quat 4, hinge 1), dq = (linear 3 world, angular 3 body, hinge 1).
// The one gain row reads dq: 7·dx + 1·wx + 10·wy + 100·wz + 1000·hinge.
class FloatingFeedbackTest : public ::testing::Test {
 protected:
  static constexpr int kNdx = 14;

  Plan OneKnotPlan(const std::vector<double>& qpos_ref) {
    Plan plan;
    plan.nu = 1;
    plan.times = {0, 1};
    plan.actions = {0.5, 0.5};
    plan.num_feedback_knots = 1;
    plan.nq = 8;
    plan.nv = 7;
    plan.qpos_ref = qpos_ref;
    plan.qvel_ref.assign(7, 0);
    plan.gains.assign(kNdx, 0);
    plan.gains[0] = 7;
    plan.gains[3] = 1;
    plan.gains[4] = 10;
    plan.gains[5] = 100;
    plan.gains[6] = 1000;
    return plan;
  }

  double EvaluateAt(const Plan& plan, double t, const std::vector<double>& qpos) {
    EXPECT_TRUE(ValidatePlan(plan, model_.get()).ok());
    const std::vector<double> qvel(7, 0);
    double ctrl = -99;
    EXPECT_TRUE(evaluator_.Evaluate(plan, t, qpos.data(), qvel.data(), nullptr, &ctrl));
    return ctrl;
  }

  ModelPtr model_ = FloatingModel();
  PlanEvaluator evaluator_{model_.get()};
};

// Reference: rotated +90° about world x. State: the reference turned a further 0.2 rad about its
// own z axis, and moved 0.1 m along world x. In the body frame that is wz = 0.2 (in the world it
// would be about -y, which the gains would weigh as -2).
TEST_F(FloatingFeedbackTest, RotatedQposGivesBodyFrameAngularDeviation) {
  const double c = std::sqrt(0.5);
  const std::vector<double> qpos_ref = {0, 0, 1, c, c, 0, 0, 0.3};
  // (c, c, 0, 0) ⊗ (cos 0.1, 0, 0, sin 0.1)
  const double c1 = std::cos(0.1), s1 = std::sin(0.1);
  const std::vector<double> qpos = {0.1, 0, 1, c * c1, c * c1, -c * s1, c * s1, 0.3};
  EXPECT_NEAR(EvaluateAt(OneKnotPlan(qpos_ref), 0, qpos), 0.5 + 7 * 0.1 + 100 * 0.2, 1e-9);
}

TEST_F(FloatingFeedbackTest, HingeDeviationOnFloatingModel) {
  const std::vector<double> qpos_ref = {0, 0, 1, 1, 0, 0, 0, 0.3};
  const std::vector<double> qpos = {0, 0, 1, 1, 0, 0, 0, 0.35};
  EXPECT_NEAR(EvaluateAt(OneKnotPlan(qpos_ref), 0, qpos), 0.5 + 1000 * 0.05, 1e-9);
}

// Two feedback knots: identity and a 0.4 rad turn about z. Halfway, the renormalised blend is the
// 0.2 rad turn (nlerp is exact at the midpoint), so that state has no deviation and the identity
// has wz = -0.2. A reference stored as −q (same rotation) must give the same answers. (The
// renormalisation itself cannot be seen in ctrl: mj_differentiatePos is invariant to quaternion
// scale.)
TEST_F(FloatingFeedbackTest, InterpolatedQuaternionTakesTheShorterArc) {
  for (double sign : {1.0, -1.0}) {
    Plan plan = OneKnotPlan({0, 0, 1, 1, 0, 0, 0, 0});
    plan.num_feedback_knots = 2;
    plan.qpos_ref.insert(plan.qpos_ref.end(),
                         {0, 0, 1, sign * std::cos(0.2), 0, 0, sign * std::sin(0.2), 0});
    plan.qvel_ref.assign(14, 0);
    plan.gains.insert(plan.gains.end(), plan.gains.begin(), plan.gains.end());
    const std::vector<double> halfway = {0, 0, 1, std::cos(0.1), 0, 0, std::sin(0.1), 0};
    const std::vector<double> identity = {0, 0, 1, 1, 0, 0, 0, 0};
    EXPECT_NEAR(EvaluateAt(plan, 0.5, halfway), 0.5, 1e-9) << "sign " << sign;
    EXPECT_NEAR(EvaluateAt(plan, 0.5, identity), 0.5 - 100 * 0.2, 1e-9) << "sign " << sign;
  }
}

}  // namespace
}  // namespace hbmpc::plan
