# The paper's Push evaluation (Table 2): 1 s with a reward at every physics step, predictive
# sampling with 5 iterations per physics step, 1 s horizon, 10 candidates, 3 cubic knots.
task: push
protocol: paper
episode_seconds: 1
planner: sampling
planner_settings: {horizon: 1.0, planning_timestep: 0.015, num_candidates: 10, num_knots: 3, interpolation: 2}
cost: shaped
clock: lockstep
plan_every: 1
iterations: 5
seed: 0
