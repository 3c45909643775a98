# The paper's Stand evaluation (Table 2 and Fig. 1): 2 s, a reward at every physics step, the
# port's reward (small_control from ctrl), iLQG with 2 iterations per physics step, 0.35 s horizon.
task: stand
protocol: paper
reward_variant: mjpc_port
planner: ilqg
planner_settings: {horizon: 0.35, planning_timestep: 0.015}
cost: shaped
clock: lockstep
plan_every: 1
iterations: 2
seed: 0
