#include "costs/norms.h"

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "random/rng.h"
#include "tests/support/allocation_counter.h"

namespace hbmpc::costs {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;

constexpr double kMax = std::numeric_limits<double>::max();

// Independent, deliberately naive formulas (straight from the table in mpc-port.md) to check
// values at moderate inputs, where they are accurate.
double NaiveValue(const Norm& norm, const VectorXd& r) {
  const double p = norm.p, q = norm.q;
  const double c = r.squaredNorm();
  double sum = 0.0;
  switch (norm.type) {
    case NormType::kQuadratic:
      return 0.5 * c;
    case NormType::kL22:
      return std::pow(std::pow(c, q / 2) + std::pow(p, q), 1 / q) - p;
    case NormType::kL2:
      return std::sqrt(c + p * p) - p;
    case NormType::kCosh:
      for (double x : r) sum += p * p * (std::cosh(x / p) - 1);
      return sum;
    case NormType::kPowerLoss:
      for (double x : r) sum += std::pow(std::abs(x), p);
      return sum;
    case NormType::kSmoothAbs:
      for (double x : r) sum += std::sqrt(x * x + p * p) - p;
      return sum;
    case NormType::kSmoothAbs2:
      for (double x : r) sum += std::pow(std::pow(std::abs(x), q) + std::pow(p, q), 1 / q) - p;
      return sum;
    case NormType::kRectify:
      for (double x : r) sum += p * std::log(1 + std::exp(x / p));
      return sum;
  }
  return NAN;
}

std::string Describe(const Norm& norm) {
  return std::string(NormTypeName(norm.type)) + "(p=" + std::to_string(norm.p) +
         ", q=" + std::to_string(norm.q) + ")";
}

// The length scale over which the norm's curvature changes.
double LengthScale(const Norm& norm) {
  if (norm.type == NormType::kQuadratic || norm.p == 0.0) return 1.0;
  return std::min(norm.p, 1.0);
}

double MaxAbs(const MatrixXd& m) { return m.cwiseAbs().maxCoeff(); }

struct FiniteDifferences {
  VectorXd gradient;
  MatrixXd hessian;  // of the analytic gradient, so it tests the Hessian against the gradient
};

FiniteDifferences Differentiate(const Norm& norm, const VectorXd& r, double h) {
  const Eigen::Index n = r.size();
  FiniteDifferences fd{VectorXd(n), MatrixXd(n, n)};
  VectorXd g_plus(n), g_minus(n);
  MatrixXd scratch(n, n);
  for (Eigen::Index i = 0; i < n; ++i) {
    VectorXd plus = r, minus = r;
    plus[i] += h;
    minus[i] -= h;
    fd.gradient[i] = (NormValue(norm, plus) - NormValue(norm, minus)) / (2 * h);
    NormDerivatives(norm, plus, g_plus, scratch);
    NormDerivatives(norm, minus, g_minus, scratch);
    fd.hessian.col(i) = (g_plus - g_minus) / (2 * h);
  }
  return fd;
}

std::vector<Norm> NormsUnderTest() {
  return {
      {NormType::kQuadratic},          {NormType::kL22, 0.02, 4},
      {NormType::kL22, 0.5, 2},        {NormType::kL22, 0.3, 3},
      {NormType::kL2, 0.01},           {NormType::kL2, 1.0},
      {NormType::kCosh, 0.3},          {NormType::kCosh, 1.0},
      {NormType::kPowerLoss, 0.5},     {NormType::kPowerLoss, 1.5},
      {NormType::kPowerLoss, 2.0},     {NormType::kPowerLoss, 3.0},
      {NormType::kSmoothAbs, 0.01},    {NormType::kSmoothAbs, 0.1},
      {NormType::kSmoothAbs, 1.0},     {NormType::kSmoothAbs2, 0.2, 4},
      {NormType::kSmoothAbs2, 0.5, 3}, {NormType::kSmoothAbs2, 0.1, 1.5},
      {NormType::kRectify, 0.05},      {NormType::kRectify, 1.0},
  };
}

TEST(NormsTest, DerivativesMatchCentralFiniteDifferences) {
  random::Rng rng(20240611);
  int checked = 0;
  for (const Norm& norm : NormsUnderTest()) {
    ValidateNorm(norm);
    const double scale = LengthScale(norm);
    for (int n : {1, 2, 5, 19}) {
      for (double spread : {scale, 1.0, 3.0 * scale}) {
        VectorXd r(n);
        for (int i = 0; i < n; ++i) {
          // Keep away from 0, where |x|^p with p < 2 has no second derivative.
          do r[i] = spread * rng.Normal();
          while (std::abs(r[i]) < 0.1 * scale);
        }
        const double h = 1e-5 * scale;
        VectorXd gradient(n);
        MatrixXd hessian(n, n);
        const double value = NormDerivatives(norm, r, gradient, hessian);
        const FiniteDifferences fd = Differentiate(norm, r, h);
        const std::string where =
            Describe(norm) + " n=" + std::to_string(n) + " spread=" + std::to_string(spread);
        EXPECT_NEAR(value, NaiveValue(norm, r), 1e-11 * std::max(1.0, std::abs(value))) << where;
        EXPECT_DOUBLE_EQ(value, NormValue(norm, r)) << where;
        EXPECT_LE(MaxAbs(fd.gradient - gradient), 1e-5 * MaxAbs(gradient) + 1e-9) << where;
        EXPECT_LE(MaxAbs(fd.hessian - hessian), 1e-5 * MaxAbs(hessian) + 1e-9) << where;
        EXPECT_LE(MaxAbs(hessian - hessian.transpose()), 1e-14 * MaxAbs(hessian)) << where;
        ++checked;
      }
    }
  }
  EXPECT_EQ(checked, 20 * 4 * 3);
}

TEST(NormsTest, DiagonalFastPathMatchesDenseForSeparableNorms) {
  random::Rng rng(7);
  for (const Norm& norm : NormsUnderTest()) {
    const int n = 6;
    VectorXd r(n);
    for (int i = 0; i < n; ++i) r[i] = 2.0 * rng.Normal();
    VectorXd gradient(n), diagonal_gradient(n), diagonal(n);
    MatrixXd hessian(n, n);
    const double value = NormDerivatives(norm, r, gradient, hessian);
    if (!IsSeparable(norm.type)) {
      EXPECT_THROW(NormDiagonal(norm, r, diagonal_gradient, diagonal), std::invalid_argument);
      // The dense norms really are dense: a generic r couples all entries.
      EXPECT_GT(std::abs(hessian(0, 1)), 0.0) << Describe(norm);
      continue;
    }
    EXPECT_EQ(NormDiagonal(norm, r, diagonal_gradient, diagonal), value) << Describe(norm);
    EXPECT_EQ(diagonal_gradient, gradient) << Describe(norm);
    EXPECT_EQ(diagonal, VectorXd(hessian.diagonal())) << Describe(norm);
    MatrixXd off_diagonal = hessian;
    off_diagonal.diagonal().setZero();
    EXPECT_EQ(off_diagonal.cwiseAbs().maxCoeff(), 0.0) << Describe(norm);
  }
}

TEST(NormsTest, HandWorkedValues) {
  const VectorXd r34 = (VectorXd(2) << 3, 4).finished();
  VectorXd g(2);
  MatrixXd H(2, 2);

  EXPECT_DOUBLE_EQ(NormDerivatives({NormType::kQuadratic}, r34, g, H), 12.5);
  EXPECT_EQ(g, r34);
  EXPECT_EQ(H, MatrixXd::Identity(2, 2));

  // ‖r‖ itself: gradient r/5, Hessian (I − uuᵀ)/5.
  EXPECT_DOUBLE_EQ(NormDerivatives({NormType::kL2, 0.0}, r34, g, H), 5.0);
  EXPECT_NEAR(g[0], 0.6, 1e-15);
  EXPECT_NEAR(g[1], 0.8, 1e-15);
  EXPECT_NEAR(H(0, 0), 0.64 / 5, 1e-15);
  EXPECT_NEAR(H(0, 1), -0.48 / 5, 1e-15);
  EXPECT_NEAR(H(1, 1), 0.36 / 5, 1e-15);
  EXPECT_DOUBLE_EQ(NormValue({NormType::kL2, 1.0}, r34), std::sqrt(26.0) - 1.0);

  // (625 + 1)^{1/4} − 1, and with p = 0 the Euclidean norm again.
  EXPECT_DOUBLE_EQ(NormValue({NormType::kL22, 1.0, 4.0}, r34), std::pow(626.0, 0.25) - 1.0);
  EXPECT_DOUBLE_EQ(NormValue({NormType::kL22, 0.0, 4.0}, r34), 5.0);
  // q = 2 is L2.
  EXPECT_DOUBLE_EQ(NormValue({NormType::kL22, 0.7, 2.0}, r34),
                   NormValue({NormType::kL2, 0.7}, r34));

  const VectorXd one = (VectorXd(1) << 0.3).finished();
  VectorXd g1(1);
  MatrixXd H1(1, 1);
  // p²(cosh 1 − 1), p sinh 1, cosh 1.
  EXPECT_DOUBLE_EQ(NormDerivatives({NormType::kCosh, 0.3}, one, g1, H1), 0.09 * 0.5430806348152437);
  EXPECT_DOUBLE_EQ(g1[0], 0.3 * 1.1752011936438014);
  EXPECT_DOUBLE_EQ(H1(0, 0), 1.5430806348152437);

  const VectorXd minus_two = (VectorXd(1) << -2.0).finished();
  EXPECT_DOUBLE_EQ(NormDerivatives({NormType::kPowerLoss, 3.0}, minus_two, g1, H1), 8.0);
  EXPECT_DOUBLE_EQ(g1[0], -12.0);
  EXPECT_DOUBLE_EQ(H1(0, 0), 12.0);
  const VectorXd mixed = (VectorXd(2) << -2.0, 3.0).finished();
  EXPECT_DOUBLE_EQ(NormDerivatives({NormType::kPowerLoss, 1.0}, mixed, g, H), 5.0);
  EXPECT_EQ(g, (VectorXd(2) << -1.0, 1.0).finished());
  EXPECT_EQ(H, MatrixXd::Zero(2, 2));

  // sqrt(16 + 9) − 3 = 2 and sqrt(9 + 9) − 3; gradient x/s, Hessian p²/s³.
  EXPECT_DOUBLE_EQ(NormDerivatives({NormType::kSmoothAbs, 3.0}, r34, g, H),
                   std::sqrt(18.0) - 3.0 + 2.0);
  EXPECT_DOUBLE_EQ(g[1], 0.8);
  EXPECT_DOUBLE_EQ(H(1, 1), 9.0 / 125.0);
  EXPECT_DOUBLE_EQ(NormValue({NormType::kSmoothAbs, 0.0}, mixed), 5.0);

  // (3^2 + 4^2)^{1/2} − 4 = 1; (2^4 + 0)^{1/4} = 2.
  EXPECT_DOUBLE_EQ(NormValue({NormType::kSmoothAbs2, 4.0, 2.0}, (VectorXd(1) << 3).finished()),
                   1.0);
  EXPECT_DOUBLE_EQ(NormValue({NormType::kSmoothAbs2, 0.0, 4.0}, minus_two), 2.0);

  // p log 2 at 0, slope ½, curvature ¼/p.
  const VectorXd zero = VectorXd::Zero(1);
  EXPECT_DOUBLE_EQ(NormDerivatives({NormType::kRectify, 2.0}, zero, g1, H1), 2.0 * std::log(2.0));
  EXPECT_DOUBLE_EQ(g1[0], 0.5);
  EXPECT_DOUBLE_EQ(H1(0, 0), 0.125);
}

TEST(NormsTest, ZeroResidualFollowsTheDocumentedConventions) {
  const VectorXd zero = VectorXd::Zero(3);
  VectorXd g(3);
  MatrixXd H(3, 3);
  struct Case {
    Norm norm;
    double curvature;  // expected H = curvature · I
  };
  const Case cases[] = {
      {{NormType::kL2, 0.01}, 100.0},
      {{NormType::kL2, 0.0}, 0.0},
      {{NormType::kL22, 0.5, 2.0}, 2.0},
      {{NormType::kL22, 0.02, 4.0}, 0.0},
      {{NormType::kL22, 0.02, 1.5}, 0.0},
      {{NormType::kSmoothAbs, 0.1}, 10.0},
      {{NormType::kSmoothAbs, 0.0}, 0.0},
      {{NormType::kSmoothAbs2, 0.2, 4.0}, 0.0},
      {{NormType::kSmoothAbs2, 0.5, 2.0}, 2.0},
      {{NormType::kPowerLoss, 0.5}, 0.0},
      {{NormType::kPowerLoss, 1.0}, 0.0},
      {{NormType::kPowerLoss, 1.5}, 0.0},
      {{NormType::kPowerLoss, 2.0}, 2.0},
      {{NormType::kPowerLoss, 3.0}, 0.0},
      {{NormType::kCosh, 0.3}, 1.0},
  };
  for (const Case& c : cases) {
    EXPECT_EQ(NormDerivatives(c.norm, zero, g, H), 0.0) << Describe(c.norm);
    EXPECT_EQ(g, VectorXd::Zero(3)) << Describe(c.norm);
    EXPECT_EQ(H, c.curvature * MatrixXd::Identity(3, 3)) << Describe(c.norm);
  }
}

TEST(NormsTest, TinyResidualsKeepTheirLeadingOrderTerm) {
  // The naive formulas cancel to exactly 0 here.
  const VectorXd tiny = (VectorXd(2) << 6e-11, 8e-11).finished();  // ‖r‖ = 1e-10
  EXPECT_EQ(NaiveValue({NormType::kL2, 0.01}, tiny), 0.0);
  EXPECT_NEAR(NormValue({NormType::kL2, 0.01}, tiny), 1e-20 / 0.02, 1e-9 * 5e-19);
  // (ρ⁴ + p⁴)^{1/4} − p ≈ ρ⁴ / (4p³).
  EXPECT_NEAR(NormValue({NormType::kL22, 0.02, 4.0}, tiny), 1e-40 / (4 * 8e-6), 1e-9 * 3.2e-36);
  const VectorXd tiny1 = (VectorXd(1) << 1e-10).finished();
  EXPECT_NEAR(NormValue({NormType::kSmoothAbs2, 0.2, 4.0}, tiny1), 1e-40 / (4 * 0.008),
              1e-9 * 3.2e-39);
  EXPECT_NEAR(NormValue({NormType::kSmoothAbs, 0.1}, tiny1), 1e-20 / 0.2, 1e-9 * 5e-20);
  EXPECT_NEAR(NormValue({NormType::kCosh, 0.3}, tiny1), 0.5e-20, 1e-9 * 0.5e-20);

  // Denormal-sized residuals still give the limiting curvature.
  VectorXd g(2);
  MatrixXd H(2, 2);
  NormDerivatives({NormType::kL2, 0.01}, VectorXd::Constant(2, 1e-310), g, H);
  EXPECT_NEAR(H(0, 0), 100.0, 1e-9);
  EXPECT_NEAR(H(0, 1), 0.0, 1e-9);
}

TEST(NormsTest, LargeInputsStayFiniteWithTheRightAsymptotics) {
  VectorXd g1(1);
  MatrixXd H1(1, 1);
  auto one = [](double x) { return (VectorXd(1) << x).finished(); };

  // cosh(720) overflows on its own, p²(cosh(x/p) − 1) ≈ ½p²e^{|x|/p} does not.
  const Norm cosh{NormType::kCosh, 1e-3};
  ASSERT_TRUE(std::isinf(std::cosh(720.0)));
  const double y = NormDerivatives(cosh, one(-0.72), g1, H1);
  EXPECT_NEAR(std::log(y), 720.0 + std::log(0.5e-6), 1e-12 * 720);
  // ½p·e^720 and ½e^720 are beyond the double range: saturated, not inf.
  EXPECT_EQ(g1[0], -kMax);
  EXPECT_EQ(H1(0, 0), kMax);
  NormDerivatives(cosh, one(0.7), g1, H1);
  EXPECT_NEAR(std::log(g1[0]), 700.0 + std::log(0.5e-3), 1e-12 * 700);
  EXPECT_NEAR(std::log(H1(0, 0)), 700.0 + std::log(0.5), 1e-12 * 700);
  EXPECT_EQ(NormDerivatives(cosh, one(5.0), g1, H1), kMax);
  EXPECT_EQ(g1[0], kMax);
  EXPECT_EQ(0.0 * NormValue(cosh, one(5.0)), 0.0);  // a zero weight still zeroes the term

  // Softplus: ≈ x far right, ≈ p e^{x/p} → 0 far left; never inf or NaN.
  const Norm rectify{NormType::kRectify, 0.05};
  EXPECT_DOUBLE_EQ(NormDerivatives(rectify, one(1000.0), g1, H1), 1000.0);
  EXPECT_EQ(g1[0], 1.0);
  EXPECT_EQ(H1(0, 0), 0.0);
  EXPECT_EQ(NormDerivatives(rectify, one(-1000.0), g1, H1), 0.0);
  EXPECT_EQ(g1[0], 0.0);
  EXPECT_EQ(H1(0, 0), 0.0);
  EXPECT_DOUBLE_EQ(NormValue({NormType::kRectify, 1.0}, one(800.0)), 800.0);
  const double e = std::exp(-20.0);  // p·log(1 + e) = p(e − e²/2 + …)
  EXPECT_NEAR(NormValue(rectify, one(-1.0)), 0.05 * (e - 0.5 * e * e), 1e-15 * 0.05 * e);

  // Squares of these overflow; the norms are ≈ |x| with unit slope.
  const VectorXd big = VectorXd::Constant(2, 1e200);
  VectorXd g(2);
  MatrixXd H(2, 2);
  EXPECT_DOUBLE_EQ(NormDerivatives({NormType::kL2, 0.01}, big, g, H), std::sqrt(2.0) * 1e200);
  EXPECT_DOUBLE_EQ(g[0], std::sqrt(0.5));
  EXPECT_TRUE(H.allFinite());
  EXPECT_NEAR(H(0, 0), 0.5 / (std::sqrt(2.0) * 1e200), 1e-210);
  EXPECT_DOUBLE_EQ(NormDerivatives({NormType::kL22, 0.02, 4.0}, big, g, H), std::sqrt(2.0) * 1e200);
  EXPECT_DOUBLE_EQ(g[1], std::sqrt(0.5));
  EXPECT_TRUE(H.allFinite());
  EXPECT_DOUBLE_EQ(NormDerivatives({NormType::kSmoothAbs, 0.1}, one(-1e300), g1, H1), 1e300);
  EXPECT_EQ(g1[0], -1.0);
  EXPECT_TRUE(std::isfinite(H1(0, 0)));
  EXPECT_DOUBLE_EQ(NormDerivatives({NormType::kSmoothAbs2, 0.2, 4.0}, one(1e100), g1, H1), 1e100);
  EXPECT_DOUBLE_EQ(g1[0], 1.0);
  EXPECT_TRUE(std::isfinite(H1(0, 0)));
  EXPECT_EQ(NormValue({NormType::kPowerLoss, 4.0}, one(1e100)), kMax);
}

TEST(NormsTest, EvaluationDoesNotAllocate) {
  const int n = 19;
  VectorXd r = VectorXd::LinSpaced(n, -2.0, 2.0);
  VectorXd g(n), diagonal(n);
  MatrixXd H(n, n);
  MatrixXd residuals(n, 3);  // the column of a bigger matrix is a valid, contiguous input
  residuals.setOnes();
  double sink = 0.0;
  const std::vector<Norm> norms = NormsUnderTest();
  testing::CountAllocations allocations;
  for (const Norm& norm : norms) {
    sink += NormValue(norm, r);
    sink += NormDerivatives(norm, residuals.col(1), g, H);
    sink += NormDerivatives(norm, r, g.head(n), H.topLeftCorner(n, n));
    if (IsSeparable(norm.type)) sink += NormDiagonal(norm, r, g, diagonal);
  }
  EXPECT_EQ(allocations.count(), 0);
  EXPECT_TRUE(std::isfinite(sink));
}

TEST(NormsTest, AllocationCounterSeesAllocations) {
  testing::CountAllocations allocations;
  VectorXd heap(100);
  heap.setZero();
  EXPECT_GE(allocations.count(), 1);
}

TEST(NormsTest, NamesIdsAndValidation) {
  const std::pair<const char*, NormType> names[] = {
      {"quadratic", NormType::kQuadratic},
      {"l22", NormType::kL22},
      {"l2", NormType::kL2},
      {"cosh", NormType::kCosh},
      {"power", NormType::kPowerLoss},
      {"smooth_abs", NormType::kSmoothAbs},
      {"smooth_abs2", NormType::kSmoothAbs2},
      {"rectify", NormType::kRectify},
  };
  for (const auto& [name, type] : names) {
    EXPECT_EQ(ParseNormType(name), type);
    EXPECT_EQ(NormTypeName(type), name);
    EXPECT_EQ(NormTypeFromId(static_cast<int>(type)), type);
  }
  EXPECT_EQ(static_cast<int>(NormType::kRectify), 8);
  EXPECT_EQ(static_cast<int>(NormType::kPowerLoss), 5);
  try {
    ParseNormType("huber");
    FAIL() << "expected an error";
  } catch (const std::invalid_argument& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find("huber"), std::string::npos);
    for (const auto& [name, type] : names) EXPECT_NE(message.find(name), std::string::npos);
  }
  EXPECT_THROW(NormTypeFromId(4), std::invalid_argument);
  EXPECT_THROW(NormTypeFromId(9), std::invalid_argument);

  EXPECT_NO_THROW(ValidateNorm({NormType::kL2, 0.0}));
  EXPECT_NO_THROW(ValidateNorm({NormType::kQuadratic, -5.0, -5.0}));
  try {
    ValidateNorm({NormType::kCosh, 0.0});
    FAIL() << "expected an error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("parameter p"), std::string::npos);
  }
  try {
    ValidateNorm({NormType::kSmoothAbs2, 0.2, 0.0});
    FAIL() << "expected an error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("parameter q"), std::string::npos);
  }
  EXPECT_THROW(ValidateNorm({NormType::kL22, -0.1, 4.0}), std::invalid_argument);
  EXPECT_THROW(ValidateNorm({NormType::kRectify, NAN}), std::invalid_argument);
  EXPECT_THROW(ValidateNorm({NormType::kPowerLoss, INFINITY}), std::invalid_argument);
}

}  // namespace
}  // namespace hbmpc::costs
