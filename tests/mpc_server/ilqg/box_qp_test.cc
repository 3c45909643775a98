#include "mpc_server/ilqg/box_qp.h"

#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "random/rng.h"
#include "tests/support/allocation_counter.h"

namespace hbmpc::mpc_server::ilqg {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;

constexpr double kInf = std::numeric_limits<double>::infinity();

double Objective(const MatrixXd& H, const VectorXd& g, const VectorXd& x) {
  return 0.5 * x.dot(H * x) + g.dot(x);
}

// The reference solution: for every assignment of each row to {free, at lower, at upper}, solve
// the KKT system on the free rows and keep the feasible points whose multipliers have the right
// sign (gradient ≥ 0 at a lower bound, ≤ 0 at an upper one); the lowest objective wins. For H
// positive definite exactly one point satisfies KKT, so "lowest" only breaks rounding ties.
struct Enumerated {
  VectorXd x;
  std::vector<int> row_state;  // 0 free, 1 at lower, 2 at upper
  bool found = false;
};

Enumerated Enumerate(const MatrixXd& H, const VectorXd& g, const VectorXd& lo, const VectorXd& hi) {
  const int n = static_cast<int>(g.size());
  int total = 1;
  for (int i = 0; i < n; ++i) total *= 3;
  Enumerated best;
  double best_value = kInf;
  std::vector<int> state(n);
  for (int code = 0; code < total; ++code) {
    bool possible = true;
    for (int i = 0, c = code; i < n; ++i, c /= 3) {
      state[i] = c % 3;
      if (state[i] == 1 && lo[i] == -kInf) possible = false;
      if (state[i] == 2 && hi[i] == kInf) possible = false;
      if (lo[i] == hi[i] && state[i] != 1) possible = false;  // fixed rows: one assignment
    }
    if (!possible) continue;
    std::vector<int> free_rows;
    VectorXd x = VectorXd::Zero(n);
    for (int i = 0; i < n; ++i) {
      if (state[i] == 0) free_rows.push_back(i);
      if (state[i] == 1) x[i] = lo[i];
      if (state[i] == 2) x[i] = hi[i];
    }
    const int m = static_cast<int>(free_rows.size());
    if (m > 0) {
      MatrixXd H_ff(m, m);
      VectorXd rhs(m);
      const VectorXd clamped_part = H * x;
      for (int a = 0; a < m; ++a) {
        rhs[a] = -(g[free_rows[a]] + clamped_part[free_rows[a]]);
        for (int b = 0; b < m; ++b) H_ff(a, b) = H(free_rows[a], free_rows[b]);
      }
      const VectorXd x_f = H_ff.llt().solve(rhs);
      for (int a = 0; a < m; ++a) x[free_rows[a]] = x_f[a];
    }
    const VectorXd gradient = g + H * x;
    const double tol = 1e-10 * (1.0 + g.cwiseAbs().maxCoeff());
    bool kkt = true;
    for (int i = 0; i < n; ++i) {
      if (state[i] == 0 && (x[i] < lo[i] - tol || x[i] > hi[i] + tol)) kkt = false;
      if (state[i] == 1 && lo[i] != hi[i] && gradient[i] < -tol) kkt = false;
      if (state[i] == 2 && gradient[i] > tol) kkt = false;
    }
    if (!kkt) continue;
    const double value = Objective(H, g, x);
    if (value < best_value) {
      best_value = value;
      best.x = x;
      best.row_state = state;
      best.found = true;
    }
  }
  return best;
}

struct Problem {
  MatrixXd H;
  VectorXd g, lo, hi, x0;
};

Problem RandomProblem(random::Rng& rng, int n) {
  Problem p;
  MatrixXd A(n, n);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) A(i, j) = rng.Normal();
  }
  p.H = A.transpose() * A / n + 0.2 * MatrixXd::Identity(n, n);
  p.g = VectorXd(n);
  p.lo = VectorXd(n);
  p.hi = VectorXd(n);
  p.x0 = VectorXd(n);
  for (int i = 0; i < n; ++i) {
    p.g[i] = 2.0 * rng.Normal();
    p.lo[i] = -rng.Uniform(0.0, 1.5);
    p.hi[i] = rng.Uniform(0.0, 1.5);
    const double kind = rng.Uniform();
    if (kind < 0.1)
      p.lo[i] = -kInf;
    else if (kind < 0.2)
      p.hi[i] = kInf;
    else if (kind < 0.25)
      p.lo[i] = -kInf, p.hi[i] = kInf;
    else if (kind < 0.3)
      p.hi[i] = p.lo[i];
    p.x0[i] = 2.0 * rng.Normal();  // often outside the box: must be clamped
  }
  return p;
}

