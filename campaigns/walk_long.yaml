# scenarios/walk_long.yaml (8 s, a reward every physics step, the port's reward) over six seeds
# (issue 4: per-step reward still >= 0.8 in the last second).
#
#   build/bin/hbmpc eval campaigns/walk_long.yaml --out out/walk_long
name: walk_long
base: ../scenarios/walk_long.yaml
axes:
  seed: [0, 1, 2, 3, 4, 5]
