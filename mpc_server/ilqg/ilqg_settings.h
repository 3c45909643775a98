#pragma once
// iLQG's settings. Defaults are the MJPC port's (mpc-port.md).

#include <limits>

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
  // A published plan carries feedback (reference states and gains) only at the knots the sim can
  // reach before the next plan replaces it: up to this long after its first knot, rounded up to
  // the next knot, feed-forward beyond (plan/plan.h). The default is the plan's expected lifetime
  // — lockstep's default cadence, plan_every 10 physics steps of 2 ms, and about one realtime
  // iteration (10–20 ms) — which the rounding gives a margin of up to one planning_timestep. A
  // longer plan_every needs plan_every × the physics timestep. With plan_delay_steps N the
  // episode's first plan (planned before the compensator has a plan to predict with, so not
  // shifted by the delay) lives (plan_every + N) physics steps from its first knot: 0.042 s keeps
  // realtime Walk's emulator (N = 11) as it was with every gain sent; the default lets its first
  // plan run 6 steps feed-forward. Realtime with split_iteration: a plan's knot times start from
  // the state its iteration began with, about half an iteration before the plan arrives, so the
  // default's 0.03 s of feedback covers iterations up to about 20 ms; a slower (loaded) machine
  // runs part of each plan feed-forward (sim_summary.json: past_feedback_steps). 0: feed-forward
  // only.
  // The planner itself (warm start, rollouts, line search) keeps gains at every knot; only what
  // GetPlan returns, and so what is published and what the latency compensator predicts with, is
  // cut. Each feedback knot costs 8·(nq + nv + na) + 4·nu·ndx bytes on the wire (4.2 KB for the
  // H1).
  double feedback_horizon = 0.02;
  // How far (s after the first knot) the published gains reach; past it, up to feedback_horizon,
  // the last gain is held against the reference (plan/plan.h). A reference knot is 408 bytes for
  // the H1 and a gain knot 3800, so a plan that lives long after its first knot (realtime Walk:
  // ≈ 40 ms) gets feedback over its whole life within one small datagram with a short
  // gain_horizon and a long feedback_horizon. Infinite by default: gains at every feedback knot.
  double gain_horizon = std::numeric_limits<double>::infinity();

  int Steps() const;
  // Knots of a published plan with feedback: 1 + ⌈feedback_horizon / planning_timestep⌉ (0 for
  // a zero horizon), at most Steps().
  int PublishedFeedbackKnots() const;
  // Of those, the knots with gains: 1 + ⌈gain_horizon / planning_timestep⌉, at least 1 and at
  // most PublishedFeedbackKnots() (0 without feedback).
  int PublishedGainKnots() const;
};

// Throws std::invalid_argument naming the first bad setting (non-positive timestep, fewer than two
// knots, negative skip, bad step sizes or regularisation bounds).
void ValidateSettings(const IlqgSettings& settings);

}  // namespace hbmpc::mpc_server::ilqg
