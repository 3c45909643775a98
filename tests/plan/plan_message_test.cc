// plan_t conversion: round trips, and every way a received plan can be wrong.

#include "plan/plan_message.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "hbmpc_msgs/plan_t.hpp"
#include "tests/plan/test_models.h"

namespace hbmpc::plan {
namespace {

using testing::ArmModel;
using testing::FloatingModel;
using testing::ModelPtr;

constexpr int64_t kFingerprint = 0x1234abcd5678;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

// Arm (nu 3, nq 2, nv 2, na 1, ndx 5): 3 cubic knots, feedback at the first 2, gains that float
// cannot represent exactly.
Plan ArmPlan() {
  Plan plan;
  plan.interpolation = Interpolation::kCubic;
  plan.nu = 3;
  plan.times = {0.5, 0.52, 0.56};
  plan.actions = {0.1, -0.2, 0.3, 0.4, -0.5, 0.6, 0.7, -0.8, 0.9};
  plan.num_feedback_knots = 2;
  plan.nq = 2;
  plan.nv = 2;
  plan.na = 1;
  plan.qpos_ref = {0.01, 0.02, 0.03, 0.04};
  plan.qvel_ref = {-1.1, 1.2, -1.3, 1.4};
  plan.act_ref = {0.05, 0.06};
  for (int k = 0; k < 2 * 3 * 5; ++k) plan.gains.push_back(0.1 * (k + 1) - 1);
  return plan;
}

// A plan with recognisable contents, to see that rejected messages leave *out alone.
Plan Sentinel() {
  Plan plan;
  plan.interpolation = Interpolation::kLinear;
  plan.nu = 1;
  plan.times = {42};
  plan.actions = {-42};
  return plan;
}

void ExpectSamePlan(const Plan& a, const Plan& b) {
  EXPECT_EQ(a.interpolation, b.interpolation);
  EXPECT_EQ(a.nu, b.nu);
  EXPECT_EQ(a.times, b.times);
  EXPECT_EQ(a.actions, b.actions);
  EXPECT_EQ(a.num_feedback_knots, b.num_feedback_knots);
  EXPECT_EQ(a.nq, b.nq);
  EXPECT_EQ(a.nv, b.nv);
  EXPECT_EQ(a.na, b.na);
  EXPECT_EQ(a.qpos_ref, b.qpos_ref);
  EXPECT_EQ(a.qvel_ref, b.qvel_ref);
  EXPECT_EQ(a.act_ref, b.act_ref);
  EXPECT_EQ(a.gains, b.gains);
}

class PlanMessageTest : public ::testing::Test {
 protected:
  hbmpc_msgs::plan_t ValidMessage() {
    hbmpc_msgs::plan_t msg{};
    ToMessage(ArmPlan(), &msg);
    msg.model_fingerprint = kFingerprint;
    return msg;
  }

  // Applies the defect, expects the rejection (and a detail containing the given text), and checks
  // that *out was not touched.
  void ExpectRejected(const std::function<void(hbmpc_msgs::plan_t&)>& defect,
                      PlanRejection expected, const std::string& detail_contains,
                      const mjModel* m = nullptr) {
    hbmpc_msgs::plan_t msg = ValidMessage();
    defect(msg);
    Plan out = Sentinel();
    const PlanValidation validation = FromMessage(msg, m ? m : model_.get(), kFingerprint, &out);
    EXPECT_EQ(validation.rejection, expected)
        << "got " << RejectionName(validation.rejection) << ": " << validation.detail;
    EXPECT_NE(validation.detail.find(detail_contains), std::string::npos)
        << "detail '" << validation.detail << "' lacks '" << detail_contains << "'";
    ExpectSamePlan(out, Sentinel());
  }

