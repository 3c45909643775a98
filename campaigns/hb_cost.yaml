# HumanoidBench's reward as the whole cost (`hb`, issue 4), beside the shaped runs of
# campaigns/benchmark.yaml: same protocol, planners, cadence and seeds, only the cost differs.
#
#   build/bin/hbmpc eval campaigns/hb_cost.yaml --out out/hb_cost
name: hb_cost
base: ../scenarios/stand.yaml
axes:
  task: [stand, walk, push]
  seed: [0, 1, 2, 3, 4, 5]
set:
  cost: hb
  planner_model: ~   # as measured: the planner on the shipped scene (stand.yaml's is conservative)
  cost_parameters.weight.posture: 0   # the hb variant's own: stand.yaml's 0.3 is the shaped cost's
per_task:
  push:
    planner: sampling
    iterations: 5
