#include "rewards/tolerance.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <stdexcept>
#include <string>

namespace hbmpc::rewards {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

constexpr Sigmoid kAll[] = {Sigmoid::kGaussian,   Sigmoid::kHyperbolic, Sigmoid::kLongTail,
                            Sigmoid::kReciprocal, Sigmoid::kCosine,     Sigmoid::kLinear,
                            Sigmoid::kQuadratic,  Sigmoid::kTanhSquared};

bool ReachesZero(Sigmoid s) {
  return s == Sigmoid::kCosine || s == Sigmoid::kLinear || s == Sigmoid::kQuadratic;
}

std::string Name(Sigmoid s) { return std::string(SigmoidName(s)); }

TEST(ToleranceTest, EverySigmoidIsOneAtTheBoundAndValueAtMarginOneMarginAway) {
  for (Sigmoid s : kAll) {
    for (double v : {0.1, 0.5, 0.9}) {
      // Bounds [1, 2], margin 0.5: the bound itself, and half a margin... one margin outside.
      EXPECT_EQ(Tolerance(2.0, 1.0, 2.0, 0.5, s, v), 1.0) << Name(s);
      EXPECT_NEAR(Tolerance(2.5, 1.0, 2.0, 0.5, s, v), v, 1e-14) << Name(s) << " v=" << v;
      EXPECT_NEAR(Tolerance(0.5, 1.0, 2.0, 0.5, s, v), v, 1e-14) << Name(s) << " v=" << v;
      EXPECT_NEAR(SigmoidValue(0.0, s, v), 1.0, 1e-15) << Name(s);
      EXPECT_NEAR(SigmoidValue(1.0, s, v), v, 1e-14) << Name(s);
      // Inside the bounds.
      EXPECT_EQ(Tolerance(1.5, 1.0, 2.0, 0.5, s, v), 1.0) << Name(s);
      EXPECT_EQ(Tolerance(1.0, 1.0, 2.0, 0.5, s, v), 1.0) << Name(s);
      // Without a margin: a step.
      EXPECT_EQ(Tolerance(2.0 + 1e-12, 1.0, 2.0, 0.0, s, v), 0.0) << Name(s);
      EXPECT_EQ(Tolerance(-100.0, 1.0, 2.0, 0.0, s, v), 0.0) << Name(s);
      // Monotone decreasing away from the bounds, the same on both sides.
      double previous = 1.0;
      for (double d = 0.25; d <= 3.0; d += 0.25) {
        const double above = Tolerance(2.0 + 0.5 * d, 1.0, 2.0, 0.5, s, v);
        EXPECT_LE(above, previous) << Name(s) << " d=" << d;
        EXPECT_GE(above, 0.0) << Name(s);
        EXPECT_DOUBLE_EQ(above, Tolerance(1.0 - 0.5 * d, 1.0, 2.0, 0.5, s, v)) << Name(s);
        previous = above;
      }
    }
  }
}

TEST(ToleranceTest, HandWorkedPointsAtHalfAMargin) {
  // v = 0.1, d = 0.5; the closed forms use half-angle identities, not the implementation's path.
  const double d = 0.5, v = 0.1;
  // exp(−½(0.5·sqrt(−2 ln 0.1))²) = 0.1^{1/4}.
  EXPECT_NEAR(SigmoidValue(d, Sigmoid::kGaussian, v), 0.5623413251903491, 1e-15);
  // 1/cosh(a/2) with cosh a = 10: cosh(a/2) = sqrt(11/2).
  EXPECT_NEAR(SigmoidValue(d, Sigmoid::kHyperbolic, v), 1.0 / std::sqrt(5.5), 1e-15);
  // s² = 9: 1/(0.25·9 + 1).
  EXPECT_NEAR(SigmoidValue(d, Sigmoid::kLongTail, v), 1.0 / 3.25, 1e-15);
  // s = 9: 1/(4.5 + 1).
  EXPECT_NEAR(SigmoidValue(d, Sigmoid::kReciprocal, v), 1.0 / 5.5, 1e-15);
  // (1 + cos(θ/2))/2 with cos θ = −0.8: cos(θ/2) = sqrt(0.1).
  EXPECT_NEAR(SigmoidValue(d, Sigmoid::kCosine, v), (1.0 + std::sqrt(0.1)) / 2.0, 1e-15);
  EXPECT_NEAR(SigmoidValue(d, Sigmoid::kLinear, v), 0.55, 1e-15);
  EXPECT_NEAR(SigmoidValue(d, Sigmoid::kQuadratic, v), 0.775, 1e-15);
  // tanh(a/2) = tanh a / (1 + sqrt(1 − tanh² a)) with tanh a = sqrt(0.9).
  const double half = std::sqrt(0.9) / (1.0 + std::sqrt(0.1));
  EXPECT_NEAR(SigmoidValue(d, Sigmoid::kTanhSquared, v), 1.0 - half * half, 1e-15);
}

TEST(ToleranceTest, CompactSigmoidsReachZeroAndAcceptZeroValueAtMargin) {
  for (Sigmoid s : {Sigmoid::kCosine, Sigmoid::kLinear, Sigmoid::kQuadratic}) {
    EXPECT_EQ(SigmoidValue(1.0, s, 0.0), 0.0) << Name(s);
    EXPECT_EQ(SigmoidValue(7.0, s, 0.0), 0.0) << Name(s);
    EXPECT_GT(SigmoidValue(0.99, s, 0.0), 0.0) << Name(s);
    // With v = 0.5 the zero is further out: at d = 1/scale.
    EXPECT_EQ(SigmoidValue(100.0, s, 0.5), 0.0) << Name(s);
  }
  EXPECT_NEAR(SigmoidValue(0.5, Sigmoid::kCosine, 0.0), 0.5, 1e-15);
  EXPECT_NEAR(SigmoidValue(0.5, Sigmoid::kQuadratic, 0.0), 0.75, 1e-15);
  // The others only approach 0.
  for (Sigmoid s : {Sigmoid::kGaussian, Sigmoid::kHyperbolic, Sigmoid::kLongTail,
                    Sigmoid::kReciprocal, Sigmoid::kTanhSquared}) {
    EXPECT_GT(SigmoidValue(3.0, s, 0.1), 0.0) << Name(s);
  }
}

TEST(ToleranceTest, InfiniteBounds) {
  EXPECT_EQ(Tolerance(1e300, 1.65, kInf, 0.4125), 1.0);
  EXPECT_EQ(Tolerance(kInf, 1.65, kInf, 0.4125), 1.0);
  EXPECT_EQ(Tolerance(-1e300, -kInf, kInf, 0.0), 1.0);
  for (Sigmoid s : kAll) {
    const double v = ReachesZero(s) ? 0.0 : 0.1;
    EXPECT_EQ(Tolerance(-kInf, 1.65, kInf, 0.4125, s, v), 0.0) << Name(s);
    EXPECT_EQ(Tolerance(kInf, -kInf, 0.0, 1.0, s, v), 0.0) << Name(s);
  }
  EXPECT_TRUE(std::isnan(Tolerance(NAN, 0.0, 1.0, 1.0)));
}

TEST(ToleranceTest, HumanoidBenchRewardTerms) {
  // small_control for one actuator at 5 N·m: 1 − (5/10)² = 0.75, then (4 + 0.75)/5.
  const double small = Tolerance(5.0, 0.0, 0.0, 10.0, Sigmoid::kQuadratic, 0.0);
  EXPECT_DOUBLE_EQ(small, 0.75);
  EXPECT_DOUBLE_EQ((4.0 + small) / 5.0, 0.95);
  EXPECT_EQ(Tolerance(-10.0, 0.0, 0.0, 10.0, Sigmoid::kQuadratic, 0.0), 0.0);
  // standing: gaussian with v = 0.1 is 0.1^{d²}.
  EXPECT_NEAR(Tolerance(1.65 - 0.4125, 1.65, kInf, 0.4125), 0.1, 1e-14);
  EXPECT_NEAR(Tolerance(1.40, 1.65, kInf, 0.4125), std::pow(0.1, std::pow(0.25 / 0.4125, 2)),
              1e-14);
  EXPECT_EQ(Tolerance(1.7, 1.65, kInf, 0.4125), 1.0);
  // upright: torso z-axis z = −0.05 is 0.95 below 0.9, half the margin 1.9.
  EXPECT_NEAR(Tolerance(-0.05, 0.9, kInf, 1.9, Sigmoid::kLinear, 0.0), 0.5, 1e-15);
  EXPECT_EQ(Tolerance(-1.0, 0.9, kInf, 1.9, Sigmoid::kLinear, 0.0), 0.0);
  // Walk: half the target speed gives move 0.5, shaped to (5·0.5 + 1)/6.
  const double move = Tolerance(0.5, 1.0, kInf, 1.0, Sigmoid::kLinear, 0.0);
  EXPECT_DOUBLE_EQ(move, 0.5);
  EXPECT_DOUBLE_EQ((5.0 * move + 1.0) / 6.0, 3.5 / 6.0);
  // Stand dont_move: 2 m/s is one margin away.
  EXPECT_NEAR(Tolerance(-2.0, 0.0, 0.0, 2.0), 0.1, 1e-14);
}

void ExpectErrorMentions(const std::function<void()>& call, const std::string& word) {
  try {
    call();
    ADD_FAILURE() << "expected std::invalid_argument mentioning '" << word << "'";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(word), std::string::npos) << e.what();
  }
}

