# h1-push, the paper's repeated-goal protocol: 60 s, a new target whenever the box is within
# 0.05 m of the current one (issue 4: ≥ 6 targets reached, no fall). Planner as scenarios/push.yaml.
task: push
protocol: extended
episode_seconds: 60
planner: sampling
cost: shaped
clock: lockstep
plan_every: 10
iterations: 5
seed: 0
