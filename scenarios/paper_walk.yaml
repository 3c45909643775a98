# The paper's Walk evaluation (Table 2, Fig. 3): an 8 s episode with a reward at every physics
# step, the port's reward, iLQG with 10 iterations per physics step, 0.35 s horizon.
task: walk
protocol: extended
episode_seconds: 8
physics_steps_per_reward: 1
reward_variant: mjpc_port
planner: ilqg
planner_settings: {horizon: 0.35, planning_timestep: 0.015}
cost: shaped
clock: lockstep
plan_every: 1
iterations: 10
seed: 0
