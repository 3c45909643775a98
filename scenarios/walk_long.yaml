# The paper's long Walk (Fig. 3): 8 s with a reward at every physics step and the port's reward,
# to see whether the gait holds up past the usual episode (issue 4: per-step reward still ≥ 0.8 in
# the last second). Planner and cost as scenarios/walk.yaml.
task: walk
protocol: extended
episode_seconds: 8
physics_steps_per_reward: 1
reward_variant: mjpc_port
planner: ilqg
cost: shaped
cost_parameters:
  weight.walk: 40
  walk.p: 0.2
  walk.q: 2
  weight.face_forward: 10
  face_forward.p: 0.2
  face_forward.q: 2
  goal.speed: 1.15
  weight.control: 1.0
clock: lockstep
plan_every: 10
iterations: 1
seed: 0
