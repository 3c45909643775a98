#pragma once
// A plan: what a planner sends the sim — actions at knot times, optionally with reference states
// and feedback gains. The same evaluation code runs in sim_server (every physics step) and in the
// planners' own rollouts, so what a planner predicts is what the sim does.
//
// Semantics (implemented by PlanEvaluator; N = NumKnots(), F = num_feedback_knots):
// - Domain: t ≤ t_{N-1}. Before t_0 the plan holds knot 0 (action, reference and gains); past the
//   last knot it has run out. At exactly t_{N-1} it is still valid and gives the last action.
// - Actions on [t_i, t_{i+1}):
//     kZero    holds knot i's action.
//     kLinear  interpolates linearly between knots i and i+1.
//     kCubic   cubic Hermite with slopes m_k = (y_{k+1} − y_{k−1}) / (t_{k+1} − t_{k−1}) at
//     interior
//              knots and one-sided differences at the end knots. C1 at the knots; reproduces linear
//              data exactly; with two knots it is linear. It may overshoot the knot values (the
//              final clamp to ctrlrange still applies).
//   At a knot time every interpolation gives that knot's action exactly.
// - Feedback: ctrl = action(t) + K(t)·dx with dx = [qpos ⊖ qpos_ref(t) (nv, mj_differentiatePos),
//   qvel − qvel_ref(t), act − act_ref(t)] and K row-major nu × ndx.
//     F == 0   none.
//     F == 1   knot 0's reference and gains, held for t < t_1 (the whole plan if it has one knot).
//              The reference goes stale over that interval: send F ≥ 2 to track a moving state.
//     F ≥ 2    on [t_0, t_{F-1}] (and before t_0, as above); reference and gains linear in time
//              between feedback knots. Interpolated free/ball quaternions take the shorter arc and
//              are renormalised. Outside: feedforward only.
//   Gains may stop before the references: with G = NumGainKnots() < F gain knots (1 ≤ G ≤ F),
//   K is interpolated on [t_0, t_{G-1}] and K_{G-1} is held on [t_{G-1}, t_{F-1}] against the
//   reference, which goes on moving. A gain knot is most of a feedback knot's bytes (for the H1,
//   3800 of 4208), and a gain changes slowly next to the state it corrects, so a plan can give
//   feedback over its whole expected life for fewer bytes (iLQG's gain_horizon).
//   A planner sends feedback only for the knots the sim reaches before the next plan (iLQG's
//   feedback_horizon), so F < N is the rule. A plan that outlives its feedback knots (a slow or
//   stalled planner) stays valid and runs feed-forward to its last knot: past t_{F-1} there is no
//   reference to hold the last gain against that would not pull the robot back towards where the
//   plan expected it at t_{F-1}, while the actions move on.
// - Finally ctrl is clamped to ctrlrange for actuators with actuator_ctrllimited.

#include <mujoco/mujoco.h>

#include <cstdint>
#include <string>
#include <vector>

namespace hbmpc::plan {

// Matches plan_t's INTERP_* constants.
enum class Interpolation : int8_t { kZero = 0, kLinear = 1, kCubic = 2 };

struct Plan {
  Interpolation interpolation = Interpolation::kZero;
  int nu = 0;
  std::vector<double> times;    // num_knots, strictly increasing sim times (s)
  std::vector<double> actions;  // num_knots × nu, row-major

  // Feedback at the first num_feedback_knots knots (0: none). ndx = 2·nv + na. Without feedback
  // nq, nv and na may each be 0 or the model's size; with it they must be the model's.
  int num_feedback_knots = 0;
  int nq = 0, nv = 0, na = 0;
  std::vector<double> qpos_ref;  // num_feedback_knots × nq
  std::vector<double> qvel_ref;  // num_feedback_knots × nv
  std::vector<double> act_ref;   // num_feedback_knots × na
  std::vector<double> gains;     // NumGainKnots() × nu × ndx, row-major per knot

  int NumKnots() const { return static_cast<int>(times.size()); }
  int Ndx() const { return 2 * nv + na; }
  double StartTime() const { return times.front(); }
  double EndTime() const { return times.back(); }

  const double* Action(int knot) const { return actions.data() + knot * nu; }
  const double* QposRef(int knot) const { return qpos_ref.data() + knot * nq; }
  const double* QvelRef(int knot) const { return qvel_ref.data() + knot * nv; }
  const double* ActRef(int knot) const { return act_ref.data() + knot * na; }
  const double* Gains(int knot) const { return gains.data() + knot * nu * Ndx(); }
  // Knots with gains: the first ones of the feedback knots, as many as `gains` holds.
  int NumGainKnots() const {
    const std::size_t per_knot = static_cast<std::size_t>(nu) * Ndx();
    return per_knot == 0 ? 0 : static_cast<int>(gains.size() / per_knot);
  }

  // Whether the evaluator adds feedback at sim time t (a t the plan covers, t ≤ EndTime()).
  bool FeedbackAt(double t) const {
    const int f = num_feedback_knots;
    if (f == 0) return false;
    if (f == 1) return NumKnots() == 1 || t < times[1];
    return t <= times[f - 1];
  }
};

}  // namespace hbmpc::plan
