# h1-push planned in real time (issue 7): scenarios/push.yaml (its cost included) with the sim
# paced to the wall clock and mpc_server iterating continuously on the freshest state (published
# every physics step), planning from it rolled forward by the measured delay.
# Lockstep gives predictive sampling 5 iterations per 20 ms; in real time one iteration of the
# lockstep settings takes 22 ms, and the box was reached on 2 of 6 seeds. A coarser planning model
# (30 ms steps over a 0.75 s horizon: 26 steps per rollout instead of 67) and wider noise make
# iterations 12 ms and explore more per iteration (docs/research/realtime.md, attempts P0–P9).
base: push.yaml
clock: realtime
planner_settings: {planning_timestep: 0.03, horizon: 0.75, noise_std: 0.1}
# The hands aimed at the box centre, as the paper's table (push.yaml aims them 10 cm behind it):
# in real time the offset made things worse — 1 of 6 seeds against 4 of 6 without it
# (docs/research/realtime.md, P10).
cost_parameters: {goal.hand_offset: 0}
