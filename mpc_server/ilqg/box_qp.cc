#include "mpc_server/ilqg/box_qp.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace hbmpc::mpc_server::ilqg {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

void RequireSize(const char* name, Eigen::Index size, Eigen::Index n) {
  if (size != n) {
    throw std::invalid_argument(std::string("box QP: ") + name + " has size " +
                                std::to_string(size) + ", expected " + std::to_string(n));
  }
}

}  // namespace

bool IsConverged(BoxQpStatus status) {
  return status == BoxQpStatus::kNewtonPoint || status == BoxQpStatus::kAllClamped ||
         status == BoxQpStatus::kSmallGradient || status == BoxQpStatus::kSmallImprovement;
}

std::string_view BoxQpStatusName(BoxQpStatus status) {
  switch (status) {
    case BoxQpStatus::kNewtonPoint:
      return "no finite bounds: Newton point";
    case BoxQpStatus::kAllClamped:
      return "all dimensions clamped";
    case BoxQpStatus::kSmallGradient:
      return "gradient norm below tolerance";
    case BoxQpStatus::kSmallImprovement:
      return "improvement below tolerance";
    case BoxQpStatus::kMaxIterations:
      return "maximum iterations reached";
    case BoxQpStatus::kLineSearchFailed:
      return "line search found no acceptable step";
    case BoxQpStatus::kNoDescentDirection:
      return "no descent direction";
    case BoxQpStatus::kNotPositiveDefinite:
      return "Hessian not positive definite on the free set";
  }
  return "invalid";
}

BoxQp::BoxQp(int max_size, BoxQpOptions options)
    : max_size_(max_size),
      options_(options),
      free_indices_(static_cast<std::size_t>(std::max(max_size, 0))),
      clamped_indices_(static_cast<std::size_t>(std::max(max_size, 0))),
      is_clamped_(static_cast<std::size_t>(std::max(max_size, 0))),
      factor_(Eigen::MatrixXd::Zero(max_size, max_size)),
      x_(max_size),
      candidate_(max_size),
      gradient_(max_size),
      product_(max_size),
      search_(max_size),
      free_work_(max_size) {
  if (max_size < 0) throw std::invalid_argument("box QP: max_size must be >= 0");
  if (options.max_iterations < 0)
    throw std::invalid_argument("box QP: max_iterations must be >= 0");
  if (!(options.backtrack > 0.0 && options.backtrack < 1.0)) {
    throw std::invalid_argument("box QP: backtrack must be in (0, 1)");
  }
  if (!(options.armijo > 0.0 && options.armijo < 1.0)) {
    throw std::invalid_argument("box QP: armijo must be in (0, 1)");
  }
  if (!(options.min_step > 0.0)) throw std::invalid_argument("box QP: min_step must be > 0");
}

void BoxQp::Validate(const Eigen::Ref<const Eigen::MatrixXd>& H,
                     const Eigen::Ref<const Eigen::VectorXd>& g,
                     const Eigen::Ref<const Eigen::VectorXd>& lo,
                     const Eigen::Ref<const Eigen::VectorXd>& hi,
                     const Eigen::Ref<Eigen::VectorXd>& x) const {
  const Eigen::Index n = H.rows();
  if (n > max_size_) {
    throw std::invalid_argument("box QP: size " + std::to_string(n) + " exceeds max_size " +
                                std::to_string(max_size_));
  }
  RequireSize("H's columns", H.cols(), n);
  RequireSize("g", g.size(), n);
  RequireSize("lo", lo.size(), n);
  RequireSize("hi", hi.size(), n);
  RequireSize("x", x.size(), n);
  if (!H.allFinite()) throw std::invalid_argument("box QP: H has a non-finite entry");
  if (!g.allFinite()) throw std::invalid_argument("box QP: g has a non-finite entry");
  if (!x.allFinite()) throw std::invalid_argument("box QP: warm start x has a non-finite entry");
  for (Eigen::Index i = 0; i < n; ++i) {
    if (!(lo[i] <= hi[i]) || lo[i] == kInf || hi[i] == -kInf) {
      throw std::invalid_argument("box QP: bounds of row " + std::to_string(i) +
                                  " must satisfy lo <= hi, lo < inf, hi > -inf (got " +
                                  std::to_string(lo[i]) + ", " + std::to_string(hi[i]) + ")");
    }
  }
}