// What every successful solve must satisfy, given the reference.
void ExpectMatches(const BoxQp& qp, const Problem& p, const VectorXd& x, const Enumerated& ref,
                   const std::string& where) {
  ASSERT_TRUE(ref.found) << where;
  EXPECT_TRUE(IsConverged(qp.status())) << where << ": " << BoxQpStatusName(qp.status());
  EXPECT_LE((x - ref.x).cwiseAbs().maxCoeff(), 1e-8) << where;
  EXPECT_NEAR(qp.objective(), Objective(p.H, p.g, x), 1e-10) << where;
  const int n = static_cast<int>(x.size());
  for (int i = 0; i < n; ++i) {
    EXPECT_GE(x[i], p.lo[i]) << where;
    EXPECT_LE(x[i], p.hi[i]) << where;
  }
  // The clamped set: rows at a bound with a non-zero multiplier (strictly complementary, which a
  // random problem is with probability 1) and fixed rows.
  const VectorXd gradient = p.g + p.H * x;
  for (int i = 0; i < n; ++i) {
    if (p.lo[i] == p.hi[i]) {
      EXPECT_TRUE(qp.IsClamped(i)) << where << " row " << i;
    } else if (std::abs(gradient[i]) > 1e-6) {
      EXPECT_EQ(qp.IsClamped(i), ref.row_state[i] != 0) << where << " row " << i;
    }
  }
  // The factor belongs to the returned free set.
  const auto free_rows = qp.free_rows();
  const auto clamped_rows = qp.clamped_rows();
  ASSERT_EQ(static_cast<int>(free_rows.size() + clamped_rows.size()), n) << where;
  for (int i : clamped_rows) EXPECT_TRUE(qp.IsClamped(i)) << where;
  const int m = qp.num_free();
  MatrixXd H_ff(m, m);
  for (int a = 0; a < m; ++a) {
    EXPECT_FALSE(qp.IsClamped(free_rows[a])) << where;
    for (int b = 0; b < m; ++b) H_ff(a, b) = p.H(free_rows[a], free_rows[b]);
  }
  if (m == 0) return;
  const MatrixXd L = qp.free_factor();
  EXPECT_LE((L * L.transpose() - H_ff).cwiseAbs().maxCoeff(), 1e-12) << where;
  EXPECT_EQ(MatrixXd(L.triangularView<Eigen::StrictlyUpper>()).cwiseAbs().sum(), 0.0) << where;
}

TEST(BoxQpTest, MatchesExhaustiveActiveSetEnumeration) {
  random::Rng rng(31337);
  BoxQp qp(6);
  int clamped_seen = 0, free_seen = 0;
  for (int n = 1; n <= 6; ++n) {
    for (int trial = 0; trial < 300; ++trial) {
      const Problem p = RandomProblem(rng, n);
      VectorXd x = p.x0;
      qp.Solve(p.H, p.g, p.lo, p.hi, x);
      const std::string where = "n=" + std::to_string(n) + " trial=" + std::to_string(trial);
      ExpectMatches(qp, p, x, Enumerate(p.H, p.g, p.lo, p.hi), where);
      clamped_seen += static_cast<int>(qp.clamped_rows().size());
      free_seen += qp.num_free();
    }
  }
  // The random problems exercise both sides.
  EXPECT_GT(clamped_seen, 1000);
  EXPECT_GT(free_seen, 1000);
}

