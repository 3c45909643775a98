#pragma once
// Box-constrained quadratic programme for iLQG's control update:
//   minimise ½ xᵀHx + gᵀx  subject to  lo ≤ x ≤ hi (elementwise; bounds may be ±inf),
// solved by projected Newton (Tassa, Mansard, Todorov 2014, "Control-limited differential dynamic
// programming"). Besides x the backward pass needs which rows are clamped (their feedback gains
// are zero) and a Cholesky factor of H on the free rows (the free rows' gains are −H_ff⁻¹ Q_ux).

#include <Eigen/Core>
#include <cstddef>
#include <span>
#include <string_view>
#include <vector>

namespace hbmpc::mpc_server::ilqg {

struct BoxQpOptions {
  int max_iterations = 100;
  double min_gradient = 1e-8;              // on the free entries, absolute (2-norm)
  double min_relative_improvement = 1e-8;  // of the objective per iteration
  double armijo = 0.1;                     // accepted decrease / predicted decrease
  double backtrack = 0.5;                  // step factor per line-search trial
  double min_step = 1e-22;                 // line search gives up below this step
};

enum class BoxQpStatus {
  // Converged:
  kNewtonPoint,       // no finite bounds: x = −H⁻¹g
  kAllClamped,        // every entry sits at a bound with the gradient pushing outwards
  kSmallGradient,     // free gradient below min_gradient
  kSmallImprovement,  // objective improved by less than min_relative_improvement
  // Stopped early; x is feasible, at least as good as the warm start, and the factor matches
  // the reported free set:
  kMaxIterations,
  kLineSearchFailed,    // no acceptable step above min_step
  kNoDescentDirection,  // the Newton direction is not a descent direction (rounding only)
  // Failed; x is the last feasible iterate and no factor is available:
  kNotPositiveDefinite,  // H restricted to the free set is not positive definite
};

bool IsConverged(BoxQpStatus status);
std::string_view BoxQpStatusName(BoxQpStatus status);

// Holds the workspace for problems up to max_size, so that Solve does not allocate. Not
// thread-safe: use one per thread.
class BoxQp {
 public:
  explicit BoxQp(int max_size, BoxQpOptions options = {});

  // H: n × n symmetric; g, lo, hi: n; x: warm start in (clamped into the box), solution out. n ≤
  // max_size. Throws std::invalid_argument for mismatched sizes, non-finite H, g or warm start, NaN
  // bounds, lo > hi, lo = +inf or hi = −inf.
  BoxQpStatus Solve(const Eigen::Ref<const Eigen::MatrixXd>& H,
                    const Eigen::Ref<const Eigen::VectorXd>& g,
                    const Eigen::Ref<const Eigen::VectorXd>& lo,
                    const Eigen::Ref<const Eigen::VectorXd>& hi, Eigen::Ref<Eigen::VectorXd> x);

  // Results of the last Solve.
  BoxQpStatus status() const { return status_; }
  // Projected-Newton steps taken (the direct Newton solve of an unbounded problem counts as one).
  int iterations() const { return iterations_; }
  double objective() const { return objective_; }
  int size() const { return size_; }
  // Rows at a bound with the gradient pushing outwards, and rows with lo == hi. Ascending.
  std::span<const int> clamped_rows() const { return {clamped_indices_.data(), num_clamped_}; }
  std::span<const int> free_rows() const {
    return {free_indices_.data(), static_cast<std::size_t>(num_free_)};
  }
  bool IsClamped(int i) const { return is_clamped_[i] != 0; }
  int num_free() const { return static_cast<int>(num_free_); }

  // Lower-triangular L (num_free × num_free, zero above the diagonal) with L Lᵀ = H restricted to
  // free_rows() in that order. Valid unless status() is kNotPositiveDefinite.
  Eigen::Block<const Eigen::MatrixXd> free_factor() const {
    return factor_.topLeftCorner(num_free_, num_free_);
  }
  // rhs ← H_ff⁻¹ rhs in place; rhs has num_free() rows (e.g. Q_ux gathered on the free rows).
  void SolveFree(Eigen::Ref<Eigen::MatrixXd> rhs) const;

 private:
  void Validate(const Eigen::Ref<const Eigen::MatrixXd>& H,
                const Eigen::Ref<const Eigen::VectorXd>& g,
                const Eigen::Ref<const Eigen::VectorXd>& lo,
                const Eigen::Ref<const Eigen::VectorXd>& hi,
                const Eigen::Ref<Eigen::VectorXd>& x) const;
  // ½ vᵀHv + gᵀv, using product_ as scratch.
  double Objective(const Eigen::Ref<const Eigen::MatrixXd>& H,
                   const Eigen::Ref<const Eigen::VectorXd>& g,
                   const Eigen::Ref<const Eigen::VectorXd>& v);
  // Splits the rows into clamped and free at x_ given gradient_; true if the split changed.
  bool UpdateClamped(const Eigen::Ref<const Eigen::VectorXd>& lo,
                     const Eigen::Ref<const Eigen::VectorXd>& hi);
  // Cholesky of H on the free rows into factor_; false if a pivot is not positive.
  bool FactorFree(const Eigen::Ref<const Eigen::MatrixXd>& H);

  int max_size_;
  BoxQpOptions options_;

  // Results.
  BoxQpStatus status_ = BoxQpStatus::kNewtonPoint;
  int iterations_ = 0;
  double objective_ = 0.0;
  int size_ = 0;
  Eigen::Index num_free_ = 0;
  std::size_t num_clamped_ = 0;
  std::vector<int> free_indices_;
  std::vector<int> clamped_indices_;
  std::vector<unsigned char> is_clamped_;
  Eigen::MatrixXd factor_;

  // Workspace, all max_size long; only the first n entries are used.
  Eigen::VectorXd x_;          // current iterate
  Eigen::VectorXd candidate_;  // line-search trial point
  Eigen::VectorXd gradient_;   // g + Hx
  Eigen::VectorXd product_;    // H·(something)
  Eigen::VectorXd search_;     // Newton direction
  Eigen::VectorXd free_work_;  // values gathered on the free rows
};

}  // namespace hbmpc::mpc_server::ilqg