double BoxQp::Objective(const Eigen::Ref<const Eigen::MatrixXd>& H,
                        const Eigen::Ref<const Eigen::VectorXd>& g,
                        const Eigen::Ref<const Eigen::VectorXd>& v) {
  auto product = product_.head(v.size());
  product.noalias() = H * v;
  return v.dot(g) + 0.5 * v.dot(product);
}

bool BoxQp::UpdateClamped(const Eigen::Ref<const Eigen::VectorXd>& lo,
                          const Eigen::Ref<const Eigen::VectorXd>& hi) {
  bool changed = false;
  num_free_ = 0;
  num_clamped_ = 0;
  for (int i = 0; i < size_; ++i) {
    // Exact comparisons are intended: the projection writes the bound itself. Rows with lo == hi
    // can never move, so they are clamped whatever the gradient says.
    const bool clamped = lo[i] == hi[i] || (x_[i] == lo[i] && gradient_[i] > 0.0) ||
                         (x_[i] == hi[i] && gradient_[i] < 0.0);
    changed = changed || (is_clamped_[i] != 0) != clamped;
    is_clamped_[i] = clamped ? 1 : 0;
    if (clamped) {
      clamped_indices_[num_clamped_++] = i;
    } else {
      free_indices_[num_free_++] = i;
    }
  }
  return changed;
}

bool BoxQp::FactorFree(const Eigen::Ref<const Eigen::MatrixXd>& H) {
  const Eigen::Index m = num_free_;
  auto factor = factor_.topLeftCorner(m, m);
  for (Eigen::Index j = 0; j < m; ++j) {
    for (Eigen::Index i = j; i < m; ++i) factor(i, j) = H(free_indices_[i], free_indices_[j]);
  }
  // Right-looking Cholesky in place; the negated test also rejects a NaN pivot.
  for (Eigen::Index j = 0; j < m; ++j) {
    const double pivot = factor(j, j) - factor.row(j).head(j).squaredNorm();
    if (!(pivot > 0.0)) return false;
    const double diagonal = std::sqrt(pivot);
    factor(j, j) = diagonal;
    for (Eigen::Index i = j + 1; i < m; ++i) {
      factor(i, j) = (factor(i, j) - factor.row(i).head(j).dot(factor.row(j).head(j))) / diagonal;
    }
  }
  factor.triangularView<Eigen::StrictlyUpper>().setZero();
  return true;
}

void BoxQp::SolveFree(Eigen::Ref<Eigen::MatrixXd> rhs) const {
  if (rhs.rows() != num_free_) {
    throw std::invalid_argument("box QP: SolveFree needs " + std::to_string(num_free_) +
                                " rows, got " + std::to_string(rhs.rows()));
  }
  const auto factor = factor_.topLeftCorner(num_free_, num_free_);
  factor.triangularView<Eigen::Lower>().solveInPlace(rhs);
  factor.transpose().triangularView<Eigen::Upper>().solveInPlace(rhs);
}

