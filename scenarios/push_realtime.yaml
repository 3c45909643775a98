# h1-push planned in real time (issue 7): scenarios/push.yaml (its cost and sampling settings)
# with the sim paced to the wall clock and mpc_server iterating continuously on the freshest state
# (published every physics step), planning from it rolled forward by the measured delay.
# Lockstep gives predictive sampling 5 iterations per 20 ms; in real time one iteration of the
# lockstep settings took 22 ms, and the box was reached on 2 of 6 seeds. Two changes make them
# fit (docs/research/realtime.md, P19–P23):
# - end_link_contacts: the rollouts' model copy keeps only the feet and hands against the table,
#   the box and the floor — collision was a third of every step, most of it on pairs no task needs;
# - planning_timestep 0.02 over the same 1 s horizon: 51 steps per rollout instead of 67.
# 13.7 ms iterations; the box reached in 22 of 36 runs (seeds 0–11, three repetitions) against 21
# of 42 for the coarser planner used before (0.03 s steps over 0.75 s, wider noise), whose 8 ms
# iterations meet the latency aim. The 1 s horizon matters: 0.75 s fell on 7 of 12.
base: push.yaml
clock: realtime
planner_settings: {planning_timestep: 0.02, end_link_contacts: 1}
