# h1-walk planned in real time (issue 7): scenarios/walk.yaml's cost with the sim paced to the
# wall clock and mpc_server iterating continuously on the freshest state (published every physics
# step), planning from it rolled forward by the measured delay (latency_compensation).
# derivative_skip 3: finite-difference dynamics at every 4th knot (and the last), interpolated
# between — 19 ms per iteration with 2 threads instead of 31 (docs/research/realtime.md).
base: walk.yaml
clock: realtime
planner_settings: {derivative_skip: 3}