BoxQpStatus BoxQp::Solve(const Eigen::Ref<const Eigen::MatrixXd>& H,
                         const Eigen::Ref<const Eigen::VectorXd>& g,
                         const Eigen::Ref<const Eigen::VectorXd>& lo,
                         const Eigen::Ref<const Eigen::VectorXd>& hi,
                         Eigen::Ref<Eigen::VectorXd> x) {
  Validate(H, g, lo, hi, x);
  const int n = static_cast<int>(H.rows());
  size_ = n;
  iterations_ = 0;
  auto current = x_.head(n);
  auto candidate = candidate_.head(n);
  auto gradient = gradient_.head(n);
  auto search = search_.head(n);
  current = x.cwiseMax(lo).cwiseMin(hi);

  const bool bounded = (lo.array() > -kInf).any() || (hi.array() < kInf).any();
  if (!bounded) {
    gradient.setZero();
    UpdateClamped(lo, hi);
    if (!FactorFree(H)) {
      status_ = BoxQpStatus::kNotPositiveDefinite;
    } else {
      auto newton = free_work_.head(n);
      newton = -g;
      SolveFree(newton);
      current = newton;
      iterations_ = 1;
      status_ = BoxQpStatus::kNewtonPoint;
    }
    objective_ = Objective(H, g, current);
    x = current;
    return status_;
  }

  // Everything below reads and writes only workspace rows [0, n).
  std::fill(is_clamped_.begin(), is_clamped_.begin() + n, 0);
  double value = Objective(H, g, current);
  double previous_value = value;
  for (int iteration = 0;; ++iteration) {
    // The clamped set and the factor are refreshed at every iterate, including the last, so
    // that what the caller reads always belongs to the returned x.
    gradient.noalias() = H * current;
    gradient += g;
    const bool changed = UpdateClamped(lo, hi);
    if (num_free_ == 0) {
      status_ = BoxQpStatus::kAllClamped;
      break;
    }
    if ((changed || iteration == 0) && !FactorFree(H)) {
      status_ = BoxQpStatus::kNotPositiveDefinite;
      break;
    }
    double free_gradient_squared = 0.0;
    for (Eigen::Index k = 0; k < num_free_; ++k) {
      free_gradient_squared += gradient[free_indices_[k]] * gradient[free_indices_[k]];
    }
    if (std::sqrt(free_gradient_squared) < options_.min_gradient) {
      status_ = BoxQpStatus::kSmallGradient;
      break;
    }
    if (iteration > 0 &&
        previous_value - value < options_.min_relative_improvement * std::abs(previous_value)) {
      status_ = BoxQpStatus::kSmallImprovement;
      break;
    }
    if (iteration == options_.max_iterations) {
      status_ = BoxQpStatus::kMaxIterations;
      break;
    }

    // Aim at the minimiser over the current face, x_f = −H_ff⁻¹(g_f + H_fc x_c), rather than at
    // x_f − H_ff⁻¹∇_f: the same point in exact arithmetic, but its rounding does not depend on x_f,
    // so a correct face is hit exactly.
    for (int i = 0; i < n; ++i) candidate[i] = is_clamped_[i] ? current[i] : 0.0;
    auto product = product_.head(n);
    product.noalias() = H * candidate;
    auto face_minimiser = free_work_.head(num_free_);
    for (Eigen::Index k = 0; k < num_free_; ++k) {
      const int i = free_indices_[k];
      face_minimiser[k] = -(g[i] + product[i]);
    }
    SolveFree(face_minimiser);
    search.setZero();
    for (Eigen::Index k = 0; k < num_free_; ++k) {
      const int i = free_indices_[k];
      search[i] = face_minimiser[k] - current[i];
    }
    const double directional = search.dot(gradient);
    if (!(directional < 0.0)) {
      status_ = BoxQpStatus::kNoDescentDirection;
      break;
    }

    // Armijo backtracking along the projected path.
    double step = 1.0;
    bool accepted = false;
    double candidate_value = value;
    while (step >= options_.min_step) {
      candidate = (current + step * search).cwiseMax(lo).cwiseMin(hi);
      candidate_value = Objective(H, g, candidate);
      if ((candidate_value - value) / (step * directional) >= options_.armijo) {
        accepted = true;
        break;
      }
      step *= options_.backtrack;
    }
    if (!accepted) {
      status_ = BoxQpStatus::kLineSearchFailed;
      break;
    }
    current = candidate;
    previous_value = value;
    value = candidate_value;
    ++iterations_;
  }
  objective_ = value;
  x = current;
  return status_;
}

}  // namespace hbmpc::mpc_server::ilqg
