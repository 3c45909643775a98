#pragma once
// The residual norms n(r) of the stage cost c = Σ_k w_k · n_k(r_k), with the derivatives iLQG needs
// (gradient and Hessian with respect to the residual). Ids match the MJPC port's norm ids so that
// task configurations carry over.

#include <Eigen/Core>
#include <string_view>

namespace hbmpc::costs {

enum class NormType : int {
  kQuadratic = 0,   // ½ Σ r_i²
  kL22 = 1,         // (‖r‖^q + p^q)^{1/q} − p
  kL2 = 2,          // sqrt(‖r‖² + p²) − p
  kCosh = 3,        // Σ p² (cosh(r_i / p) − 1)
  kPowerLoss = 5,   // Σ |r_i|^p
  kSmoothAbs = 6,   // Σ sqrt(r_i² + p²) − p
  kSmoothAbs2 = 7,  // Σ (|r_i|^q + p^q)^{1/q} − p
  kRectify = 8,     // Σ p · log(1 + exp(r_i / p))
};

struct Norm {
  NormType type = NormType::kQuadratic;
  double p = 0.0;  // ignored by kQuadratic
  double q = 0.0;  // used by kL22 and kSmoothAbs2 only
};

// Configuration names: "quadratic", "l22", "l2", "cosh", "power", "smooth_abs", "smooth_abs2",
// "rectify". Throws std::invalid_argument listing the allowed names.
NormType ParseNormType(std::string_view name);
std::string_view NormTypeName(NormType type);
// Throws std::invalid_argument for ids that name no norm (e.g. 4).
NormType NormTypeFromId(int id);

// Number of parameters the norm reads (0, 1 for p, 2 for p and q).
int NormParameterCount(NormType type);

// Separable norms are sums over entries, so their Hessian is diagonal (see NormDiagonal).
bool IsSeparable(NormType type);

// Throws std::invalid_argument naming the parameter when it is outside the norm's domain:
// p ≥ 0 for l22, l2, smooth_abs, smooth_abs2 (0 gives the non-smooth limit); p > 0 for cosh,
// power, rectify; q > 0 for l22, smooth_abs2; all finite. The evaluation functions below do not
// check: validate once when the norm is configured.
void ValidateNorm(const Norm& norm);

// The evaluation functions write into caller-owned buffers and never allocate, provided r is
// contiguous (a VectorXd, a segment of one, or a Map); a strided expression would make Eigen copy
// it.
//
// Conventions where a derivative does not exist, chosen so that Gauss–Newton costs stay finite and
// the Hessian stays positive semidefinite for the convex norms:
// - At r = 0 the gradient is 0 (the smallest subgradient) for every norm.
// - At r = 0 the Hessian is its limit where that limit is finite (l2 and l22 with q = 2 and p > 0:
//   I/p; l22 with q > 2: 0; smooth_abs with p > 0: 1/p; smooth_abs2 likewise per entry), and 0
//   where it is unbounded (p = 0, or q < 2).
// - power at r_i = 0: value 0, gradient 0 (the true derivative for p > 1, the smallest subgradient
//   for p = 1, and a choice for p < 1 where |r|^p has a cusp), second derivative 2 for p = 2 and 0
//   otherwise (for p < 2 it is unbounded; 0 keeps the cost model finite).
// - Results that exceed the double range (cosh far outside ±700·p, power with large |r|) saturate
//   at ±DBL_MAX instead of becoming inf, so that a zero weight still gives a zero cost term.

double NormValue(const Norm& norm, const Eigen::Ref<const Eigen::VectorXd>& r);

// Value, gradient (n) and dense Hessian (n × n, fully written) at r.
double NormDerivatives(const Norm& norm, const Eigen::Ref<const Eigen::VectorXd>& r,
                       Eigen::Ref<Eigen::VectorXd> gradient, Eigen::Ref<Eigen::MatrixXd> hessian);

// Fast path for separable norms: value, gradient and the Hessian's diagonal (n). Throws
// std::invalid_argument for l2 and l22, whose Hessians are dense.
double NormDiagonal(const Norm& norm, const Eigen::Ref<const Eigen::VectorXd>& r,
                    Eigen::Ref<Eigen::VectorXd> gradient,
                    Eigen::Ref<Eigen::VectorXd> hessian_diagonal);

}  // namespace hbmpc::costs
