# h1-walk planned in real time (issue 7): scenarios/walk.yaml's cost with the sim paced to the
# wall clock and mpc_server iterating continuously on the freshest state (published every physics
# step), planning from it rolled forward by the measured delay (latency_compensation).
# derivative_skip 3 + contact_knots 1: finite-difference dynamics at every 4th knot (and the
# last) and at both knots around each change in the nominal's foot contacts, interpolated
# between — 16 of 24 knots on Walk; skipping alone (7 knots) fell even in lockstep where a foot
# lands between two evaluated knots.
# split_iteration: the line search starts from the newest state that arrived during the
# linearisation, so a plan answers a state ≈ 10 ms old instead of one a whole iteration (26 ms)
# old. Measured on 12 seeds × 20 s (docs/research/realtime.md, W11–W13): no fall, latency p95
# 10.7–13.1 ms; skipping alone with whole iterations fell on 2 of 12, p95 22–26 ms.
base: walk.yaml
clock: realtime
# feedback_horizon 0.06, gain_horizon 0.015: a realtime Walk plan applies from about 12 ms to
# about 40 ms after its first knot, so its reference states go to 60 ms (5 knots) and its gains
# to 15 ms (2 knots), the second held after that: 13.6 KB a plan instead of 20.8 KB with gains at
# all 5 knots (issue 18: realtime plans under 16 KB). With the lockstep default (3 knots, 30 ms)
# 37–65 % of physics steps ran feed-forward, past the plan's feedback.
planner_settings: {derivative_skip: 3, contact_knots: 1, feedback_horizon: 0.06, gain_horizon: 0.015}
split_iteration: on