TEST(BoxQpTest, UnboundedProblemIsTheNewtonSolve) {
  random::Rng rng(5);
  BoxQp qp(8);
  for (int n : {1, 3, 8}) {
    Problem p = RandomProblem(rng, n);
    p.lo.setConstant(-kInf);
    p.hi.setConstant(kInf);
    VectorXd x = p.x0;
    EXPECT_EQ(qp.Solve(p.H, p.g, p.lo, p.hi, x), BoxQpStatus::kNewtonPoint);
    const VectorXd newton = p.H.ldlt().solve(-p.g);
    EXPECT_LE((x - newton).cwiseAbs().maxCoeff(), 1e-12);
    EXPECT_EQ(qp.num_free(), n);
    EXPECT_TRUE(qp.clamped_rows().empty());
    const MatrixXd L = qp.free_factor();
    EXPECT_LE((L * L.transpose() - p.H).cwiseAbs().maxCoeff(), 1e-12);

    // One far, inactive bound takes the projected-Newton loop to the same point.
    p.hi[0] = 1e6;
    x = p.x0;
    qp.Solve(p.H, p.g, p.lo, p.hi, x);
    EXPECT_TRUE(IsConverged(qp.status())) << BoxQpStatusName(qp.status());
    EXPECT_LE((x - newton).cwiseAbs().maxCoeff(), 1e-10);
  }
}

TEST(BoxQpTest, FreeSolveAppliesTheInverseOfTheFreeHessian) {
  random::Rng rng(11);
  const Problem p = RandomProblem(rng, 6);
  BoxQp qp(6);
  VectorXd x = p.x0;
  qp.Solve(p.H, p.g, p.lo, p.hi, x);
  const int m = qp.num_free();
  ASSERT_GT(m, 0);
  MatrixXd H_ff(m, m);
  for (int a = 0; a < m; ++a) {
    for (int b = 0; b < m; ++b) H_ff(a, b) = p.H(qp.free_rows()[a], qp.free_rows()[b]);
  }
  MatrixXd rhs = MatrixXd::Random(m, 4);
  MatrixXd solved = rhs;
  qp.SolveFree(solved);
  EXPECT_LE((H_ff * solved - rhs).cwiseAbs().maxCoeff(), 1e-12);
  MatrixXd wrong_rows(m + 1, 1);
  EXPECT_THROW(qp.SolveFree(wrong_rows), std::invalid_argument);
}

TEST(BoxQpTest, DegenerateProblems) {
  random::Rng rng(99);
  BoxQp qp(5);
  for (int trial = 0; trial < 50; ++trial) {
    Problem p = RandomProblem(rng, 5);
    p.lo.setConstant(-kInf);
    p.hi.setConstant(kInf);
    const VectorXd newton = p.H.ldlt().solve(-p.g);

    // Bounds exactly at the unconstrained optimum: active but with zero multiplier.
    p.hi[0] = newton[0];
    p.lo[1] = newton[1];
    p.lo[2] = newton[2] - 1.0;
    p.hi[2] = newton[2] + 1.0;
    VectorXd x = p.x0;
    qp.Solve(p.H, p.g, p.lo, p.hi, x);
    EXPECT_TRUE(IsConverged(qp.status())) << BoxQpStatusName(qp.status());
    EXPECT_LE((x - newton).cwiseAbs().maxCoeff(), 1e-8) << "trial " << trial;

    // Zero gradient rows and a box around 0 in those rows.
    Problem z = RandomProblem(rng, 5);
    z.g[1] = 0.0;
    z.g[3] = 0.0;
    z.lo[1] = 0.0;
    z.hi[1] = 1.0;
    z.lo[3] = -1.0;
    z.hi[3] = 0.0;
    x = z.x0;
    qp.Solve(z.H, z.g, z.lo, z.hi, x);
    ExpectMatches(qp, z, x, Enumerate(z.H, z.g, z.lo, z.hi), "zero rows " + std::to_string(trial));

    // Duplicate bounds lo == hi pin rows and take them out of the factor.
    Problem d = RandomProblem(rng, 5);
    d.lo[0] = d.hi[0] = 0.3;
    d.lo[4] = d.hi[4] = -0.7;
    x = d.x0;
    qp.Solve(d.H, d.g, d.lo, d.hi, x);
    ExpectMatches(qp, d, x, Enumerate(d.H, d.g, d.lo, d.hi), "fixed " + std::to_string(trial));
    EXPECT_EQ(x[0], 0.3);
    EXPECT_EQ(x[4], -0.7);
  }
  // A zero problem: already optimal at 0.
  VectorXd x = VectorXd::Zero(3);
  EXPECT_EQ(qp.Solve(MatrixXd::Identity(3, 3), VectorXd::Zero(3), VectorXd::Constant(3, -1.0),
                     VectorXd::Constant(3, 1.0), x),
            BoxQpStatus::kSmallGradient);
  EXPECT_EQ(qp.iterations(), 0);
  EXPECT_EQ(x, VectorXd::Zero(3));
}

