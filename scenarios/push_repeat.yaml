# h1-push, the paper's repeated-goal protocol: 60 s, a new target whenever the box is within
# 0.05 m of the current one (issue 4: ≥ 6 targets reached, no fall). Cost as scenarios/push.yaml.
# 20 sampling candidates instead of 10 (docs/research/push.md, attempt 5): a minute of pushing to
# targets anywhere on the table needs the better plans; with 10, seed 5 swept the box off its
# line and sat down after 3 targets. About 2x the planner time of push.yaml per plan.
base: push.yaml
protocol: extended
episode_seconds: 60
planner_settings: {num_candidates: 20}
