# Issue 4's benchmark table, shaped cost, HumanoidBench protocol, six seeds: Stand and Walk with
# iLQG (Walk with scenarios/walk.yaml's cost parameters), Push with predictive sampling.
#
#   build/bin/hbmpc eval campaigns/benchmark.yaml --out out/benchmark
name: benchmark
base: ../scenarios/stand.yaml
axes:
  task: [stand, walk, push]
  seed: [0, 1, 2, 3, 4, 5]
per_task:
  walk:
    planner_model: ~
    cost_parameters.weight.posture: 0.025   # stand.yaml's 0.3 is Stand's; walk.yaml's default
    cost_parameters.weight.walk: 40
    cost_parameters.walk.p: 0.2
    cost_parameters.walk.q: 2
    cost_parameters.weight.face_forward: 10
    cost_parameters.face_forward.p: 0.2
    cost_parameters.face_forward.q: 2
    cost_parameters.goal.speed: 1.15
    cost_parameters.weight.control: 1.0
  push:
    planner_model: ~
    cost_parameters.weight.posture: 0.025   # push.yaml's default
    planner: sampling
    iterations: 5
