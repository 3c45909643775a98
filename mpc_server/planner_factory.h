#pragma once
// Builds a planner by name with named settings, so that processes and scenario files configure
// planners without knowing their types.
//   ilqg:     horizon, planning_timestep, derivative_skip, contact_knots, end_link_contacts,
//             num_step_sizes, min_step_size, max_step_size, regularization_initial,
//             regularization_factor, regularization_min, regularization_max,
//             max_regularization_retries, finite_difference_eps, feedback_horizon,
//             gain_horizon
//   sampling: horizon, planning_timestep, num_knots, interpolation (0 zero, 1 linear, 2 cubic),
//             num_candidates, noise_std, absolute_noise, seed, end_link_contacts

#include <mujoco/mujoco.h>

#include <map>
#include <memory>
#include <string>

#include "mpc_server/planner.h"

namespace hbmpc::mpc_server {

// Throws std::invalid_argument for an unknown planner or setting (naming what is allowed) or a
// value the planner refuses.
std::unique_ptr<Planner> MakePlanner(const std::string& name, const mjModel* model,
                                     const std::map<std::string, double>& settings);

}  // namespace hbmpc::mpc_server
