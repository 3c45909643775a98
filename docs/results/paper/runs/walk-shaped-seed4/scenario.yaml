task: walk
scene: walk
protocol: extended
episode_seconds: 8
physics_steps_per_reward: 1
reward_variant: mjpc_port
planner: ilqg
planner_settings: {horizon: 0.34999999999999998, planning_timestep: 0.014999999999999999}
cost: shaped
cost_parameters: {}
clock: lockstep
realtime_rate: 1
plan_every: 1
publish_every: 0
iterations: 10
latency_compensation: on
split_iteration: off
threads: 0
seed: 4
reset_noise: 0.01
walk_speed: 1
walk_schedule:
  []
timeout_seconds: 0
