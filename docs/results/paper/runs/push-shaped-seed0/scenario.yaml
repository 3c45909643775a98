task: push
scene: push
protocol: paper
episode_seconds: 1
physics_steps_per_reward: 0
reward_variant: humanoidbench
planner: sampling
planner_settings: {horizon: 1, interpolation: 2, num_candidates: 10, num_knots: 3, planning_timestep: 0.014999999999999999}
cost: shaped
cost_parameters: {}
clock: lockstep
realtime_rate: 1
plan_every: 1
publish_every: 0
iterations: 5
latency_compensation: on
split_iteration: off
threads: 0
seed: 0
reset_noise: 0.01
walk_speed: 1
walk_schedule:
  []
timeout_seconds: 0
