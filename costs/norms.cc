#include "costs/norms.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace hbmpc::costs {
namespace {

constexpr double kMax = std::numeric_limits<double>::max();

struct NormName {
  NormType type;
  std::string_view name;
};

constexpr std::array<NormName, 8> kNormNames = {{
    {NormType::kQuadratic, "quadratic"},
    {NormType::kL22, "l22"},
    {NormType::kL2, "l2"},
    {NormType::kCosh, "cosh"},
    {NormType::kPowerLoss, "power"},
    {NormType::kSmoothAbs, "smooth_abs"},
    {NormType::kSmoothAbs2, "smooth_abs2"},
    {NormType::kRectify, "rectify"},
}};

std::string AllowedNames() {
  std::string names;
  for (const NormName& entry : kNormNames) {
    if (!names.empty()) names += ", ";
    names += entry.name;
  }
  return names;
}

// Keeps overflowing results finite (see the header): a weight of 0 must still zero the term.
double Saturate(double v) {
  if (v > kMax) return kMax;
  if (v < -kMax) return -kMax;
  return v;
}

double Sign(double x) { return x > 0.0 ? 1.0 : (x < 0.0 ? -1.0 : 0.0); }

// y(x) of a scalar norm with its first and second derivative.
struct Scalar {
  double value;
  double first;
  double second;
};

// A radial function f(ρ) of ρ = ‖r‖ ≥ 0. Its Hessian in r is tangential·(I − uuᵀ) + second·uuᵀ
// (u = r/ρ), where tangential = f'(ρ)/ρ; at ρ = 0 both are the limit (or 0, see the header).
struct Radial {
  double value;
  double first;
  double tangential;
  double second;
};

// f(ρ) = (ρ^q + p^q)^{1/q} − p, written in terms of t = (min/max)^q ≤ 1 so that neither ρ^q nor
// p^q is formed (no overflow for large ρ, no cancellation for ρ ≪ p).
Radial PowerRadial(double rho, double p, double q) {
  if (rho == 0.0) {
    const double limit = (q == 2.0 && p > 0.0) ? 1.0 / p : 0.0;
    return {0.0, 0.0, limit, limit};
  }
  if (rho < p) {
    const double ratio = rho / p;
    const double t = std::pow(ratio, q);
    const double log_w = std::log1p(t) / q;  // w = (1 + t)^{1/q} = s / p
    const double w = std::exp(log_w);
    const double first = std::pow(ratio / w, q - 1.0);
    // f'/ρ = (ρ/p)^{q−2} / (p · w^{q−1}): finite as ρ → 0 for q ≥ 2.
    const double tangential = Saturate(std::pow(ratio, q - 2.0) / (p * std::pow(w, q - 1.0)));
    return {p * std::expm1(log_w), first, tangential, Saturate((q - 1.0) * tangential / (1.0 + t))};
  }
  const double t = std::pow(p / rho, q);
  const double w = std::pow(1.0 + t, 1.0 / q);  // s / ρ
  const double first = std::pow(w, 1.0 - q);
  const double tangential = first / rho;
  return {Saturate(rho * w - p), first, tangential, (q - 1.0) * tangential * t / (1.0 + t)};
}

// sqrt(ρ² + p²) − p: the q = 2 case of PowerRadial without pow.
Radial HyperbolicRadial(double rho, double p) {
  if (rho == 0.0) {
    const double limit = p > 0.0 ? 1.0 / p : 0.0;
    return {0.0, 0.0, limit, limit};
  }
  const double s = std::hypot(rho, p);
  const double p_over_s = p / s;
  return {rho * (rho / (s + p)), rho / s, 1.0 / s, p_over_s * p_over_s / s};
}

Scalar QuadraticScalar(double x) { return {0.5 * x * x, x, 1.0}; }

Scalar CoshScalar(double x, double p) {
  const double z = x / p;
  const double a = std::abs(z);
  if (a <= 20.0) {
    // 2 sinh²(z/2) = cosh z − 1 without cancellation near 0.
    const double half = std::sinh(0.5 * z);
    return {2.0 * p * p * half * half, p * std::sinh(z), std::cosh(z)};
  }
  // e^{−a} is below 2e−9 here: drop it and stay in log space until the end so that p²·e^a is
  // representable even where e^a alone is not.
  const double log_p = std::log(p);
  const double log_half = std::log(0.5);
  return {Saturate(std::exp(a + 2.0 * log_p + log_half) - p * p),
          Sign(z) * Saturate(std::exp(a + log_p + log_half)), Saturate(std::exp(a + log_half))};
}

Scalar PowerScalar(double x, double p) {
  const double a = std::abs(x);
  if (a == 0.0) return {0.0, 0.0, p == 2.0 ? 2.0 : 0.0};
  const double second = p == 1.0 ? 0.0 : Saturate(p * (p - 1.0) * std::pow(a, p - 2.0));
  return {Saturate(std::pow(a, p)), Sign(x) * Saturate(p * std::pow(a, p - 1.0)), second};
}

Scalar SmoothAbsScalar(double x, double p) {
  const Radial radial = HyperbolicRadial(std::abs(x), p);
  return {radial.value, Sign(x) * radial.first, radial.second};
}

Scalar SmoothAbs2Scalar(double x, double p, double q) {
  const Radial radial = PowerRadial(std::abs(x), p, q);
  return {radial.value, Sign(x) * radial.first, radial.second};
}

Scalar RectifyScalar(double x, double p) {
  const double z = x / p;
  const double e = std::exp(-std::abs(z));  // in (0, 1]: no overflow for either sign
  const double sigmoid = z >= 0.0 ? 1.0 / (1.0 + e) : e / (1.0 + e);
  const double softplus = std::max(z, 0.0) + std::log1p(e);
  return {p * softplus, sigmoid, e / ((1.0 + e) * (1.0 + e)) / p};
}

Scalar EvaluateScalar(const Norm& norm, double x) {
  switch (norm.type) {
    case NormType::kCosh:
      return CoshScalar(x, norm.p);
    case NormType::kPowerLoss:
      return PowerScalar(x, norm.p);
    case NormType::kSmoothAbs:
      return SmoothAbsScalar(x, norm.p);
    case NormType::kSmoothAbs2:
      return SmoothAbs2Scalar(x, norm.p, norm.q);
    case NormType::kRectify:
      return RectifyScalar(x, norm.p);
    case NormType::kQuadratic:
    case NormType::kL22:
    case NormType::kL2:
      break;
  }
  return QuadraticScalar(x);
}

// ‖r‖ without overflow or underflow of the squares at extreme magnitudes.
double EuclideanNorm(const Eigen::Ref<const Eigen::VectorXd>& r) {
  const double largest = r.size() == 0 ? 0.0 : r.cwiseAbs().maxCoeff();
  if (largest == 0.0) return 0.0;
  if (largest > 1e-150 && largest < 1e150) return r.norm();
  return largest * (r / largest).norm();
}

Radial EvaluateRadial(const Norm& norm, double rho) {
  return norm.type == NormType::kL2 ? HyperbolicRadial(rho, norm.p)
                                    : PowerRadial(rho, norm.p, norm.q);
}

double SeparableValue(const Norm& norm, const Eigen::Ref<const Eigen::VectorXd>& r) {
  if (norm.type == NormType::kQuadratic) return Saturate(0.5 * r.squaredNorm());
  double sum = 0.0;
  for (Eigen::Index i = 0; i < r.size(); ++i) sum += EvaluateScalar(norm, r[i]).value;
  return Saturate(sum);
}

void CheckSizes(const Eigen::Ref<const Eigen::VectorXd>& r, Eigen::Index gradient_size,
                Eigen::Index hessian_rows, Eigen::Index hessian_cols) {
  if (gradient_size != r.size() || hessian_rows != r.size() || hessian_cols != r.size()) {
    throw std::invalid_argument("norm derivatives: output buffers must match the residual size " +
                                std::to_string(r.size()));
  }
}

}  // namespace

