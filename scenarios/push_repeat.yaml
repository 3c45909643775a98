# h1-push, the paper's repeated-goal protocol: 60 s, a new target whenever the box is within
# 0.05 m of the current one (issue 4: ≥ 6 targets reached, no fall). Planner and cost as
# scenarios/push.yaml.
base: push.yaml
protocol: extended
episode_seconds: 60