TEST(BoxQpTest, WarmStartAtTheSolutionTakesAtMostOneIteration) {
  random::Rng rng(2024);
  BoxQp qp(6);
  for (int trial = 0; trial < 100; ++trial) {
    const Problem p = RandomProblem(rng, 6);
    VectorXd x = p.x0;
    qp.Solve(p.H, p.g, p.lo, p.hi, x);
    ASSERT_TRUE(IsConverged(qp.status()));
    const VectorXd solution = x;
    const std::vector<int> free_before(qp.free_rows().begin(), qp.free_rows().end());
    qp.Solve(p.H, p.g, p.lo, p.hi, x);
    EXPECT_TRUE(IsConverged(qp.status())) << BoxQpStatusName(qp.status());
    EXPECT_LE(qp.iterations(), 1) << "trial " << trial;
    EXPECT_LE((x - solution).cwiseAbs().maxCoeff(), 1e-12);
    EXPECT_EQ(std::vector<int>(qp.free_rows().begin(), qp.free_rows().end()), free_before);
  }
}

TEST(BoxQpTest, AllClampedWhenTheGradientPushesOutEverywhere) {
  BoxQp qp(3);
  const VectorXd g = (VectorXd(3) << 100.0, -100.0, 100.0).finished();
  const VectorXd lo = VectorXd::Constant(3, -1.0), hi = VectorXd::Constant(3, 2.0);
  VectorXd x = VectorXd::Zero(3);
  EXPECT_EQ(qp.Solve(MatrixXd::Identity(3, 3), g, lo, hi, x), BoxQpStatus::kAllClamped);
  EXPECT_EQ(x, (VectorXd(3) << -1.0, 2.0, -1.0).finished());
  EXPECT_EQ(qp.num_free(), 0);
  EXPECT_EQ(qp.free_factor().size(), 0);
  EXPECT_NEAR(qp.objective(), Objective(MatrixXd::Identity(3, 3), g, x), 1e-12);
}

TEST(BoxQpTest, NotPositiveDefiniteOnTheFreeSetFails) {
  BoxQp qp(2);
  const MatrixXd indefinite = (MatrixXd(2, 2) << 1.0, 0.0, 0.0, -1.0).finished();
  const VectorXd lo = VectorXd::Constant(2, -1.0), hi = VectorXd::Constant(2, 1.0);
  VectorXd x = (VectorXd(2) << 0.5, 0.2).finished();
  EXPECT_EQ(qp.Solve(indefinite, VectorXd::Zero(2), lo, hi, x), BoxQpStatus::kNotPositiveDefinite);
  EXPECT_FALSE(IsConverged(qp.status()));
  EXPECT_EQ(x, (VectorXd(2) << 0.5, 0.2).finished());  // the feasible start, untouched
  VectorXd unbounded_x = VectorXd::Zero(2);
  EXPECT_EQ(qp.Solve(indefinite, VectorXd::Ones(2), VectorXd::Constant(2, -kInf),
                     VectorXd::Constant(2, kInf), unbounded_x),
            BoxQpStatus::kNotPositiveDefinite);
  // Semidefinite is not enough either.
  VectorXd y = VectorXd::Zero(2);
  EXPECT_EQ(qp.Solve(MatrixXd::Zero(2, 2), VectorXd::Ones(2), lo, hi, y),
            BoxQpStatus::kNotPositiveDefinite);

  // Positive definite on the free set is enough: the negative-curvature row starts clamped.
  VectorXd z = (VectorXd(2) << 0.5, -1.0).finished();
  const VectorXd g = (VectorXd(2) << 0.0, 1.0).finished();
  qp.Solve(indefinite, g, lo, hi, z);
  EXPECT_TRUE(IsConverged(qp.status())) << BoxQpStatusName(qp.status());
  EXPECT_NEAR(z[0], 0.0, 1e-12);
  EXPECT_EQ(z[1], -1.0);
  EXPECT_TRUE(qp.IsClamped(1));
  // And so are fixed rows, whatever H says about them.
  VectorXd w = VectorXd::Zero(2);
  VectorXd fixed_lo = lo, fixed_hi = hi;
  fixed_lo[1] = fixed_hi[1] = 0.25;
  qp.Solve(indefinite, (VectorXd(2) << 0.5, 0.0).finished(), fixed_lo, fixed_hi, w);
  EXPECT_TRUE(IsConverged(qp.status())) << BoxQpStatusName(qp.status());
  EXPECT_NEAR(w[0], -0.5, 1e-12);
  EXPECT_EQ(w[1], 0.25);
}