NormType ParseNormType(std::string_view name) {
  for (const NormName& entry : kNormNames) {
    if (entry.name == name) return entry.type;
  }
  throw std::invalid_argument("unknown norm '" + std::string(name) +
                              "'; allowed: " + AllowedNames());
}

std::string_view NormTypeName(NormType type) {
  for (const NormName& entry : kNormNames) {
    if (entry.type == type) return entry.name;
  }
  return "invalid";
}

NormType NormTypeFromId(int id) {
  for (const NormName& entry : kNormNames) {
    if (static_cast<int>(entry.type) == id) return entry.type;
  }
  throw std::invalid_argument("unknown norm id " + std::to_string(id) +
                              "; allowed: 0, 1, 2, 3, 5, 6, 7, 8");
}

int NormParameterCount(NormType type) {
  switch (type) {
    case NormType::kQuadratic:
      return 0;
    case NormType::kL22:
    case NormType::kSmoothAbs2:
      return 2;
    case NormType::kL2:
    case NormType::kCosh:
    case NormType::kPowerLoss:
    case NormType::kSmoothAbs:
    case NormType::kRectify:
      break;
  }
  return 1;
}

bool IsSeparable(NormType type) { return type != NormType::kL2 && type != NormType::kL22; }

void ValidateNorm(const Norm& norm) {
  const std::string prefix = "norm '" + std::string(NormTypeName(norm.type)) + "': ";
  if (NormTypeName(norm.type) == "invalid") {
    throw std::invalid_argument("unknown norm id " + std::to_string(static_cast<int>(norm.type)));
  }
  const int count = NormParameterCount(norm.type);
  if (count >= 1) {
    const bool needs_positive = norm.type == NormType::kCosh || norm.type == NormType::kPowerLoss ||
                                norm.type == NormType::kRectify;
    if (!std::isfinite(norm.p) || norm.p < 0.0 || (needs_positive && norm.p == 0.0)) {
      throw std::invalid_argument(prefix + "parameter p must be finite and " +
                                  (needs_positive ? "> 0" : ">= 0") + " (got " +
                                  std::to_string(norm.p) + ")");
    }
  }
  if (count >= 2 && (!std::isfinite(norm.q) || norm.q <= 0.0)) {
    throw std::invalid_argument(prefix + "parameter q must be finite and > 0 (got " +
                                std::to_string(norm.q) + ")");
  }
}

