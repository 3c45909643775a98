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
planner_settings: {derivative_skip: 3, contact_knots: 1}
split_iteration: on