TEST(BoxQpTest, IterationLimitStopsAtTheClampedWarmStart) {
  BoxQpOptions options;
  options.max_iterations = 0;
  BoxQp qp(2, options);
  VectorXd x = (VectorXd(2) << 5.0, 0.0).finished();
  EXPECT_EQ(qp.Solve(MatrixXd::Identity(2, 2), VectorXd::Ones(2), VectorXd::Constant(2, -1.0),
                     VectorXd::Constant(2, 1.0), x),
            BoxQpStatus::kMaxIterations);
  EXPECT_EQ(qp.iterations(), 0);
  EXPECT_EQ(x, (VectorXd(2) << 1.0, 0.0).finished());
}

TEST(BoxQpTest, RejectsInvalidInput) {
  BoxQp qp(2);
  const MatrixXd H = MatrixXd::Identity(2, 2);
  const VectorXd g = VectorXd::Zero(2), lo = VectorXd::Constant(2, -1.0),
                 hi = VectorXd::Constant(2, 1.0);
  VectorXd x = VectorXd::Zero(2);
  EXPECT_THROW(qp.Solve(H, g, hi, lo, x), std::invalid_argument);  // lo > hi
  VectorXd nan_g = g;
  nan_g[1] = NAN;
  EXPECT_THROW(qp.Solve(H, nan_g, lo, hi, x), std::invalid_argument);
  VectorXd big(3);
  EXPECT_THROW(qp.Solve(MatrixXd::Identity(3, 3), VectorXd::Zero(3), VectorXd::Zero(3),
                        VectorXd::Zero(3), big),
               std::invalid_argument);
  VectorXd short_x(1);
  EXPECT_THROW(qp.Solve(H, g, lo, hi, short_x), std::invalid_argument);
  EXPECT_THROW(qp.Solve(H, g, VectorXd::Constant(2, kInf), VectorXd::Constant(2, kInf), x),
               std::invalid_argument);
}

TEST(BoxQpTest, SolveDoesNotAllocate) {
  random::Rng rng(8);
  const int max = 24;
  BoxQp qp(max);
  std::vector<Problem> problems;
  for (int n : {19, 7, 19, 24, 1}) problems.push_back(RandomProblem(rng, n));
  std::vector<VectorXd> xs;
  for (const Problem& p : problems) xs.push_back(p.x0);
  MatrixXd gains(max, 50);
  int converged = 0;
  testing::CountAllocations allocations;
  for (std::size_t k = 0; k < problems.size(); ++k) {
    const Problem& p = problems[k];
    qp.Solve(p.H, p.g, p.lo, p.hi, xs[k]);
    converged += IsConverged(qp.status()) ? 1 : 0;
    qp.SolveFree(gains.topRows(qp.num_free()));
  }
  EXPECT_EQ(allocations.count(), 0);
  EXPECT_EQ(converged, static_cast<int>(problems.size()));
}

}  // namespace
}  // namespace hbmpc::mpc_server::ilqg
