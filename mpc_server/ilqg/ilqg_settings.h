#pragma once
// iLQG's settings. Defaults are the MJPC port's (mpc-port.md).

#include "mpc_server/ilqg/box_qp.h"

namespace hbmpc::mpc_server::ilqg {

struct IlqgSettings {
  double planning_timestep = 0.015;     // the planner's model copy steps with this (s)
  double horizon = 0.35;                // s; knots = floor(horizon / planning_timestep + 1)
  double finite_difference_eps = 1e-6;  // mjd_transitionFD, forward differences
  // Evaluate the dynamics derivatives at every (derivative_skip + 1)-th knot (and the last) and
  // interpolate A, B and the sensor Jacobians linearly in between.
  int derivative_skip = 0;
  // With skipping: also evaluate them at both knots around each change in the nominal's contact
  // set (a foot touching down or lifting off), where A and B jump and a line across is worst.
  bool contact_knots = false;
  // Plan on a copy whose only contacts are the feet and hands against the world and free objects
  // (model::KeepEndLinkContacts): cheaper steps, no self-collision in the prediction.
  bool end_link_contacts = false;
  // Line search: step sizes log-spaced from max_step_size down to min_step_size, plus the nominal
  // (α = 0). A narrower range with fewer sizes trades rollouts for speed (realtime scenarios).
  int num_step_sizes = 10;
  double max_step_size = 1.0;
  double min_step_size = 1e-3;
  // Control regularisation Q_uu + μI.
  double regularization_initial = 1.0;
  double regularization_factor = 2.0;
  double regularization_min = 1e-6;
  double regularization_max = 1e6;
  int max_regularization_retries = 5;  // extra backward passes, μ raised each time
  BoxQpOptions box_qp;

  int Steps() const;
};

// Throws std::invalid_argument naming the first bad setting (non-positive timestep, fewer than two
// knots, negative skip, bad step sizes or regularisation bounds).
void ValidateSettings(const IlqgSettings& settings);

}  // namespace hbmpc::mpc_server::ilqg