double NormValue(const Norm& norm, const Eigen::Ref<const Eigen::VectorXd>& r) {
  if (IsSeparable(norm.type)) return SeparableValue(norm, r);
  return EvaluateRadial(norm, EuclideanNorm(r)).value;
}

double NormDerivatives(const Norm& norm, const Eigen::Ref<const Eigen::VectorXd>& r,
                       Eigen::Ref<Eigen::VectorXd> gradient, Eigen::Ref<Eigen::MatrixXd> hessian) {
  CheckSizes(r, gradient.size(), hessian.rows(), hessian.cols());
  const Eigen::Index n = r.size();
  if (IsSeparable(norm.type)) {
    hessian.setZero();
    double sum = 0.0;
    for (Eigen::Index i = 0; i < n; ++i) {
      const Scalar s = EvaluateScalar(norm, r[i]);
      sum += s.value;
      gradient[i] = s.first;
      hessian(i, i) = s.second;
    }
    return Saturate(sum);
  }
  const double rho = EuclideanNorm(r);
  const Radial radial = EvaluateRadial(norm, rho);
  if (rho == 0.0) {
    gradient.setZero();
    hessian.setZero();
    hessian.diagonal().setConstant(radial.tangential);
    return 0.0;
  }
  // H = tangential·I + (second − tangential)·uuᵀ with u = r/ρ.
  const double radial_excess = radial.second - radial.tangential;
  for (Eigen::Index j = 0; j < n; ++j) {
    const double uj = r[j] / rho;
    gradient[j] = radial.first * uj;
    for (Eigen::Index i = 0; i < n; ++i) hessian(i, j) = radial_excess * (r[i] / rho) * uj;
    hessian(j, j) += radial.tangential;
  }
  return radial.value;
}

double NormDiagonal(const Norm& norm, const Eigen::Ref<const Eigen::VectorXd>& r,
                    Eigen::Ref<Eigen::VectorXd> gradient,
                    Eigen::Ref<Eigen::VectorXd> hessian_diagonal) {
  if (!IsSeparable(norm.type)) {
    throw std::invalid_argument("norm '" + std::string(NormTypeName(norm.type)) +
                                "' is not separable: its Hessian is dense (use NormDerivatives)");
  }
  CheckSizes(r, gradient.size(), hessian_diagonal.size(), r.size());
  double sum = 0.0;
  for (Eigen::Index i = 0; i < r.size(); ++i) {
    const Scalar s = EvaluateScalar(norm, r[i]);
    sum += s.value;
    gradient[i] = s.first;
    hessian_diagonal[i] = s.second;
  }
  return Saturate(sum);
}

}  // namespace hbmpc::costs