TEST(ToleranceTest, RejectsInvalidArgumentsNamingThem) {
  ExpectErrorMentions([] { Tolerance(0.0, 1.0, 0.0, 1.0); }, "lower bound");
  ExpectErrorMentions([] { Tolerance(0.0, NAN, 0.0, 1.0); }, "lower bound");
  ExpectErrorMentions([] { Tolerance(0.0, 0.0, 1.0, -0.1); }, "margin");
  ExpectErrorMentions([] { Tolerance(0.0, 0.0, 1.0, NAN); }, "margin");
  for (Sigmoid s : kAll) {
    ExpectErrorMentions([s] { Tolerance(3.0, 0.0, 1.0, 1.0, s, 1.0); }, "value_at_margin");
    ExpectErrorMentions([s] { Tolerance(3.0, 0.0, 1.0, 1.0, s, -0.1); }, "value_at_margin");
    if (ReachesZero(s)) {
      EXPECT_NO_THROW(Tolerance(3.0, 0.0, 1.0, 1.0, s, 0.0)) << Name(s);
    } else {
      ExpectErrorMentions([s] { Tolerance(3.0, 0.0, 1.0, 1.0, s, 0.0); }, Name(s));
    }
  }
  // Checked even without a margin (see the header).
  ExpectErrorMentions([] { Tolerance(0.5, 0.0, 1.0, 0.0, Sigmoid::kGaussian, 0.0); },
                      "value_at_margin");
}

TEST(ToleranceTest, SigmoidNames) {
  for (Sigmoid s : kAll) EXPECT_EQ(ParseSigmoid(SigmoidName(s)), s);
  EXPECT_EQ(ParseSigmoid("long_tail"), Sigmoid::kLongTail);
  EXPECT_EQ(ParseSigmoid("tanh_squared"), Sigmoid::kTanhSquared);
  ExpectErrorMentions([] { ParseSigmoid("logistic"); }, "tanh_squared");
}

}  // namespace
}  // namespace hbmpc::rewards
