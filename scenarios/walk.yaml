# h1-walk under the HumanoidBench protocol: iLQG on the shaped cost, one plan every 10 physics
# steps, one iteration per plan, lockstep. The cost is the paper's table except the walk-speed
# term (docs/research/walk.md): its SmoothAbs2(0.5, 3) is nearly flat within ±0.3 of the goal,
# so the table's weight 1 leaves the robot at ≈ 0.3 m/s where HumanoidBench's move factor wants
# ≥ 1 m/s; SmoothAbs2(0.2, 2) (≈ |x| beyond 0.2) with weight 40 makes it walk at ≈ 1 m/s.
# Face-forward has the same flat norm; with the strong walk term the heading then wanders and
# the x speed collapses for seconds at a time, so it gets SmoothAbs2(0.2, 2) with weight 10.
# scenarios/walk_paper.yaml keeps the table unchanged.
task: walk
protocol: humanoidbench
planner: ilqg
cost: shaped
cost_parameters:
  weight.walk: 40
  walk.p: 0.2
  walk.q: 2
  weight.face_forward: 10
  face_forward.p: 0.2
  face_forward.q: 2
clock: lockstep
plan_every: 10
iterations: 1
seed: 0
