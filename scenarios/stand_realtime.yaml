# h1-stand planned in real time (issue 7): scenarios/stand.yaml with the sim paced to the wall
# clock and mpc_server iterating continuously on the freshest state (published every physics
# step), planning from it rolled forward by the measured delay (latency_compensation).
# A cheaper iteration than lockstep's, for a plan latency under one planning step (15 ms):
# - horizon 0.2 s (14 knots) instead of 0.35: standing needs no long look-ahead;
# - derivative_skip 7: mjd_transitionFD at knots 0, 8 and 13 only, interpolated between
#   (the derivatives were 68 % of an iteration);
# - 4 line-search step sizes from 0.46 to 0.046 instead of 10 from 1 to 0.001: the accepted step
#   was one of these in 88 % of realtime Walk iterations, and 4 rollouts are 2 rounds on 2 threads.
# Measured (seeds 0, 1): 8.6 ms per iteration, latency p95 12.8 / 12.0 ms, 956.1 / 952.8 against
# lockstep's 943.2 / 947.7 (docs/research/realtime.md, S3).
base: stand.yaml
clock: realtime
planner_settings:
  horizon: 0.2
  derivative_skip: 7
  num_step_sizes: 4
  max_step_size: 0.4642
  min_step_size: 0.0464