  ModelPtr model_ = ArmModel();
};

TEST_F(PlanMessageTest, ToMessageFillsCountsConsistently) {
  const hbmpc_msgs::plan_t msg = ValidMessage();
  EXPECT_EQ(msg.interpolation, 2);
  EXPECT_EQ(msg.num_knots, 3);
  EXPECT_EQ(msg.nu, 3);
  EXPECT_EQ(msg.num_feedback_knots, 2);
  EXPECT_EQ(msg.nq, 2);
  EXPECT_EQ(msg.nv, 2);
  EXPECT_EQ(msg.na, 1);
  EXPECT_EQ(msg.ndx, 5);
  ASSERT_EQ(msg.actions.size(), 3u);
  EXPECT_EQ(msg.actions[2], (std::vector<double>{0.7, -0.8, 0.9}));
  ASSERT_EQ(msg.gains.size(), 2u);
  ASSERT_EQ(msg.gains[1].size(), 3u);
  ASSERT_EQ(msg.gains[1][2].size(), 5u);
  // Knot 1, row 2, column 4 is flat entry 1·15 + 2·5 + 4 = 29: 0.1·30 − 1.
  EXPECT_EQ(msg.gains[1][2][4], static_cast<float>(0.1 * 30 - 1));
}

TEST_F(PlanMessageTest, RoundTripThroughTheWireKeepsEverythingButGainPrecision) {
  const Plan in = ArmPlan();
  hbmpc_msgs::plan_t msg = ValidMessage();
  std::vector<uint8_t> buffer(msg.getEncodedSize());
  ASSERT_EQ(msg.encode(buffer.data(), 0, static_cast<int>(buffer.size())),
            static_cast<int>(buffer.size()));
  hbmpc_msgs::plan_t received;
  ASSERT_EQ(received.decode(buffer.data(), 0, static_cast<int>(buffer.size())),
            static_cast<int>(buffer.size()));

  Plan out;
  const PlanValidation validation = FromMessage(received, model_.get(), kFingerprint, &out);
  ASSERT_TRUE(validation.ok()) << validation.detail;

  Plan expected = in;
  int rounded = 0;
  for (double& g : expected.gains) {
    const double as_float = static_cast<float>(g);
    rounded += as_float != g;
    g = as_float;
  }
  EXPECT_GT(rounded, 0) << "the test gains should exercise the float rounding";
  ExpectSamePlan(out, expected);
}

TEST_F(PlanMessageTest, FeedforwardPlanWithoutStateSizesRoundTrips) {
  Plan in;
  in.interpolation = Interpolation::kZero;
  in.nu = 3;
  in.times = {0, 1};
  in.actions = {1, 2, 3, 4, 5, 6};
  hbmpc_msgs::plan_t msg{};
  ToMessage(in, &msg);
  msg.model_fingerprint = kFingerprint;
  EXPECT_EQ(msg.ndx, 0);
  Plan out = Sentinel();
  const PlanValidation validation = FromMessage(msg, model_.get(), kFingerprint, &out);
  ASSERT_TRUE(validation.ok()) << validation.detail;
  ExpectSamePlan(out, in);

  // Without feedback the model's own state sizes are accepted too.
  msg.nq = 2;
  msg.nv = 2;
  msg.na = 1;
  msg.ndx = 5;
  EXPECT_TRUE(FromMessage(msg, model_.get(), kFingerprint, &out).ok());
}

TEST_F(PlanMessageTest, RejectsWrongModel) {
  ExpectRejected([](auto& msg) { msg.model_fingerprint = kFingerprint + 1; },
                 PlanRejection::kWrongModel, "model_fingerprint");
}

TEST_F(PlanMessageTest, RejectsMissingKnotsOrBadFeedbackKnotCount) {
  ExpectRejected(
      [](auto& msg) {
        msg.num_knots = 0;
        msg.knot_times.clear();
        msg.actions.clear();
        msg.num_feedback_knots = 0;
        msg.qpos_ref.clear();
        msg.qvel_ref.clear();
        msg.act_ref.clear();
        msg.gains.clear();
      },
      PlanRejection::kNoKnots, "num_knots is 0");
  ExpectRejected([](auto& msg) { msg.num_knots = -3; }, PlanRejection::kNoKnots, "num_knots");
  ExpectRejected([](auto& msg) { msg.num_feedback_knots = -1; }, PlanRejection::kNoKnots,
                 "num_feedback_knots is -1");
  ExpectRejected([](auto& msg) { msg.num_feedback_knots = 4; }, PlanRejection::kNoKnots,
                 "num_feedback_knots is 4, expected 0..3");
  ExpectRejected([](auto& msg) { msg.num_gain_knots = 3; }, PlanRejection::kNoKnots,
                 "num_gain_knots is 3, expected 0..2 (num_feedback_knots)");
  ExpectRejected([](auto& msg) { msg.num_gain_knots = -1; }, PlanRejection::kNoKnots,
                 "num_gain_knots is -1");
  // References without any gain: feedback needs at least the first knot's gain.
  ExpectRejected(
      [](auto& msg) {
        msg.num_gain_knots = 0;
        msg.gains.clear();
      },
      PlanRejection::kWrongSize, "num_gain_knots in 1..2 (num_feedback_knots)");
}

// Gains at fewer knots than the references (iLQG's gain_horizon): the count goes on the wire and
// the plan comes back with exactly those gains.
TEST_F(PlanMessageTest, FewerGainKnotsThanFeedbackKnotsRoundTrip) {
  Plan in = ArmPlan();
  in.gains.resize(in.gains.size() / 2);  // knot 0's gains only
  ASSERT_EQ(in.NumGainKnots(), 1);
  hbmpc_msgs::plan_t msg{};
  ToMessage(in, &msg);
  msg.model_fingerprint = kFingerprint;
  EXPECT_EQ(msg.num_feedback_knots, 2);
  EXPECT_EQ(msg.num_gain_knots, 1);
  ASSERT_EQ(msg.gains.size(), 1u);
  Plan out;
  ASSERT_TRUE(FromMessage(msg, model_.get(), kFingerprint, &out).ok());
  EXPECT_EQ(out.num_feedback_knots, 2);
  EXPECT_EQ(out.NumGainKnots(), 1);
  EXPECT_EQ(out.qpos_ref, in.qpos_ref);
  ASSERT_EQ(out.gains.size(), in.gains.size());
  for (size_t k = 0; k < in.gains.size(); ++k) {
    EXPECT_EQ(out.gains[k], static_cast<double>(static_cast<float>(in.gains[k]))) << k;
  }
}

TEST_F(PlanMessageTest, RejectsUnknownInterpolation) {
  ExpectRejected([](auto& msg) { msg.interpolation = 3; }, PlanRejection::kBadInterpolation,
                 "interpolation is 3");
  ExpectRejected([](auto& msg) { msg.interpolation = -1; }, PlanRejection::kBadInterpolation,
                 "interpolation is -1");
}

TEST_F(PlanMessageTest, RejectsSizesThatDisagreeWithTheModel) {
  // Consistent messages for a model with other sizes.
  ExpectRejected(
      [](auto& msg) {
        msg.nu = 2;
        for (auto& row : msg.actions) row.pop_back();
        for (auto& knot : msg.gains) knot.pop_back();
      },
      PlanRejection::kWrongSize, "nu is 2, the model has 3 actuators");
  ExpectRejected(
      [](auto& msg) {
        msg.nq = 3;
        for (auto& row : msg.qpos_ref) row.push_back(0);
      },
      PlanRejection::kWrongSize, "nq is 3, the model has 2 qpos entries");
  ExpectRejected(
      [](auto& msg) {
        msg.na = 0;
        msg.ndx = 4;
        for (auto& row : msg.act_ref) row.clear();
        for (auto& knot : msg.gains) {
          for (auto& row : knot) row.pop_back();
        }
      },
      PlanRejection::kWrongSize, "na is 0, the model has 1 activations");
  ExpectRejected(
      [](auto& msg) {
        msg.num_feedback_knots = 0;
        msg.qpos_ref.clear();
        msg.qvel_ref.clear();
        msg.act_ref.clear();
        msg.num_gain_knots = 0;
        msg.gains.clear();
        msg.nv = 5;
        msg.ndx = 11;
      },
      PlanRejection::kWrongSize, "nv is 5, the model has 2 dofs");
}

TEST_F(PlanMessageTest, RejectsArrayLengthsThatDisagreeWithTheCounts) {
  ExpectRejected([](auto& msg) { msg.ndx = 4; }, PlanRejection::kWrongSize,
                 "ndx is 4, expected 2*nv + na = 5");
  ExpectRejected([](auto& msg) { msg.knot_times.pop_back(); }, PlanRejection::kWrongSize,
                 "knot_times has 2 entries, num_knots is 3");
  ExpectRejected([](auto& msg) { msg.actions.pop_back(); }, PlanRejection::kWrongSize,
                 "actions has 2 entries, num_knots is 3");
  ExpectRejected([](auto& msg) { msg.actions[1].push_back(0); }, PlanRejection::kWrongSize,
                 "actions[1] has 4 entries, nu is 3");
  ExpectRejected([](auto& msg) { msg.qpos_ref.pop_back(); }, PlanRejection::kWrongSize,
                 "qpos_ref has 1 entries, num_feedback_knots is 2");
  ExpectRejected([](auto& msg) { msg.qvel_ref[0].pop_back(); }, PlanRejection::kWrongSize,
                 "qvel_ref[0] has 1 entries, nv is 2");
  ExpectRejected([](auto& msg) { msg.act_ref[1].clear(); }, PlanRejection::kWrongSize,
                 "act_ref[1] has 0 entries, na is 1");
  ExpectRejected([](auto& msg) { msg.gains.pop_back(); }, PlanRejection::kWrongSize,
                 "gains has 1 entries, num_gain_knots is 2");
  ExpectRejected([](auto& msg) { msg.gains[1].pop_back(); }, PlanRejection::kWrongSize,
                 "gains[1] has 2 entries, nu is 3");
  ExpectRejected([](auto& msg) { msg.gains[0][2].push_back(0); }, PlanRejection::kWrongSize,
                 "gains[0][2] has 6 entries, ndx is 5");
}

TEST_F(PlanMessageTest, RejectsTimesNotStrictlyIncreasingOrNotFinite) {
  ExpectRejected([](auto& msg) { msg.knot_times[2] = msg.knot_times[1]; }, PlanRejection::kBadTimes,
                 "knot_times[2]");
  ExpectRejected([](auto& msg) { msg.knot_times[1] = 0.1; }, PlanRejection::kBadTimes,
                 "knot_times[1] is 0.10000000000000001, expected more than knot_times[0] = 0.5");
  ExpectRejected([](auto& msg) { msg.knot_times[0] = kNaN; }, PlanRejection::kBadTimes,
                 "knot_times[0] is nan");
  ExpectRejected([](auto& msg) { msg.knot_times[2] = kInf; }, PlanRejection::kBadTimes,
                 "knot_times[2] is inf");
  ExpectRejected([](auto& msg) { msg.knot_times[0] = -kInf; }, PlanRejection::kBadTimes,
                 "knot_times[0] is -inf");
}

TEST_F(PlanMessageTest, RejectsNonFiniteNumbersAnywhere) {
  ExpectRejected([](auto& msg) { msg.actions[2][1] = kNaN; }, PlanRejection::kNonFinite,
                 "actions[2][1] is nan");
  ExpectRejected([](auto& msg) { msg.actions[0][0] = -kInf; }, PlanRejection::kNonFinite,
                 "actions[0][0] is -inf");
  ExpectRejected([](auto& msg) { msg.qpos_ref[1][0] = kInf; }, PlanRejection::kNonFinite,
                 "qpos_ref[1][0] is inf");
  ExpectRejected([](auto& msg) { msg.qvel_ref[0][1] = kNaN; }, PlanRejection::kNonFinite,
                 "qvel_ref[0][1] is nan");
  ExpectRejected([](auto& msg) { msg.act_ref[1][0] = -kInf; }, PlanRejection::kNonFinite,
                 "act_ref[1][0] is -inf");
  ExpectRejected([](auto& msg) { msg.gains[1][2][3] = std::numeric_limits<float>::quiet_NaN(); },
                 PlanRejection::kNonFinite, "gains[1][2][3] is nan");
  ExpectRejected([](auto& msg) { msg.gains[0][0][4] = std::numeric_limits<float>::infinity(); },
                 PlanRejection::kNonFinite, "gains[0][0][4] is inf");
}

// A gain beyond float range becomes Inf on the wire: the receiver must refuse it.
TEST_F(PlanMessageTest, GainBeyondFloatRangeIsRejectedAfterToMessage) {
  Plan in = ArmPlan();
  in.gains[7] = 1e39;
  hbmpc_msgs::plan_t msg{};
  ToMessage(in, &msg);
  msg.model_fingerprint = kFingerprint;
  Plan out;
  EXPECT_EQ(FromMessage(msg, model_.get(), kFingerprint, &out).rejection,
            PlanRejection::kNonFinite);
}

TEST_F(PlanMessageTest, RejectsDegenerateReferenceQuaternion) {
  const ModelPtr floating = FloatingModel();
  auto floating_plan = [](hbmpc_msgs::plan_t& msg) {
    Plan plan;
    plan.nu = 1;
    plan.times = {0, 1};
    plan.actions = {0, 0};
    plan.num_feedback_knots = 2;
    plan.nq = 8;
    plan.nv = 7;
    plan.qpos_ref = {0, 0, 1, 1, 0, 0, 0, 0,   //
                     0, 0, 1, 0, 0, 0, 0, 0};  // zero quaternion at knot 1
    plan.qvel_ref.assign(14, 0);
    plan.gains.assign(28, 0);
    ToMessage(plan, &msg);
  };
  ExpectRejected(floating_plan, PlanRejection::kBadQuaternion,
                 "qpos_ref[1][3..6] (quaternion of joint 'root') has norm 0", floating.get());

  // Slightly off unit norm is accepted (the evaluator renormalises).
  hbmpc_msgs::plan_t msg{};
  floating_plan(msg);
  msg.model_fingerprint = kFingerprint;
  msg.qpos_ref[1][3] = 1.001;
  Plan out;
  const PlanValidation validation = FromMessage(msg, floating.get(), kFingerprint, &out);
  EXPECT_TRUE(validation.ok()) << validation.detail;
}

TEST(ValidatePlanTest, RejectsInconsistentPlanBuiltInProcess) {
  const ModelPtr model = ArmModel();
  Plan plan = ArmPlan();
  plan.gains.pop_back();
  PlanValidation validation = ValidatePlan(plan, model.get());
  EXPECT_EQ(validation.rejection, PlanRejection::kWrongSize);
  EXPECT_EQ(validation.detail,
            "gains has 29 entries, expected num_gain_knots*nu*ndx with num_gain_knots in 1..2 "
            "(num_feedback_knots), nu*ndx = 15");

  plan = ArmPlan();
  plan.interpolation = static_cast<Interpolation>(7);
  EXPECT_EQ(ValidatePlan(plan, model.get()).rejection, PlanRejection::kBadInterpolation);

  EXPECT_EQ(ValidatePlan(Plan{}, model.get()).rejection, PlanRejection::kNoKnots);
}

TEST(RejectionNameTest, NamesAreStableCounterSuffixes) {
  EXPECT_STREQ(RejectionName(PlanRejection::kNone), "none");
  EXPECT_STREQ(RejectionName(PlanRejection::kWrongModel), "wrong_model");
  EXPECT_STREQ(RejectionName(PlanRejection::kWrongSize), "wrong_size");
  EXPECT_STREQ(RejectionName(PlanRejection::kNoKnots), "no_knots");
  EXPECT_STREQ(RejectionName(PlanRejection::kBadTimes), "bad_times");
  EXPECT_STREQ(RejectionName(PlanRejection::kNonFinite), "non_finite");
  EXPECT_STREQ(RejectionName(PlanRejection::kBadInterpolation), "bad_interpolation");
  EXPECT_STREQ(RejectionName(PlanRejection::kBadQuaternion), "bad_quaternion");
}

}  // namespace
}  // namespace hbmpc::plan
