#include "mpc_server/ilqg/ilqg_settings.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace hbmpc::mpc_server::ilqg {
namespace {

void Require(bool ok, const std::string& message) {
  if (!ok) throw std::invalid_argument("ilqg settings: " + message);
}

}  // namespace

int IlqgSettings::Steps() const {
  return static_cast<int>(std::floor(horizon / planning_timestep + 1));
}

namespace {

// 1 + the planning steps a horizon spans, at most `steps`. A horizon that is a whole number of
// planning steps (0.03 / 0.015) must not round up to one more knot through floating-point error.
int KnotsWithin(double horizon, double planning_timestep, int steps) {
  const double intervals = std::ceil(horizon / planning_timestep * (1 - 1e-9));
  return intervals >= steps - 1 ? steps : 1 + static_cast<int>(intervals);
}

}  // namespace

int IlqgSettings::PublishedFeedbackKnots() const {
  if (feedback_horizon <= 0) return 0;
  return KnotsWithin(feedback_horizon, planning_timestep, Steps());
}

int IlqgSettings::PublishedGainKnots() const {
  const int feedback = PublishedFeedbackKnots();
  if (feedback == 0) return 0;
  return std::min(feedback, KnotsWithin(gain_horizon, planning_timestep, Steps()));
}

void ValidateSettings(const IlqgSettings& s) {
  Require(std::isfinite(s.planning_timestep) && s.planning_timestep > 0,
          "planning_timestep must be finite and > 0");
  Require(std::isfinite(s.horizon) && s.horizon > 0, "horizon must be finite and > 0");
  Require(s.Steps() >= 2, "horizon / planning_timestep must give at least 2 knots");
  Require(std::isfinite(s.finite_difference_eps) && s.finite_difference_eps > 0,
          "finite_difference_eps must be finite and > 0");
  Require(s.derivative_skip >= 0, "derivative_skip must be >= 0");
  Require(s.num_step_sizes >= 1, "num_step_sizes must be >= 1");
  Require(s.max_step_size > 0 && s.max_step_size <= 1, "max_step_size must be in (0, 1]");
  Require(s.min_step_size > 0 && s.min_step_size <= s.max_step_size,
          "min_step_size must be in (0, max_step_size]");
  Require(s.regularization_min > 0 && s.regularization_min <= s.regularization_max &&
              std::isfinite(s.regularization_max),
          "regularization bounds must satisfy 0 < min <= max < inf");
  Require(s.regularization_initial >= s.regularization_min &&
              s.regularization_initial <= s.regularization_max,
          "regularization_initial must lie within the bounds");
  Require(s.regularization_factor > 1, "regularization_factor must be > 1");
  Require(s.max_regularization_retries >= 0, "max_regularization_retries must be >= 0");
  Require(!std::isnan(s.feedback_horizon) && s.feedback_horizon >= 0,
          "feedback_horizon must be >= 0 (s after a published plan's first knot that its feedback "
          "gains cover; 0: feed-forward only)");
  Require(!std::isnan(s.gain_horizon) && s.gain_horizon >= 0,
          "gain_horizon must be >= 0 (s after a published plan's first knot that its gains reach; "
          "past it the last gain is held up to feedback_horizon)");
}

}  // namespace hbmpc::mpc_server::ilqg
