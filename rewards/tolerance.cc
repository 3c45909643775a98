#include "rewards/tolerance.h"

#include <array>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

namespace hbmpc::rewards {
namespace {

struct SigmoidEntry {
  Sigmoid sigmoid;
  std::string_view name;
};

constexpr std::array<SigmoidEntry, 8> kSigmoidNames = {{
    {Sigmoid::kGaussian, "gaussian"},
    {Sigmoid::kHyperbolic, "hyperbolic"},
    {Sigmoid::kLongTail, "long_tail"},
    {Sigmoid::kReciprocal, "reciprocal"},
    {Sigmoid::kCosine, "cosine"},
    {Sigmoid::kLinear, "linear"},
    {Sigmoid::kQuadratic, "quadratic"},
    {Sigmoid::kTanhSquared, "tanh_squared"},
}};

// These three reach 0 at a finite distance, so value_at_margin = 0 is meaningful for them.
bool ReachesZero(Sigmoid sigmoid) {
  return sigmoid == Sigmoid::kCosine || sigmoid == Sigmoid::kLinear ||
         sigmoid == Sigmoid::kQuadratic;
}

void ValidateValueAtMargin(Sigmoid sigmoid, double value_at_margin) {
  const bool ok = ReachesZero(sigmoid) ? (value_at_margin >= 0.0 && value_at_margin < 1.0)
                                       : (value_at_margin > 0.0 && value_at_margin < 1.0);
  if (!ok) {
    throw std::invalid_argument("tolerance: value_at_margin must be in " +
                                std::string(ReachesZero(sigmoid) ? "[0, 1)" : "(0, 1)") +
                                " for the " + std::string(SigmoidName(sigmoid)) + " sigmoid (got " +
                                std::to_string(value_at_margin) + ")");
  }
}

// Zero beyond |d·scale| = 1 for the compact sigmoids.
double Compact(double scaled, double inside) { return std::abs(scaled) < 1.0 ? inside : 0.0; }

}  // namespace

Sigmoid ParseSigmoid(std::string_view name) {
  std::string allowed;
  for (const SigmoidEntry& entry : kSigmoidNames) {
    if (entry.name == name) return entry.sigmoid;
    if (!allowed.empty()) allowed += ", ";
    allowed += entry.name;
  }
  throw std::invalid_argument("unknown sigmoid '" + std::string(name) + "'; allowed: " + allowed);
}

std::string_view SigmoidName(Sigmoid sigmoid) {
  for (const SigmoidEntry& entry : kSigmoidNames) {
    if (entry.sigmoid == sigmoid) return entry.name;
  }
  return "invalid";
}

double SigmoidValue(double d, Sigmoid sigmoid, double value_at_margin) {
  ValidateValueAtMargin(sigmoid, value_at_margin);
  const double v = value_at_margin;
  switch (sigmoid) {
    case Sigmoid::kGaussian: {
      const double scaled = d * std::sqrt(-2.0 * std::log(v));
      return std::exp(-0.5 * scaled * scaled);
    }
    case Sigmoid::kHyperbolic:
      return 1.0 / std::cosh(d * std::acosh(1.0 / v));
    case Sigmoid::kLongTail: {
      const double scaled = d * std::sqrt(1.0 / v - 1.0);
      return 1.0 / (scaled * scaled + 1.0);
    }
    case Sigmoid::kReciprocal:
      return 1.0 / (std::abs(d) * (1.0 / v - 1.0) + 1.0);
    case Sigmoid::kCosine: {
      const double scaled = d * std::acos(2.0 * v - 1.0) / std::numbers::pi;
      return Compact(scaled, 0.5 * (1.0 + std::cos(std::numbers::pi * scaled)));
    }
    case Sigmoid::kLinear: {
      const double scaled = d * (1.0 - v);
      return Compact(scaled, 1.0 - scaled);
    }
    case Sigmoid::kQuadratic: {
      const double scaled = d * std::sqrt(1.0 - v);
      return Compact(scaled, 1.0 - scaled * scaled);
    }
    case Sigmoid::kTanhSquared: {
      const double t = std::tanh(d * std::atanh(std::sqrt(1.0 - v)));
      return 1.0 - t * t;
    }
  }
  throw std::invalid_argument("tolerance: unknown sigmoid " +
                              std::to_string(static_cast<int>(sigmoid)));
}

double Tolerance(double x, double lo, double hi, double margin, Sigmoid sigmoid,
                 double value_at_margin) {
  if (std::isnan(lo) || std::isnan(hi) || lo > hi) {
    throw std::invalid_argument("tolerance: lower bound must be <= upper bound (got lo " +
                                std::to_string(lo) + ", hi " + std::to_string(hi) + ")");
  }
  if (!(margin >= 0.0)) {
    throw std::invalid_argument("tolerance: margin must be >= 0 (got " + std::to_string(margin) +
                                ")");
  }
  ValidateValueAtMargin(sigmoid, value_at_margin);
  if (std::isnan(x)) return x;
  if (lo <= x && x <= hi) return 1.0;
  if (margin == 0.0) return 0.0;
  const double d = (x < lo ? lo - x : x - hi) / margin;
  return SigmoidValue(d, sigmoid, value_at_margin);
}

}  // namespace hbmpc::rewards
