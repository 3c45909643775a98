# The paper's study (mpc-port.md, Table 2, Figs. 1 and 3): Stand, Walk and Push, the shaped cost
# (the paper's table) against HumanoidBench's reward as the cost (hb), six seeds each, lockstep.
# Per task the settings of scenarios/paper_<task>.yaml: Stand iLQG 2 iterations per physics step;
# Walk an 8 s episode, iLQG 10 iterations; Push predictive sampling, 5 iterations, 1 s horizon,
# 10 candidates, 3 cubic knots. Heavy: run with `--shard I/N` on several machines and `--merge`.
#
#   build/bin/hbmpc eval campaigns/paper.yaml --out out/paper
name: paper
base: ../scenarios/paper_stand.yaml
axes:
  task: [stand, walk, push]
  cost: [shaped, hb]
  seed: [0, 1, 2, 3, 4, 5]
per_task:
  walk:
    protocol: extended
    episode_seconds: 8
    physics_steps_per_reward: 1
    reward_variant: mjpc_port
    iterations: 10
  push:
    protocol: paper
    episode_seconds: 1
    reward_variant: humanoidbench
    planner: sampling
    planner_settings.horizon: 1.0
    planner_settings.num_candidates: 10
    planner_settings.num_knots: 3
    planner_settings.interpolation: 2
    iterations: 5
