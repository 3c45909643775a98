#pragma once
// dm_control's reward tolerance, which every HumanoidBench reward is built from: 1 inside
// [lo, hi], falling off outside over `margin` along a chosen sigmoid that reaches value_at_margin
// at distance `margin` from the nearer bound.

#include <string_view>

namespace hbmpc::rewards {

enum class Sigmoid {
  kGaussian,
  kHyperbolic,
  kLongTail,
  kReciprocal,
  kCosine,
  kLinear,
  kQuadratic,
  kTanhSquared,
};

// Names as dm_control spells them: "gaussian", "hyperbolic", "long_tail", "reciprocal", "cosine",
// "linear", "quadratic", "tanh_squared". Throws std::invalid_argument listing the allowed names.
Sigmoid ParseSigmoid(std::string_view name);
std::string_view SigmoidName(Sigmoid sigmoid);

// s(d) for a normalised distance d ≥ 0 outside the bounds, with s(0) = 1 and s(1) =
// value_at_margin. Throws std::invalid_argument unless value_at_margin is in [0, 1) for cosine,
// linear and quadratic (which reach 0 at finite d) or in (0, 1) for the others.
double SigmoidValue(double d, Sigmoid sigmoid, double value_at_margin);

// Throws std::invalid_argument naming the parameter when lo > hi or a bound is NaN, margin is
// negative or NaN, or value_at_margin is out of range for the sigmoid. Bounds may be ±inf.
// Unlike dm_control, value_at_margin is checked even when margin is 0, so that a bad configuration
// fails on first use rather than when someone later adds a margin. A NaN x gives NaN.
double Tolerance(double x, double lo, double hi, double margin = 0.0,
                 Sigmoid sigmoid = Sigmoid::kGaussian, double value_at_margin = 0.1);

}  // namespace hbmpc::rewards
